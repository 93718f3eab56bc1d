// `limbmatch run JOB --out DIR` (a design job end to end) and
// `limbmatch validate JOB` (check a job and say how large its grid is).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>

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

const char* const kExitCodes =
    "0 success; 1 the run failed or was interrupted (Ctrl-C); 2 bad input (the problems are "
    "named by JSON path on stderr) or a bad command line";

std::string help_footer(const std::string& example, const std::string& input,
                        const std::string& exit_codes) {
  return "\nExample:\n  " + example + "\n\nInput:\n  " + input + "\n\nExit codes:\n  " +
         exit_codes + "\n";
}

void add_progress_option(CLI::App& cmd, std::string& mode) {
  cmd.add_option("--progress", mode,
                 "progress on stderr: terminal (default: a line redrawn in place, only when "
                 "stderr is a terminal), json (one JSON object per line, always; see README "
                 "\"Progress\") or none")
      ->check(CLI::IsMember({"terminal", "json", "none"}));
}

namespace {

// Four significant digits, for the summary lines.
std::string format_number_short(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", x);
  return text;
}

using Clock = std::chrono::steady_clock;

bool show_terminal(const std::string& mode) {
  return mode == "terminal" && ::isatty(STDERR_FILENO);
}

// "1h02m", "3m05s", "42s"; "?" while unknown.
std::string eta_text(double s) {
  if (!(s >= 0.0) || !std::isfinite(s)) return "?";
  const long t = std::lround(s);
  char text[32];
  if (t >= 3600)
    std::snprintf(text, sizeof text, "%ldh%02ldm", t / 3600, t / 60 % 60);
  else if (t >= 60)
    std::snprintf(text, sizeof text, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(text, sizeof text, "%lds", t);
  return text;
}

}  // namespace

ProgressSink progress_sink(const std::string& mode, std::ostream& out) {
  if (mode != "json" && !show_terminal(mode)) return {};
  struct State {
    std::mutex mutex;
    Clock::time_point run_start = Clock::now(), phase_start = run_start, last_line{};
    std::string phase;
    double fraction = 0.0;
  };
  auto state = std::make_shared<State>();
  const bool json = mode == "json";
  return [state, json, &out](const std::string& phase, double f) {
    std::lock_guard<std::mutex> lock(state->mutex);
    const auto now = Clock::now();
    const bool starts = phase != state->phase;
    if (starts) {
      state->phase = phase;
      state->phase_start = now;
      state->fraction = 0.0;
    }
    f = std::clamp(f, state->fraction, 1.0);  // never backwards
    const bool ends = f >= 1.0 && state->fraction < 1.0;
    state->fraction = f;
    // At most 10 lines a second, besides each phase's first and last.
    if (!starts && !ends && now - state->last_line < std::chrono::milliseconds(100)) return;
    state->last_line = now;
    const double elapsed = std::chrono::duration<double>(now - state->phase_start).count();
    // Linear in work, so the rate so far predicts the rest.
    const double eta = f >= 1.0 ? 0.0 : f > 0.0 ? elapsed * (1.0 - f) / f : -1.0;
    if (json) {
      Json line = {{"phase", phase},
                   {"fraction", f},
                   {"elapsed", elapsed},
                   {"eta", eta >= 0.0 ? Json(eta) : Json(nullptr)},
                   {"run_elapsed", std::chrono::duration<double>(now - state->run_start).count()}};
      out << line.dump() << '\n' << std::flush;
    } else {
      out << "\r" << phase << std::string(phase.size() < 8 ? 8 - phase.size() : 0, ' ');
      char pct[16];
      std::snprintf(pct, sizeof pct, " %5.1f%%", 100.0 * f);
      out << pct << "  ETA " << eta_text(eta) << "      " << std::flush;
    }
  };
}

void finish_progress(const std::string& mode) {
  if (show_terminal(mode)) std::fprintf(stderr, "\r%-40s\r", "");
}

std::vector<std::string> answer_lines(const Job& job, const RunReport& report) {
  std::vector<std::string> out;
  const double healthy = total_mass(job.search.reference);
  if (report.no_solution) out.push_back(report.no_solution->message);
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
  if (report.nearest && job.search.nearest) {
    // The front: per budget the deviation in degrees and milliseconds.
    constexpr double deg = 180.0 / 3.14159265358979323846;
    const NearestResult& r = report.nearest->result;
    const std::string kind = to_string(job.search.nearest->kind);
    if (r.similar_found)
      out.push_back("nearest: the lightest similar design has " + kind + " " +
                    format_number_short(r.similar_budget) + " kg (deviation 0)");
    for (std::size_t i = 0; i < r.front.size(); ++i) {
      const NearestDesign& d = r.front[i];
      std::string line = "nearest: " + kind + " <= " + format_number_short(d.budget) + " kg: ";
      if (!d.found) {
        out.push_back(line + "no design");
        continue;
      }
      const SwingDeviation& v = report.nearest->bodies[i];
      line += format_number_short(d.total_mass) + " kg in all, prosthesis " +
              format_number_short(d.prosthesis_mass) + " kg; hip " +
              format_number_short(v.hip_max * deg) + " deg, knee " +
              format_number_short(v.knee_max * deg) + " deg (rms " +
              format_number_short(v.hip_rms * deg) + ", " + format_number_short(v.knee_rms * deg) +
              "), events " + format_number_short(v.event_time * 1e3) + " ms" +
              (d.similar ? " [similar]" : "");
      out.push_back(std::move(line));
    }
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
    std::string job, out, progress = "terminal";
    int threads = -1;
    bool quiet = false, force = false;
  };
  auto args = std::make_shared<Args>();
  auto* run = app.add_subcommand(
      "run", "Run a design job: search, refine, verify by simulation, write results to --out");
  run->footer(help_footer(
      "limbmatch run problems/sys_h_kinematic.json --out results --progress json",
      "a design job (JSON, \"limbmatch\": 1; schema/job.schema.json, README \"Design jobs\"): "
      "reference, design space, match, search, objectives, refine, verify, output. Writes "
      "results.json, designs.csv, trajectory_*.csv and manifest.json to --out.",
      kExitCodes));
  run->add_option("JOB", args->job, "design job file (JSON)")->required();
  run->add_option("--out", args->out, "output directory (created; files are replaced whole)")
      ->required();
  add_threads_option(*run, args->threads);
  run->add_flag("--quiet", args->quiet, "no progress or summary on stderr (--progress json "
                                        "still prints its lines)");
  add_progress_option(*run, args->progress);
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
      const std::string progress =
          args->quiet && args->progress == "terminal" ? "none" : args->progress;
      options.progress = progress_sink(progress);
      options.cancel = &cancel;
      RunReport report;
      {
        const InterruptScope interrupts(cancel);
        report = run_job(job, options);
      }
      finish_progress(progress);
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
  validate->footer(help_footer(
      "limbmatch validate problems/sys_h_kinematic_grid.json",
      "a design job (JSON, as for run; schema/job.schema.json). Prints valid, grid_points, "
      "max_points, within_max_points, estimated_search_seconds (on the job's threads), match "
      "and method, and the refusal when the grid is too large.",
      "0 success: the job is valid (even with a grid larger than max_points: see "
      "within_max_points); "
      "2 bad input (every problem named by JSON path on stderr) or a bad command line"));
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
