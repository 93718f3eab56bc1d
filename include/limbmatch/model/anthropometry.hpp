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

}  // namespace limbmatch
