#include "limbmatch/app/run.hpp"

#include <algorithm>
#include <chrono>

#include "limbmatch/core/threads.hpp"

namespace limbmatch {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

KeptDesign kept_from(const DesignSpace& space, const DesignVector& x, double lambda) {
  KeptDesign k;
  k.x = x;
  k.lambda = lambda;
  k.total_mass = design_total_mass(space, x);
  k.mass_ratio = design_mass_ratio(space, x);
  return k;
}

// Starting points for objective `which`: the kept grid designs best for it
// (search.hpp), or the centre of the space when the grid found nothing.
std::vector<DesignVector> refine_starts(const SearchJob& job, const SearchSummary& summary,
                                        std::size_t which) {
  std::vector<DesignVector> starts;
  for (const KeptDesign& d : refinement_starts(job.space, summary, which, job.refine.starts))
    starts.push_back(d.x);
  if (starts.empty() && job.refine.starts > 0) {
    DesignVector centre;
    for (const DesignLink* link : {&job.space.thigh, &job.space.shank})
      for (const FreeMass& fm : link->free) {
        centre.push_back(0.5 * (fm.mass.lo + fm.mass.hi));
        centre.push_back(0.5 * (fm.position.lo + fm.position.hi));
      }
    starts.push_back(centre);
  }
  return starts;
}

}  // namespace

RunReport run_job(const Job& job, const RunOptions& options) {
  RunReport report;
  const SearchJob& s = job.search;
  const int threads = options.threads > 0 ? options.threads : s.options.threads;
  report.threads = resolve_threads(threads).used;
  const Cancellation* cancel = options.cancel;

  // Search.
  auto t0 = Clock::now();
  SearchOptions search_options = s.options;
  search_options.threads = threads;
  ProgressCallback progress;
  if (options.progress) progress = [&](double f) { options.progress("search", f); };
  report.summary =
      search(s.space, s.target, s.match, search_options, s.objectives, &progress, cancel);
  report.phases.push_back({"search", seconds_since(t0)});
  if (report.summary.cancelled) {
    report.interrupted = true;
    return report;
  }
  report.finished.push_back("search");

  for (const auto& b : report.summary.best)
    if (b.found) report.designs.push_back({"best:" + b.objective.name(), "grid", b.design, {}, {}});
  for (std::size_t i = 0; i < report.summary.pareto.size(); ++i)
    report.designs.push_back({"pareto:" + std::to_string(i), "grid", report.summary.pareto[i], {}, {}});
  const std::size_t sample_count = std::min(report.summary.sample.size(), job.verify.max_sample);
  for (std::size_t i = 0; i < sample_count; ++i)
    report.designs.push_back({"sample:" + std::to_string(i), "grid", report.summary.sample[i], {}, {}});

  // Refinement: every objective from its best grid designs, every solver.
  if (s.refine_enabled) {
    t0 = Clock::now();
    std::size_t done = 0, total = 0;
    std::vector<std::vector<DesignVector>> starts;
    for (std::size_t o = 0; o < s.objectives.size(); ++o) {
      starts.push_back(refine_starts(s, report.summary, o));
      total += starts.back().size() * s.refine.solvers.size();
    }
    for (std::size_t o = 0; o < s.objectives.size() && !cancelled(cancel); ++o) {
      for (std::size_t k = 0; k < starts[o].size() && !cancelled(cancel); ++k) {
        for (Solver solver : s.refine.solvers) {
          RefineReport r = refine(s.space, s.target, s.match, s.objectives[o], starts[o][k], solver,
                                  s.refine, cancel);
          const std::string label = "refined:" + s.objectives[o].name() + ":" +
                                    to_string(solver) + ":" + std::to_string(k);
          // Only a converged solve is a design; the others are reported as
          // solves (their x is no optimum and may be the start itself).
          if (r.status == RefineStatus::converged)
            report.designs.push_back(
                {label, "refine", kept_from(s.space, r.x, r.lambda), r, {}});
          else
            report.unconverged.push_back({label, std::move(r)});
          if (options.progress) options.progress("refine", static_cast<double>(++done) / total);
        }
      }
    }
    report.phases.push_back({"refine", seconds_since(t0)});
    if (cancelled(cancel)) {
      report.interrupted = true;
      return report;
    }
    report.finished.push_back("refine");
  }

  // Verification of every reported design against the reference.
  if (job.verify.enabled && !report.designs.empty()) {
    t0 = Clock::now();
    VerifyOptions vo = job.verify;
    vo.threads = threads;
    if (options.progress) vo.progress = [&](double f) { options.progress("verify", f); };
    report.reference_runs = simulate_reference(s.reference, vo, cancel);
    std::vector<Limb> limbs;
    for (const auto& d : report.designs) limbs.push_back(realize(s.space, d.design.x));
    const auto verdicts = verify_designs(limbs, report.reference_runs, s.match.level, vo, cancel);
    for (std::size_t i = 0; i < verdicts.size(); ++i) report.designs[i].verification = verdicts[i];
    report.phases.push_back({"verify", seconds_since(t0)});
    if (cancelled(cancel)) {
      report.interrupted = true;
      return report;
    }
    report.finished.push_back("verify");
  }
  return report;
}

}  // namespace limbmatch
