// Anthropometric presets: a healthy leg from published segment tables, for a
// named body mass and segment lengths.
//
// Sources:
//  - winter2009: D. A. Winter, Biomechanics and Motor Control of Human
//    Movement, 4th ed., Wiley 2009, Table 4.1 (after Dempster 1955): segment
//    mass / body mass, centre of mass / segment length from the proximal end,
//    radius of gyration / segment length about the centre of mass; segment
//    lengths / body height from Fig. 4.1 (after Drillis & Contini 1966).
//  - deleva1996_male, deleva1996_female: P. de Leva, Adjustments to
//    Zatsiorsky-Seluyanov's segment inertia parameters, J. Biomech. 29 (1996)
//    1223-1230, Table 4 (sagittal radii of gyration) and its mean segment
//    lengths.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "limbmatch/model/limb.hpp"

namespace limbmatch {

// One segment's row of a table; fractions are dimensionless.
struct SegmentFractions {
  double mass = 0.0;      // segment mass / body mass
  double com = 0.0;       // centre of mass from the proximal end / segment length
  double gyration = 0.0;  // radius of gyration about the centre of mass / segment length
};

struct AnthropometricTable {
  std::string name;    // "winter2009", ...
  std::string source;  // citation
  SegmentFractions thigh, shank, foot;
  // Segment lengths / body height, when the table gives them (0 otherwise).
  double thigh_per_height = 0.0;
  double shank_per_height = 0.0;
  // Mean segment lengths [m] of the table's sample, when it gives them.
  double mean_thigh_length = 0.0;
  double mean_shank_length = 0.0;
};

const std::vector<AnthropometricTable>& anthropometric_tables();
const AnthropometricTable* find_anthropometric_table(const std::string& name);

struct AnthropometrySpec {
  std::string table = "winter2009";
  double body_mass = 0.0;     // [kg], > 0
  double thigh_length = 0.0;  // hip to knee [m], > 0
  double shank_length = 0.0;  // knee to ankle [m], > 0
  // Add the foot's mass as a point mass at the ankle (the distal end of the
  // shank link). Its own small inertia and its centre's offset from the
  // ankle are neglected: the swing model has no foot link.
  bool foot = true;
};

// The healthy leg of the spec: thigh and shank as rigid segments (and the foot).
Limb anthropometric_limb(const AnthropometricTable& table, const AnthropometrySpec& spec);

// A segment's mass per unit length along it, as the lowest-degree profile
// that reproduces all three of its table numbers: with xi = s / L from the
// proximal end, mass per length = (m / L) (c0 + c1 xi + c2 xi^2), the
// coefficients solving the moment equations
//   integral_0^1 p = 1,  integral_0^1 xi p = com,  integral_0^1 xi^2 p = com^2 + gyration^2
// (the 3x3 Hilbert system, solved in closed form). The tables give no
// profile; this one is an assumption, stated where it is used.
struct DensityProfile {
  double c0 = 1.0, c1 = 0.0, c2 = 0.0;
  double at(double xi) const { return c0 + xi * (c1 + xi * c2); }
  // Whether the profile is >= 0 on [0, 1] (a physical mass distribution).
  bool non_negative() const;
};
DensityProfile density_profile(const SegmentFractions& f);

// The part of a segment of mass `mass` and length `length` between the
// fractions [from, to] of its length under `profile`: its mass, centre of
// mass (from the segment's proximal end) and inertia about that centre.
Segment segment_part(const DensityProfile& profile, double mass, double length, double from,
                     double to);

// A transfemoral amputation: the residual thigh from the hip down to
// `level` x the thigh length, as a rigid segment cut from the table's thigh
// by its density profile (residual_thigh). The design keeps it as a fixed
// part with the role residual_limb.
struct Amputation {
  double level = 0.0;  // residual thigh length / thigh length, in (0, 1)
  double length = 0.0; // the residual thigh's length [m]
  Segment residual_limb;
  std::string model;   // how the residual limb was computed, with the table's source
  // Whether the design's thigh free masses are kept below the residual
  // limb (their ranges start at `length` at the earliest).
  bool confine_free_masses = true;
};

// The amputation of the spec's thigh at `level` (0 < level < 1). Throws
// std::invalid_argument when the table's thigh profile is negative somewhere
// (no physical distribution of that profile's form reproduces the table).
Amputation amputation_at(const AnthropometricTable& table, const AnthropometrySpec& spec,
                         double level);

}  // namespace limbmatch
