// The truncated cone a segment was given as (a limb's `cones`), kept for
// reports and drawings beside the Segment it became: the dynamics sees only
// the Segment's mass, centre of mass and inertia.
#pragma once

#include <optional>
#include <vector>

namespace limbmatch {

struct ConeShape {
  double start = 0.0;            // its proximal end, from the link's proximal joint [m]
  double length = 0.0;           // [m]
  double radius_proximal = 0.0;  // [m]
  double radius_distal = 0.0;    // [m]
  double density = 0.0;          // [kg/m^3]
};

// Per segment of a link, element by element, the cone it was given as (none:
// a segment given by its mass, centre and inertia); a shorter list leaves the
// rest none.
using SegmentCones = std::vector<std::optional<ConeShape>>;

struct LimbCones {
  SegmentCones thigh, shank;
};

}  // namespace limbmatch
