// `limbmatch run JOB --out DIR` (a design job end to end) and
// `limbmatch validate JOB` (check a job and say how large its grid is).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "interrupt.hpp"
#include "limbmatch/io/job.hpp"
#include "limbmatch/app/results.hpp"
#include "limbmatch/app/run.hpp"

namespace limbmatch::cli {

namespace {

// A rough, deliberately pessimistic cost per grid point of each method,
// measured on a 2-core machine (benchmarks/enumerate_bench), used only to say
// how long a refused grid would take.
double estimated_seconds(const SearchJob& job, std::uint64_t points) {
  const double per_point = job.options.method == SearchMethod::grid ? 2e-9 : 2e-8;
  return static_cast<double>(points) * per_point;
}

// Refuses a grid larger than the job's search.max_points unless forced.
void check_grid_size(const Job& job, bool force) {
  const SearchJob& s = job.search;
  const std::uint64_t points = grid_points(s.space, s.match, s.options);
  if (force || static_cast<double>(points) <= s.options.max_points) return;
  char text[256];
  std::snprintf(text, sizeof text,
                "the grid has %.3g points (roughly %.3g s), more than search.max_points = %.3g; "
                "coarsen the steps, raise max_points, or pass --force",
                static_cast<double>(points), estimated_seconds(s, points), s.options.max_points);
  throw InputError(job.source, {{"search", text}});
}

}  // namespace

void add_run(CLI::App& app, Action& action) {
  struct Args {
    std::string job, out;
    int threads = 0;
    bool quiet = false, force = false;
  };
  auto args = std::make_shared<Args>();
  auto* run = app.add_subcommand(
      "run", "Run a design job: search, refine, verify by simulation, write results to --out");
  run->add_option("JOB", args->job, "design job file (JSON)")->required();
  run->add_option("--out", args->out, "output directory (created; files are replaced whole)")
      ->required();
  run->add_option("--threads", args->threads, "worker threads (default: the job's, else all cores)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--quiet", args->quiet, "no progress on stderr");
  run->add_flag("--force", args->force, "run even a grid larger than search.max_points");
  run->callback([&action, args] {
    action = [args] {
      const auto t0 = std::chrono::steady_clock::now();
      const Job job = load_job(args->job);
      check_grid_size(job, args->force);
      const double validate_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      Cancellation cancel;
      const InterruptScope interrupts(cancel);  // Ctrl-C requests the token
      const bool show = !args->quiet && ::isatty(STDERR_FILENO);
      RunOptions options;
      options.threads = args->threads;
      options.cancel = &cancel;
      if (show)
        options.progress = [](const std::string& phase, double f) {
          std::fprintf(stderr, "\r%-8s %5.1f%%", phase.c_str(), 100.0 * f);
          std::fflush(stderr);
        };
      RunReport report = run_job(job, options);
      report.phases.insert(report.phases.begin(), {"validate", validate_seconds});
      if (show) std::fprintf(stderr, "\r%-20s\r", "");
      if (report.interrupted) {
        std::string done;
        for (const auto& p : report.finished) done += (done.empty() ? "" : ", ") + p;
        std::cerr << "limbmatch: interrupted; finished: " << (done.empty() ? "nothing" : done)
                  << "; no results written\n";
        return 1;
      }
      const auto files = write_results(job, report, args->out);
      std::size_t verified = 0, checked = 0;
      for (const auto& d : report.designs)
        if (d.verification) ++checked, verified += d.verification->verified ? 1 : 0;
      if (!args->quiet)
        std::cerr << "limbmatch: " << report.summary.solutions << " solutions in "
                  << report.summary.points << " grid points; " << verified << " of " << checked
                  << " reported designs verified; wrote " << files.size() << " files to "
                  << args->out << '\n';
      return 0;
    };
  });

  auto vargs = std::make_shared<Args>();
  auto* validate = app.add_subcommand(
      "validate", "Check a design job and print the grid size it would test (JSON)");
  validate->add_option("JOB", vargs->job, "design job file (JSON)")->required();
  validate->callback([&action, vargs] {
    action = [vargs] {
      const Job job = load_job(vargs->job);
      const SearchJob& s = job.search;
      const std::uint64_t points = grid_points(s.space, s.match, s.options);
      Json out = {{"valid", true},
                  {"grid_points", points},
                  {"max_points", s.options.max_points},
                  {"within_max_points", static_cast<double>(points) <= s.options.max_points},
                  {"estimated_search_seconds", estimated_seconds(s, points)},
                  {"match", std::string(to_string(s.match.level))},
                  {"method", to_string(s.options.method)}};
      std::cout << out.dump(2) << '\n';
      return 0;
    };
  });
}

}  // namespace limbmatch::cli
