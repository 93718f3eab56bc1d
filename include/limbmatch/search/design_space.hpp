// A prosthesis design space: per link, fixed parts (a socket, a residual
// limb) and free point masses whose mass and position vary within ranges.
// A design is one choice of every free mass's mass and position variable.
#pragma once

#include <string>
#include <vector>

#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/model/cone_shape.hpp"
#include "limbmatch/model/limb.hpp"

namespace limbmatch {

struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool contains(double x) const { return x >= lo && x <= hi; }
  double width() const { return hi - lo; }
};

// Where a free mass's position variable is measured from.
enum class PositionAnchor {
  joint,     // `position`: distance from the link's proximal joint
  previous,  // `offset`: distance from the previous free mass on the link
             // (paper 2's l1b, l2b); from the joint for the link's first mass
};

struct FreeMass {
  std::string name;      // e.g. "m1a"; used in reports
  Range mass;            // [kg], lo >= 0
  Range position;        // the position variable's range [m], lo >= 0
  PositionAnchor anchor = PositionAnchor::joint;
};

struct DesignLink {
  double length = 0.0;           // [m], > 0
  Link fixed;                    // fixed parts (fixed.length == length)
  std::vector<FreeMass> free;    // in order along the link for offsets
  // Roles of fixed.masses and fixed.segments, element by element (limb.hpp);
  // shorter lists (empty: the default) leave the rest prosthesis. Free
  // masses are always prosthesis.
  std::vector<PartRole> mass_roles, segment_roles;
  // The cones fixed.segments were given as, for reports (cone_shape.hpp).
  SegmentCones segment_cones;
};

// The mass of a link's fixed parts with the role residual_limb [kg].
double residual_limb_mass(const DesignLink& link);

struct DesignSpace {
  DesignLink thigh;
  DesignLink shank;

  std::size_t free_count() const { return thigh.free.size() + shank.free.size(); }
  // Number of design variables: a mass and a position variable per free mass.
  std::size_t variable_count() const { return 2 * free_count(); }
};

// What to match, and for `similar` the admissible range of the common factor.
struct MatchSpec {
  MatchLevel level = MatchLevel::kinematic;
  Range lambda{1.0, 1.0};  // similar only: a..f = lambda x reference
};

// Design variables, in the order: thigh's free masses then the shank's, each
// as (mass [kg], position variable [m]). The functions below that take one
// throw std::invalid_argument for a vector whose length is not the space's
// variable_count() (admissible() returns false).
using DesignVector = std::vector<double>;

// Name of a free mass's position variable: "m1a" -> "l1a", otherwise
// name + "_position" or name + "_offset". A design's variable names (its
// masses' and these) are unique (validate(DesignSpace)): reports key by them.
std::string position_variable_name(const FreeMass& fm);

// Absolute positions (from the proximal joint) of a link's free masses.
std::vector<double> absolute_positions(const DesignLink& link, const double* vars);

// The physical limb of a design: fixed parts plus the free masses.
Limb realize(const DesignSpace& space, const DesignVector& x);

// Whether every variable lies in its range and every mass on its link
// (absolute position in [0, length]), each within `tie` (see tie_tolerance).
bool admissible(const DesignSpace& space, const DesignVector& x, double tie);

// The design with every value that lies past a bound by at most `tie` (see
// admissible) put onto it: a mass of -6e-9 kg reads 0, a position 3.7e-14 m
// past the end of its link reads the end. Reported designs are snapped, so
// no reported value lies outside its range.
DesignVector snapped_to_bounds(const DesignSpace& space, DesignVector x, double tie);

// Whether two designs' variables agree within `tolerance`, relative to each
// value's scale (at least 1).
bool same_design(const DesignVector& a, const DesignVector& b, double tolerance);

// The one tolerance that settles bound checks at exact ties (a mass exactly
// at 0 or at its upper bound on a grid), relative to the bound's scale, so
// that counts do not depend on floating-point contraction (FMA) or the order
// of operations.
inline constexpr double kTieTolerance = 1e-9;

// How far past a bound a reported design's value may lie and still be put
// onto it (snapped_to_bounds): a design the search accepted at a lambda
// within the tie tolerance of its interval's end carries masses affine in
// lambda, off by that tolerance times their slope (8.0000002e-9 kg on an
// 8 kg range, Sys H with a socket). A value further out is a fault, left
// for the tests to see.
inline constexpr double kReportSnapTolerance = 1e-7;

// Objectives a search reports the best design for.
enum class ObjectiveKind {
  min_mass,       // lightest total mass (free + fixed)
  max_mass,       // heaviest total mass
  min_ratio,      // lowest thigh-to-shank mass ratio M1 / M2
  max_ratio,      // highest M1 / M2
  closest,        // nearest to a given design (relative distance in variables)
};

struct Objective {
  ObjectiveKind kind = ObjectiveKind::min_mass;
  DesignVector target;  // closest only: the design to approach
  std::string name() const;
};

// Objective value of a design (smaller is better for every kind: max_* are
// returned negated).
double objective_value(const DesignSpace& space, const Objective& obj, const DesignVector& x);

// Total mass and thigh-to-shank mass ratio of a design (fixed parts included).
double design_total_mass(const DesignSpace& space, const DesignVector& x);
// The prosthesis's own mass: the total less the residual limb's.
double design_prosthesis_mass(const DesignSpace& space, const DesignVector& x);
double design_mass_ratio(const DesignSpace& space, const DesignVector& x);

}  // namespace limbmatch
