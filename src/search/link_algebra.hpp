// The per-link algebra of the enumeration (internal to the search layer):
// a link's moments from its variables, bound tests with the tie tolerance,
// and the closed-form solves of two free masses for their masses (given
// their positions) or their positions (given their masses). Pure functions
// of a link and its variables, each tested on its own
// (tests/link_algebra_test.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "enumerate.hpp"

namespace limbmatch::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The link's moments accumulated in the order realize() + moments() use
// (fixed point masses, free masses, segments), so that the sums agree bit for
// bit with coefficients(realize(space, x)).
LinkMoments link_moments(const DesignLink& link, const double* vars);

// The tie tolerance (kTieTolerance) on a free mass's mass and on a link's
// positions, in their units.
inline double mass_tie(const FreeMass& fm) {
  return kTieTolerance * std::max(1.0, std::abs(fm.mass.hi));
}
inline double position_tie(const DesignLink& link) {
  return kTieTolerance * std::max(1.0, link.length);
}

inline bool within(double x, Range r, double tie) { return x >= r.lo - tie && x <= r.hi + tie; }

// Narrows `t` to where bounds.lo - tie <= a + t * b <= bounds.hi + tie;
// false when nothing is left.
bool narrow(Range& t, double a, double b, Range bounds, double tie);

// The absolute positions r of a link's free masses from its variables, and
// whether every position variable is in range and every mass on the link.
bool positions_ok(const DesignLink& link, const double* vars, double* r);

// Target moments of a link: what its free masses must add to the fixed
// parts, as (M, S, J) = base + lambda * slope - M2 * coupling.
struct LinkTarget {
  double M = 0.0, S = 0.0, J = 0.0;   // at lambda = 1 (kinematic, full: the target)
  double S0 = 0.0, J0 = 0.0;          // similar: S = S0 + lambda * Sl - M2 * Sc
  double Sl = 0.0, Jl = 0.0;
  double Sc = 0.0, Jc = 0.0;          // thigh: M2's share (l1, l1^2); shank: 0
};

// 2x2 system of two free masses at r0, r1: m0 r0 + m1 r1 = S, m0 r0^2 + m1 r1^2 = J.
struct TwoMass {
  double det = 0.0, r0 = 0.0, r1 = 0.0;
  void solve(double S, double J, double& m0, double& m1) const {
    m0 = (r1 * r1 * S - r1 * J) / det;
    m1 = (r0 * J - r0 * r0 * S) / det;
  }
};

// The system of two masses at absolute positions r[0], r[1]; false when it is
// singular (a mass at the joint, or both at one point).
bool two_mass(const DesignLink& link, const double* r, TwoMass& t);

// Full level, two free masses: given the first position, the second position
// and both masses follow from (M, S, J). Returns false without a solution;
// sets `degenerate` when every mass sits at the first position.
bool solve_last_position(const DesignLink& link, const LinkTarget& tg, LinkVars& x,
                         bool& degenerate);

// Whether every free mass's mass lies in its range (within the tie).
bool masses_ok(const DesignLink& link, const LinkVars& x);

// Grid method: can the link's partial assignment (free masses [0, done)) still
// reach moments within the box? Remaining masses are bounded by their ranges
// and by the link; never false for what round-off could accept.
struct MomentBox {
  Range M{-kInf, kInf}, S{-kInf, kInf}, J{-kInf, kInf};
};
bool reachable(const DesignLink& link, const LinkVars& x, std::size_t done, const MomentBox& box);

// Two masses m0 = x[0], m1 = x[2] with given S and J: their positions in
// closed form. With M = m0 + m1, the centre r = S / M and the separation
// delta, J = M r^2 + (m0 m1 / M) delta^2; root 0 puts the second mass distal
// (delta >= 0), root 1 proximal. Returns the number of roots written to
// `out` (0-2); sets `degenerate` when a mass is zero (its position is then
// free).
int solve_positions(const DesignLink& link, double S, double J, LinkVars& x,
                    std::array<LinkVars, 2>& out, bool& degenerate);

}  // namespace limbmatch::detail
