#include "limbmatch/model/anthropometry.hpp"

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

}  // namespace limbmatch
