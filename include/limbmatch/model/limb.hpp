// The physical limb: a thigh and a shank, each a mix of point masses and rigid
// segments. Plain data; every length is measured along the link from its
// proximal joint (hip for the thigh, knee for the shank).
#pragma once

#include <vector>

namespace limbmatch {

struct PointMass {
  double mass = 0.0;      // [kg], >= 0
  double position = 0.0;  // distance from the proximal joint [m], in [0, length]
};

// A rigid body on a link, described by what the planar dynamics sees of it.
struct Segment {
  double mass = 0.0;         // [kg], >= 0
  double com = 0.0;          // centre of mass from the proximal joint [m], in [0, length]
  double inertia_com = 0.0;  // moment of inertia about its own centre of mass,
                             // perpendicular to the plane of motion [kg m^2], >= 0
};

// What a part of a limb is, for reports (the dynamics does not care): the
// patient's own residual limb, or a part of the prosthesis (a socket, a knee
// unit, a free mass of a design). A healthy limb's parts are all its own.
enum class PartRole { prosthesis, residual_limb };

struct Link {
  double length = 0.0;  // proximal joint to distal joint (or foot) [m], > 0
  std::vector<PointMass> masses;
  std::vector<Segment> segments;
};

struct Limb {
  Link thigh;  // link 1: hip -> knee
  Link shank;  // link 2: knee -> foot
};

// A link's mass distribution as the dynamics sees it: three moments about the
// proximal joint.
struct LinkMoments {
  double mass = 0.0;    // M = sum m              [kg]
  double first = 0.0;   // S = sum m r            [kg m]
  double second = 0.0;  // J = sum m r^2 (+ I_c)  [kg m^2]

  LinkMoments& operator+=(const LinkMoments& o) {
    mass += o.mass;
    first += o.first;
    second += o.second;
    return *this;
  }
};

LinkMoments moments(const PointMass& p);
LinkMoments moments(const Segment& s);
LinkMoments moments(const Link& link);

// A segment given by its inertia about the proximal joint (parallel-axis
// theorem backwards). Requires inertia_proximal >= mass * com^2.
Segment segment_from_proximal_inertia(double mass, double com, double inertia_proximal);

// A truncated cone of uniform density whose wide (or narrow) end sits at the
// proximal joint, as paper 1 models thigh and shank.
struct TruncatedCone {
  double length = 0.0;           // [m], > 0
  double radius_proximal = 0.0;  // [m], >= 0
  double radius_distal = 0.0;    // [m], >= 0
  double density = 0.0;          // [kg/m^3], > 0
};

// How a cone's second moment is taken.
enum class ConeInertia {
  // Paper 1 eq. (33): J = rho * integral A(s) s^2 ds, the cone as a line of
  // varying density (each cross-section's own inertia about its diameter is
  // neglected).
  slender,
  // The solid of revolution: eq. (33) plus each disc's rho*pi*r^4/4 ds.
  solid,
};

// Mass, centre of mass and inertia of the cone (placed at the proximal joint).
Segment truncated_cone(const TruncatedCone& cone, ConeInertia model);

double total_mass(const Limb& limb);

}  // namespace limbmatch
