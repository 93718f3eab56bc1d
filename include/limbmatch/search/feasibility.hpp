// Why a design space holds no design for a match, computed rather than
// guessed: the range of common factors lambda for which some design of the
// continuous space matches the level's coefficients scaled by lambda
// (a, d, e, f; with `full` also k, s). b and h are fixed by the link lengths
// and need no factor. A design matches `kinematic` or `full` at lambda = 1,
// `similar` at any lambda of its interval, so the range says which way the
// space misses: lambda_max < 1 means even its heaviest designs are too
// light, lambda_min > 1 that even its lightest are too heavy.
#pragma once

#include <string>

#include "limbmatch/core/cancellation.hpp"
#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/search/design_space.hpp"

namespace limbmatch {

struct ScaleRange {
  bool found = false;   // some design matched at some lambda
  double lo = 0.0;      // the smallest and largest lambda a design matched at [-]
  double hi = 0.0;
  double bound_lo = 0.0;  // what the variables' bounds alone allow (interval arithmetic):
  double bound_hi = 0.0;  // every feasible lambda lies in [bound_lo, bound_hi]
  int solves = 0;       // local solves run (each minimises or maximises lambda)
  int accepted = 0;     // of them, ended at a design matching to 1e-9
  bool cancelled = false;
};

// The smallest and largest lambda among local optima of min / max lambda
// subject to the scaled equalities, the bounds and the link constraints
// (NLopt SLSQP from the space's centre and 15 Halton points of its box,
// each in both directions: a few milliseconds). The problem is not convex,
// so the true range may be wider than the one found, never narrower than a
// found design proves. Throws InputError for a space that validate rejects.
ScaleRange feasible_scale_range(const DesignSpace& space, const Coefficients& target,
                                MatchLevel level, const Cancellation* cancel = nullptr);

// One or two sentences for a search that found no design: which target
// cannot be reached and the bound that would admit a design, e.g. "no
// design for lambda in [0.3, 0.5]; the smallest lambda a design of this
// space matches is 0.640 ..." or, when the range meets the job's, that the
// continuous space has designs between the grid's points.
std::string no_solution_explanation(const MatchSpec& match, const ScaleRange& range);

}  // namespace limbmatch
