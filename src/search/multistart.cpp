#include "limbmatch/search/multistart.hpp"

#include <algorithm>
#include <cmath>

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
  }
  if (options.solvers.empty()) return out;
  const bool every_start =
      options.certify == RefineCertify::every_start || options.solvers.size() == 1;
  const std::size_t others = options.solvers.size() - 1;

  // Progress: each objective an equal share, within it the solves done over
  // those planned (planned grows when the certificates fall back to every
  // start; the fraction reported never goes back).
  double reported = 0.0;
  const auto report = [&](std::size_t o, std::size_t done, std::size_t planned) {
    const double f = (static_cast<double>(o) +
                      static_cast<double>(done) / static_cast<double>(std::max<std::size_t>(1, planned))) /
                     static_cast<double>(starts.size());
    reported = std::max(reported, std::min(1.0, f));
    if (progress && *progress) (*progress)(reported);
  };
  // One solve; false when the run must stop (cancelled).
  RefineOptions certifying = options;
  certifying.start_is_optimum = true;
  const auto run = [&](ObjectiveRefinement& r, std::size_t k, const Start& start, Solver solver,
                       bool certificate = false) {
    if (cancelled(cancel)) return false;
    RefineSolve solve;
    solve.start = k;
    solve.grid_index = start.grid_index;
    solve.report = refine(space, target, match, r.objective, start.x, solver,
                          certificate ? certifying : options, cancel);
    const bool stopped = solve.report.status == RefineStatus::cancelled;
    r.solves.push_back(std::move(solve));
    return !stopped;
  };

  for (std::size_t o = 0; o < starts.size(); ++o) {
    ObjectiveRefinement& r = out.objectives[o];
    const std::vector<Start>& st = starts[o];
    std::size_t done = 0;
    if (every_start) {
      const std::size_t planned = st.size() * options.solvers.size();
      for (std::size_t k = 0; k < st.size(); ++k)
        for (Solver solver : options.solvers) {
          if (!run(r, k, st[k], solver)) {
            out.cancelled = true;
            return out;
          }
          report(o, ++done, planned);
        }
      continue;
    }
    std::size_t planned = st.size() + others;
    for (std::size_t k = 0; k < st.size(); ++k) {
      if (!run(r, k, st[k], options.solvers[0])) {
        out.cancelled = true;
        return out;
      }
      report(o, ++done, planned);
    }
    // The first solver's best converged optimum (the earliest among equals).
    for (std::size_t i = 0; i < r.solves.size(); ++i) {
      const RefineReport& rep = r.solves[i].report;
      if (rep.status != RefineStatus::converged) continue;
      if (r.certified == ObjectiveRefinement::none ||
          rep.objective < r.solves[r.certified].report.objective)
        r.certified = i;
    }
    if (r.certified == ObjectiveRefinement::none) {
      // Nothing to certify: the other solvers try every start themselves.
      planned = st.size() * options.solvers.size();
      for (std::size_t k = 0; k < st.size(); ++k)
        for (std::size_t s = 1; s < options.solvers.size(); ++s) {
          if (!run(r, k, st[k], options.solvers[s])) {
            out.cancelled = true;
            return out;
          }
          report(o, ++done, planned);
        }
      continue;
    }
    const RefineSolve& best = r.solves[r.certified];
    const Start from{best.report.x, best.grid_index};
    const std::size_t k = best.start;
    const double f_best = best.report.objective;
    for (std::size_t s = 1; s < options.solvers.size(); ++s) {
      if (!run(r, k, from, options.solvers[s], true)) {
        out.cancelled = true;
        return out;
      }
      const RefineReport& cert = r.solves.back().report;
      if (cert.status == RefineStatus::converged) {
        ++r.certificates_converged;
        r.certificate_difference = std::max(
            r.certificate_difference,
            std::abs(cert.objective - f_best) / std::max(1.0, std::abs(f_best)));
      }
      report(o, ++done, planned);
    }
  }
  return out;
}

}  // namespace limbmatch
