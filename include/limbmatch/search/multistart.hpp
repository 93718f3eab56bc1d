// Multi-start refinement of a search's objectives: every objective is refined
// from its best kept grid designs (refinement_starts), or from the centre of
// the design space when the grid kept none, by the first solver of the
// options; each further solver then solves once from the first solver's best
// optimum, a second solver's certificate of it (options.certify = best, the
// default), or from every start as well (every_start). The solves are run one
// after another, in a fixed order, so the result does not depend on the
// thread count.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "limbmatch/core/cancellation.hpp"
#include "limbmatch/search/refine.hpp"
#include "limbmatch/search/search.hpp"

namespace limbmatch {

struct RefineSolve {
  std::size_t start = 0;                    // the start's rank among its objective's starts
  std::optional<std::uint64_t> grid_index;  // the start's grid index; none for the centre
  RefineReport report;
};

struct ObjectiveRefinement {
  Objective objective;
  bool grid_found = false;          // the grid kept a design for this objective
  double grid_best = 0.0;           // its objective value (when grid_found)
  std::vector<RefineSolve> solves;  // the first solver start by start, then the others
                                    // (every_start: start by start, each with every solver)
  // certify = best: the first solver's best converged solve (index into
  // solves) and the certificates' largest relative difference from its
  // objective value, |f - f_best| / max(1, |f_best|), over the certificates
  // that converged; none when the first solver converged nowhere.
  static constexpr std::size_t none = static_cast<std::size_t>(-1);
  std::size_t certified = none;
  double certificate_difference = 0.0;
  std::size_t certificates_converged = 0;
};

struct MultistartRefinement {
  std::vector<ObjectiveRefinement> objectives;  // one per summary.best entry, in order
  bool cancelled = false;  // stopped by the token: the solves listed are those that ran
};

// The middle of every variable's range (a start when the grid found nothing).
DesignVector design_space_centre(const DesignSpace& space);

// options.starts starts per objective of `summary` (which names the
// objectives), each refined by every solver. `progress` hears the fraction of
// solves done; `cancel` is checked between solves and inside each solve.
MultistartRefinement refine_multistart(const DesignSpace& space, const Coefficients& target,
                                       const MatchSpec& match, const SearchSummary& summary,
                                       const RefineOptions& options,
                                       const ProgressCallback* progress = nullptr,
                                       const Cancellation* cancel = nullptr);

}  // namespace limbmatch
