#include "limbmatch/model/anthropometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "limbmatch/core/format.hpp"

namespace limbmatch {

const std::vector<AnthropometricTable>& anthropometric_tables() {
  static const std::vector<AnthropometricTable> tables = {
      {"winter2009",
       "D. A. Winter, Biomechanics and Motor Control of Human Movement, 4th ed., Wiley 2009, "
       "Table 4.1 (Dempster 1955) and Fig. 4.1 (Drillis & Contini 1966)",
       // thigh: greater trochanter to femoral condyles; leg: femoral condyles
       // to medial malleolus; foot: lateral malleolus to head of metatarsal II.
       {0.100, 0.433, 0.323},
       {0.0465, 0.433, 0.302},
       {0.0145, 0.50, 0.475},
       0.245, 0.246, 0.0, 0.0},
      {"deleva1996_male",
       "P. de Leva, Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters, "
       "J. Biomech. 29(9) 1996 1223-1230, Table 4 (males, sagittal radii)",
       {0.1416, 0.4095, 0.329},
       {0.0433, 0.4459, 0.255},
       {0.0137, 0.4415, 0.257},
       0.0, 0.0, 0.4222, 0.4340},
      {"deleva1996_female",
       "P. de Leva, Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters, "
       "J. Biomech. 29(9) 1996 1223-1230, Table 4 (females, sagittal radii)",
       {0.1478, 0.3612, 0.369},
       {0.0481, 0.4416, 0.271},
       {0.0129, 0.4014, 0.299},
       0.0, 0.0, 0.3685, 0.4323},
  };
  return tables;
}

const AnthropometricTable* find_anthropometric_table(const std::string& name) {
  for (const auto& t : anthropometric_tables())
    if (t.name == name) return &t;
  return nullptr;
}

namespace {

Segment segment(const SegmentFractions& f, double body_mass, double length) {
  const double m = f.mass * body_mass;
  const double radius = f.gyration * length;
  return {m, f.com * length, m * radius * radius};
}

}  // namespace

Limb anthropometric_limb(const AnthropometricTable& table, const AnthropometrySpec& spec) {
  Limb limb;
  limb.thigh.length = spec.thigh_length;
  limb.thigh.segments.push_back(segment(table.thigh, spec.body_mass, spec.thigh_length));
  limb.shank.length = spec.shank_length;
  limb.shank.segments.push_back(segment(table.shank, spec.body_mass, spec.shank_length));
  if (spec.foot) limb.shank.masses.push_back({table.foot.mass * spec.body_mass, spec.shank_length});
  return limb;
}

bool DensityProfile::non_negative() const {
  double lowest = std::min(at(0.0), at(1.0));
  if (c2 > 0.0) {
    const double vertex = -c1 / (2.0 * c2);
    if (vertex > 0.0 && vertex < 1.0) lowest = std::min(lowest, at(vertex));
  }
  return lowest >= 0.0;
}

DensityProfile density_profile(const SegmentFractions& f) {
  // Moments mu_k = integral_0^1 xi^k p: the inverse of the 3x3 Hilbert
  // matrix [[9, -36, 30], [-36, 192, -180], [30, -180, 180]] applied to them.
  const double mu1 = f.com, mu2 = f.com * f.com + f.gyration * f.gyration;
  return {9.0 - 36.0 * mu1 + 30.0 * mu2, -36.0 + 192.0 * mu1 - 180.0 * mu2,
          30.0 - 180.0 * mu1 + 180.0 * mu2};
}

Segment segment_part(const DensityProfile& p, double mass, double length, double from, double to) {
  // integral_from^to xi^k (c0 + c1 xi + c2 xi^2) dxi for k = 0, 1, 2.
  const auto moment = [&](int k) {
    const auto term = [&](double c, int power) {
      return c * (std::pow(to, power + 1) - std::pow(from, power + 1)) / (power + 1);
    };
    return term(p.c0, k) + term(p.c1, k + 1) + term(p.c2, k + 2);
  };
  const double m0 = moment(0), m1 = moment(1), m2 = moment(2);
  Segment part;
  part.mass = mass * m0;
  if (m0 <= 0.0) return part;
  const double com = m1 / m0;  // as a fraction of the length
  part.com = com * length;
  part.inertia_com = mass * length * length * (m2 - m0 * com * com);
  return part;
}

Amputation amputation_at(const AnthropometricTable& table, const AnthropometrySpec& spec,
                         double level) {
  const DensityProfile profile = density_profile(table.thigh);
  if (!profile.non_negative())
    throw std::invalid_argument(
        "table " + table.name + ": the quadratic mass profile that reproduces its thigh's mass, "
        "centre of mass and radius of gyration is negative along the thigh, so no residual limb "
        "can be cut from it; give the residual limb as a fixed part of the design instead");
  Amputation a;
  a.level = level;
  a.length = level * spec.thigh_length;
  a.residual_limb = segment_part(profile, table.thigh.mass * spec.body_mass, spec.thigh_length,
                                 0.0, level);
  a.model = "the proximal " + format_number(level) + " of the thigh (" + format_number(a.length) +
            " m) cut from table " + table.name +
            "'s thigh, whose mass per length is taken as the quadratic profile that reproduces "
            "the table's mass, centre of mass and radius of gyration (" + table.source + ")";
  return a;
}

}  // namespace limbmatch
