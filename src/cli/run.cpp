// `limbmatch run JOB --out DIR` (a design job end to end) and
// `limbmatch validate JOB` (check a job and say how large its grid is).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "interrupt.hpp"
#include "limbmatch/app/run.hpp"
#include "limbmatch/app/validation.hpp"
#include "limbmatch/io/job.hpp"

namespace limbmatch::cli {

void add_threads_option(CLI::App& cmd, int& threads) {
  cmd.add_option("--threads", threads,
                 "worker threads, 0 = all cores (default: the job's search.threads, whose "
                 "default is 0); at most the cores available")
      ->check(CLI::NonNegativeNumber);
}

std::optional<int> threads_override(int threads) {
  return threads >= 0 ? std::optional<int>(threads) : std::nullopt;
}

namespace {

// Four significant digits, for the summary lines.
std::string format_number_short(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", x);
  return text;
}

bool show_progress(bool quiet) { return !quiet && ::isatty(STDERR_FILENO); }

}  // namespace

std::function<void(const std::string&, double)> terminal_progress(bool quiet) {
  if (!show_progress(quiet)) return {};
  return [](const std::string& phase, double f) {
    std::fprintf(stderr, "\r%-8s %5.1f%%", phase.c_str(), 100.0 * f);
    std::fflush(stderr);
  };
}

void finish_progress(bool quiet) {
  if (show_progress(quiet)) std::fprintf(stderr, "\r%-20s\r", "");
}

std::vector<std::string> answer_lines(const Job& job, const RunReport& report) {
  std::vector<std::string> out;
  const double healthy = total_mass(job.search.reference);
  for (const Headline& h : report.headlines) {
    std::string line = h.objective.name() + ": ";
    if (h.best == Headline::none) {
      out.push_back(line + "no design");
      continue;
    }
    const ReportedDesign& d = report.designs[h.best];
    const double prosthesis = design_prosthesis_mass(job.search.space, d.design.x);
    line += format_number_short(d.design.total_mass) + " kg in all, prosthesis " +
            format_number_short(prosthesis) + " kg";
    if (healthy > 0.0) {
      const double saving = healthy - d.design.total_mass;
      if (std::abs(saving) <= 1e-9 * healthy)
        line += ", the healthy leg's mass";
      else
        line += ", " + format_number_short(std::abs(saving)) + " kg (" +
                format_number_short(100.0 * std::abs(saving) / healthy) + " %) " +
                (saving >= 0.0 ? "lighter" : "heavier") + " than the healthy leg";
    }
    line += " [" + d.label;
    if (h.grid != Headline::none && h.grid != h.best)
      line += "; grid best " + format_number_short(report.designs[h.grid].design.total_mass) + " kg";
    line += "]";
    out.push_back(std::move(line));
  }
  return out;
}

std::string finished_phases(const RunReport& report) {
  std::string done;
  for (const auto& p : report.finished) done += (done.empty() ? "" : ", ") + p;
  return done.empty() ? "nothing" : done;
}

void add_run(CLI::App& app, Action& action) {
  struct Args {
    std::string job, out;
    int threads = -1;
    bool quiet = false, force = false;
  };
  auto args = std::make_shared<Args>();
  auto* run = app.add_subcommand(
      "run", "Run a design job: search, refine, verify by simulation, write results to --out");
  run->add_option("JOB", args->job, "design job file (JSON)")->required();
  run->add_option("--out", args->out, "output directory (created; files are replaced whole)")
      ->required();
  add_threads_option(*run, args->threads);
  run->add_flag("--quiet", args->quiet, "no progress on stderr");
  run->add_flag("--force", args->force, "run even a grid larger than search.max_points");
  run->callback([&action, args] {
    action = [args] {
      const Job job = load_job(args->job);
      Cancellation cancel;
      RunOptions options;
      options.threads = threads_override(args->threads);
      options.force = args->force;
      options.force_hint = "--force";
      options.output_dir = args->out;
      options.progress = terminal_progress(args->quiet);
      options.cancel = &cancel;
      RunReport report;
      {
        const InterruptScope interrupts(cancel);
        report = run_job(job, options);
      }
      finish_progress(args->quiet);
      if (!report.threads.note.empty() && !args->quiet)
        std::cerr << "limbmatch: " << report.threads.note << '\n';
      if (report.cancelled) {
        std::cerr << "limbmatch: interrupted; finished: " << finished_phases(report)
                  << "; no results written (" << args->out << " keeps what it held)\n";
        return 1;
      }
      if (report.interrupted_while_publishing)
        std::cerr << "limbmatch: interrupted while publishing the results: too late to stop, "
                     "the set in " << args->out << " is complete\n";
      std::size_t verified = 0, checked = 0;
      for (const auto& d : report.designs)
        if (d.verification) ++checked, verified += d.verification->verified ? 1 : 0;
      if (!args->quiet) {
        std::cerr << "limbmatch: " << report.summary.solutions << " solutions in "
                  << report.summary.points << " grid points; " << verified << " of " << checked
                  << " reported designs verified; wrote " << report.files.size() << " files to "
                  << args->out << '\n';
        for (const std::string& line : answer_lines(job, report)) std::cerr << "  " << line << '\n';
      }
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
      const Json out = validation_json(job, "--force");
      std::cout << out.dump(2) << '\n';
      return 0;
    };
  });
}

}  // namespace limbmatch::cli
