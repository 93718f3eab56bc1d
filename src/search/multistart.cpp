#include "limbmatch/search/multistart.hpp"

namespace limbmatch {

DesignVector design_space_centre(const DesignSpace& space) {
  DesignVector centre;
  for (const DesignLink* link : {&space.thigh, &space.shank})
    for (const FreeMass& fm : link->free) {
      centre.push_back(0.5 * (fm.mass.lo + fm.mass.hi));
      centre.push_back(0.5 * (fm.position.lo + fm.position.hi));
    }
  return centre;
}

MultistartRefinement refine_multistart(const DesignSpace& space, const Coefficients& target,
                                       const MatchSpec& match, const SearchSummary& summary,
                                       const RefineOptions& options,
                                       const ProgressCallback* progress,
                                       const Cancellation* cancel) {
  struct Start {
    DesignVector x;
    std::optional<std::uint64_t> grid_index;
  };
  MultistartRefinement out;
  std::vector<std::vector<Start>> starts;
  std::size_t total = 0;
  for (std::size_t o = 0; o < summary.best.size(); ++o) {
    const ObjectiveBest& best = summary.best[o];
    ObjectiveRefinement r;
    r.objective = best.objective;
    r.grid_found = best.found;
    r.grid_best = best.found ? best.value : 0.0;
    out.objectives.push_back(std::move(r));
    std::vector<Start>& s = starts.emplace_back();
    for (const KeptDesign& d : refinement_starts(space, summary, o, options.starts))
      s.push_back({d.x, d.index});
    if (s.empty() && options.starts > 0) s.push_back({design_space_centre(space), std::nullopt});
    total += s.size() * options.solvers.size();
  }
  std::size_t done = 0;
  for (std::size_t o = 0; o < starts.size(); ++o) {
    ObjectiveRefinement& r = out.objectives[o];
    for (std::size_t k = 0; k < starts[o].size(); ++k) {
      for (Solver solver : options.solvers) {
        if (cancelled(cancel)) {
          out.cancelled = true;
          return out;
        }
        RefineSolve solve;
        solve.start = k;
        solve.grid_index = starts[o][k].grid_index;
        solve.report =
            refine(space, target, match, r.objective, starts[o][k].x, solver, options, cancel);
        const bool stopped = solve.report.status == RefineStatus::cancelled;
        r.solves.push_back(std::move(solve));
        if (stopped) {
          out.cancelled = true;
          return out;
        }
        ++done;
        if (progress && *progress)
          (*progress)(static_cast<double>(done) / static_cast<double>(total));
      }
    }
  }
  return out;
}

}  // namespace limbmatch
