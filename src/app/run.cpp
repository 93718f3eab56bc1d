#include "limbmatch/app/run.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <memory>

#include "limbmatch/app/results.hpp"
#include "limbmatch/io/output_files.hpp"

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

std::string short_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

}  // namespace

GridSize grid_size(const Job& job, std::string_view force_hint) {
  const SearchJob& s = job.search;
  GridSize g;
  g.points = grid_points(s.space, s.match, s.options);
  g.max_points = s.options.max_points;
  // On the threads the run would use (the job's search.threads).
  g.estimated_seconds = estimated_search_seconds(s.space, s.target, s.match, s.options,
                                                 resolve_threads(s.options.threads).used);
  g.within = static_cast<double>(g.points) <= g.max_points;
  if (!g.within)
    g.message = "the grid has " + std::to_string(g.points) + " points (roughly " +
                short_number(g.estimated_seconds) + " s), more than search.max_points = " +
                format_number(g.max_points) +
                "; coarsen the steps, raise max_points, or force the run (" +
                std::string(force_hint) + ")";
  return g;
}

std::string refinement_label(const Objective& objective, const RefineSolve& solve) {
  return "refined:" + objective.name() + ":" + to_string(solve.report.solver) + ":" +
         std::to_string(solve.start);
}

std::vector<Headline> headlines(const SearchJob& job, const RunReport& report) {
  std::vector<Headline> out;
  for (const Objective& objective : job.objectives) {
    Headline h;
    h.objective = objective;
    const std::string name = objective.name();
    const std::string refined = "refined:" + name + ":";
    for (std::size_t i = 0; i < report.designs.size(); ++i) {
      const ReportedDesign& d = report.designs[i];
      const bool grid = d.label == "best:" + name;
      if (!grid && d.label.rfind(refined, 0) != 0) continue;
      const double v = objective_value(job.space, objective, d.design.x);
      if (grid) {
        h.grid = i;
        h.grid_value = v;
      }
      // A refinement must beat the grid by more than round-off to be the
      // answer; among equals the first reported (the grid's) stays.
      const double margin = 1e-12 * std::max(1.0, std::abs(v));
      if (h.best == Headline::none || v < h.value - margin) {
        h.best = i;
        h.value = v;
      }
    }
    out.push_back(h);
  }
  return out;
}

RunReport run_job(const Job& job, const RunOptions& options) {
  RunReport report;
  report.run_id = new_run_id();
  const SearchJob& s = job.search;
  const Cancellation* cancel = options.cancel;
  // Every phase reports 0 as it starts and 1 once it has finished (not when
  // cancelled), whatever it reports between; the 1 is added only when the
  // phase did not report it itself (a phase with no work).
  auto last = std::make_shared<double>(0.0);  // the running phase's last fraction
  auto progress_of = [&](const char* phase) {
    ProgressCallback p;
    *last = 0.0;
    if (options.progress) {
      options.progress(phase, 0.0);
      p = [&options, phase, last](double f) {
        *last = f;  // the callbacks are serialised
        options.progress(phase, f);
      };
    }
    return p;
  };
  auto finished = [&](const char* phase) {
    if (options.progress && *last < 1.0) options.progress(phase, 1.0);
    report.finished.push_back(phase);
  };

  // Validate: one thread count for every phase, and the grid-size check.
  auto t0 = Clock::now();
  report.threads = resolve_threads(options.threads.value_or(s.options.threads));
  const GridSize grid = grid_size(job, options.force_hint);
  if (!grid.within && !options.force)
    throw InputError(job.source, {{"search.max_points", grid.message}});
  // Where the results go is checked now, not after the search.
  if (!options.output_dir.empty())
    if (auto problems = check_output_dir(options.output_dir); !problems.empty())
      throw InputError(options.output_dir, std::move(problems));
  report.phases.push_back({"validate", seconds_since(t0)});

  // Search.
  t0 = Clock::now();
  SearchOptions search_options = s.options;
  search_options.threads = report.threads.used;
  ProgressCallback search_progress = progress_of("search");
  report.summary =
      search(s.space, s.target, s.match, search_options, s.objectives, &search_progress, cancel);
  report.phases.push_back({"search", seconds_since(t0)});
  if (report.summary.cancelled) {
    report.cancelled = true;
    return report;
  }
  finished("search");
  if (report.summary.solutions == 0) {
    NoSolution none;
    none.range = feasible_scale_range(s.space, s.target, s.match.level, cancel);
    none.message = no_solution_explanation(s.match, none.range);
    report.no_solution = std::move(none);
  }

  for (const auto& b : report.summary.best)
    if (b.found) report.designs.push_back({"best:" + b.objective.name(), "grid", b.design, {}, {}});
  for (std::size_t i = 0; i < report.summary.pareto.size(); ++i)
    report.designs.push_back({"pareto:" + std::to_string(i), "grid", report.summary.pareto[i], {}, {}});
  const std::size_t sample_count = std::min(report.summary.sample.size(), job.verify.max_sample);
  for (std::size_t i = 0; i < sample_count; ++i)
    report.designs.push_back({"sample:" + std::to_string(i), "grid", report.summary.sample[i], {}, {}});

  // Refinement: every objective from its best grid designs, every solver.
  // Only a converged solve is a design; the others are reported as solves
  // (their x is no optimum and may be the start itself).
  if (s.refine_enabled) {
    t0 = Clock::now();
    const ProgressCallback refine_progress = progress_of("refine");
    MultistartRefinement m = refine_multistart(s.space, s.target, s.match, report.summary,
                                               s.refine, &refine_progress, cancel);
    report.refinements = std::move(m.objectives);
    for (const ObjectiveRefinement& o : report.refinements)
      for (const RefineSolve& solve : o.solves)
        if (solve.report.status == RefineStatus::converged)
          report.designs.push_back({refinement_label(o.objective, solve), "refine",
                                    kept_from(s.space, solve.report.x, solve.report.lambda),
                                    solve.report, {}});
    report.phases.push_back({"refine", seconds_since(t0)});
    if (m.cancelled) {
      report.cancelled = true;
      return report;
    }
    finished("refine");
  }

  report.headlines = headlines(s, report);

  // The nearest level: every budget's closest design (search/nearest.hpp),
  // started also from the lightest designs found so far, each deviation
  // recomputed from the design's own bodies; the designs join the reported
  // ones, so the verification below judges them too.
  if (s.nearest) {
    t0 = Clock::now();
    const ProgressCallback nearest_progress = progress_of("nearest");
    std::vector<DesignVector> starts;
    for (const ReportedDesign& d : report.designs)
      if (d.label == "best:min_mass" || d.label.rfind("refined:min_mass:", 0) == 0)
        starts.push_back(d.design.x);
    NearestReport n;
    n.result = solve_nearest(s.space, s.reference, s.match.lambda, *s.nearest,
                             job.verify.scenarios, {}, starts, &nearest_progress, cancel);
    if (n.result.cancelled || cancelled(cancel)) {
      report.phases.push_back({"nearest", seconds_since(t0)});
      report.nearest = std::move(n);
      report.cancelled = true;
      return report;
    }
    VerifyOptions bodies = job.verify;
    bodies.path = DynamicsPath::bodies;
    const std::vector<SimResult> body_runs = simulate_reference(s.reference, bodies, cancel);
    for (std::size_t i = 0; i < n.result.front.size(); ++i) {
      const NearestDesign& d = n.result.front[i];
      if (!d.found) {
        n.bodies.emplace_back();
        n.designs.push_back(Headline::none);
        continue;
      }
      n.bodies.push_back(design_deviation(s.space, d.x, bodies.scenarios, body_runs,
                                          s.nearest->deviation, DynamicsPath::bodies));
      n.path_difference =
          std::max(n.path_difference, std::abs(n.bodies.back().value - d.deviation.value));
      n.designs.push_back(report.designs.size());
      report.designs.push_back({"nearest:" + std::to_string(i), "nearest",
                                kept_from(s.space, d.x, d.lambda), {}, {}});
    }
    report.nearest = std::move(n);
    report.phases.push_back({"nearest", seconds_since(t0)});
    finished("nearest");
  }

  // Verification of every reported design against the reference.
  if (options.verify && job.verify.enabled && !report.designs.empty()) {
    t0 = Clock::now();
    VerifyOptions vo = job.verify;
    vo.threads = report.threads.used;
    vo.progress = progress_of("verify");
    report.reference_runs = simulate_reference(s.reference, vo, cancel);
    if (!cancelled(cancel)) {
      std::vector<Limb> limbs;
      for (const auto& d : report.designs) limbs.push_back(realize(s.space, d.design.x));
      const auto verdicts = verify_designs(limbs, report.reference_runs, s.match.level, vo, cancel);
      for (std::size_t i = 0; i < verdicts.size(); ++i) report.designs[i].verification = verdicts[i];
    }
    report.phases.push_back({"verify", seconds_since(t0)});
    if (cancelled(cancel)) {
      report.cancelled = true;
      return report;
    }
    finished("verify");
  }

  // A request that came after the last phase still stops the writing.
  if (cancelled(cancel)) {
    report.cancelled = true;
    return report;
  }
  if (!options.output_dir.empty()) {
    try {
      const ProgressCallback write_progress = progress_of("write");
      report.files = write_results(job, report, options.output_dir, cancel, &write_progress);
    } catch (const WriteCancelled&) {
      report.cancelled = true;  // the directory keeps the previous set
      return report;
    }
    report.interrupted_while_publishing = cancelled(cancel);
    finished("write");
  }
  return report;
}

}  // namespace limbmatch
