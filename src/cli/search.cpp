// `limbmatch search JOB.json [--threads N] [--force]`: a design job's search
// and refinement without verification or files (run_job), its summary as
// JSON on stdout. Progress goes to stderr, and only when stderr is a
// terminal; Ctrl-C stops it (exit 1, nothing printed).
#include <iostream>
#include <string>

#include "commands.hpp"
#include "interrupt.hpp"
#include "limbmatch/app/results.hpp"
#include "limbmatch/app/run.hpp"
#include "limbmatch/io/job.hpp"

namespace limbmatch::cli {

void add_search(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("search", "Search a design job's design space; print the summary "
                                           "(counts, best designs, Pareto set, sample) as JSON");
  auto file = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(-1);
  auto force = std::make_shared<bool>(false);
  auto progress = std::make_shared<std::string>("terminal");
  cmd->footer(help_footer(
      "limbmatch search problems/sys_h_kinematic.json --threads 2 > summary.json",
      "a design job (JSON, \"limbmatch\": 1; schema/job.schema.json, README \"Design search\"); "
      "its verify and output sections are not used.",
      kExitCodes));
  cmd->add_option("JOB", *file, "design job file")->required();
  add_threads_option(*cmd, *threads);
  cmd->add_flag("--force", *force, "search even a grid larger than the job's max_points");
  add_progress_option(*cmd, *progress);
  cmd->callback([&action, file, threads, force, progress] {
    action = [file, threads, force, progress] {
      const Job job = load_job(*file);
      Cancellation cancel;
      RunOptions options;
      options.threads = threads_override(*threads);
      options.force = *force;
      options.force_hint = "--force";
      options.verify = false;
      options.progress = progress_sink(*progress);
      options.cancel = &cancel;
      RunReport report;
      {
        const InterruptScope interrupts(cancel);
        report = run_job(job, options);
      }
      finish_progress(*progress);
      if (!report.threads.note.empty()) std::cerr << "limbmatch: " << report.threads.note << '\n';
      if (report.cancelled) {
        std::cerr << "limbmatch: interrupted; finished: " << finished_phases(report)
                  << "; nothing printed\n";
        return 1;
      }
      write_search_json(std::cout, job, report);
      return 0;
    };
  });
}

}  // namespace limbmatch::cli
