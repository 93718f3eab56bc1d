// `limbmatch search JOB.json [--threads N] [--force]`: enumerate a design
// job's design space and print the search summary as JSON, with the
// multi-start refinement of every objective when the job enables it. Progress goes to
// stderr, and only when stderr is a terminal.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include "commands.hpp"
#include "limbmatch/io/design_json.hpp"
#include "limbmatch/io/search_json.hpp"
#include "limbmatch/search/refine.hpp"
#include "limbmatch/search/search.hpp"

namespace limbmatch::cli {

namespace {

// Writes `doc` (the summary dumped with indent 2, its "pareto" empty) with
// the Pareto designs in place, each dumped on its own and indented to its
// depth: the same text as dumping the whole document, without building it.
void write_with_pareto(std::ostream& os, const std::string& doc, const SearchJob& job,
                       const std::vector<KeptDesign>& pareto) {
  const std::string empty = "\n  \"pareto\": []";
  const std::size_t at = doc.find(empty);
  if (pareto.empty() || at == std::string::npos) {
    os << doc;
    return;
  }
  os.write(doc.data(), static_cast<std::streamsize>(at));
  os << "\n  \"pareto\": [";
  for (std::size_t i = 0; i < pareto.size(); ++i) {
    std::string d = design_json(job.space, job.target, job.match, pareto[i]).dump(2);
    os << (i == 0 ? "\n    " : ",\n    ");
    // Strings carry no raw newline (JSON escapes it): every newline is layout.
    for (char c : d) {
      os.put(c);
      if (c == '\n') os << "    ";
    }
  }
  os << "\n  ]";
  os << doc.substr(at + empty.size());
}

}  // namespace

void add_search(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("search", "Search a design job's design space; print the summary "
                                           "(counts, best designs, Pareto set, sample) as JSON");
  auto file = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(-1);
  auto force = std::make_shared<bool>(false);
  cmd->add_option("JOB", *file, "design job file")->required();
  cmd->add_option("--threads", *threads, "worker threads (0 = all cores; default: the job's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--force", *force, "search even a grid larger than the job's max_points");
  cmd->callback([&action, file, threads, force] {
    action = [file, threads, force] {
      const Json doc = load_json_file(*file);
      Diagnostics diag;
      SearchJob job = parse_search_job(doc, diag);
      diag.throw_if_any(*file);
      if (*threads >= 0) job.options.threads = *threads;
      const std::uint64_t points = grid_points(job.space, job.match, job.options);
      if (!*force && static_cast<double>(points) > job.options.max_points) {
        diag.add("search.max_points", "the grid has " + std::to_string(points) +
                                          " points, more than max_points = " +
                                          format_number(job.options.max_points) +
                                          "; raise it, coarsen the grid or pass --force");
        diag.throw_if_any(*file);
      }
      ProgressCallback progress;
      if (::isatty(STDERR_FILENO))
        progress = [last = -1](double f) mutable {
          const int pct = static_cast<int>(f * 100.0);
          if (pct != last) {
            last = pct;
            std::fprintf(stderr, "\rsearch: %3d%%", pct);
            if (pct >= 100) std::fprintf(stderr, "\n");
          }
        };
      SearchSummary s =
          search(job.space, job.target, job.match, job.options, job.objectives, &progress);
      // The Pareto set grows with the grid (4262 designs at 4 mm); it is
      // written design by design below rather than held as one document.
      std::vector<KeptDesign> pareto = std::move(s.pareto);
      s.pareto.clear();
      Json out = search_summary_json(job.space, job.target, job.match, s);
      s.pareto = std::move(pareto);
      if (job.refine_enabled) {
        // Multi-start refinement of each objective from its best kept designs.
        out["refine"] = Json::array();
        for (std::size_t i = 0; i < s.best.size(); ++i) {
          Json o;
          o["objective"] = s.best[i].objective.name();
          o["grid_best"] = s.best[i].found ? Json(s.best[i].value) : Json();
          o["solves"] = Json::array();
          for (const KeptDesign& start :
               refinement_starts(job.space, s, i, job.refine.starts))
            for (Solver solver : job.refine.solvers) {
              Json r = refine_report_json(
                  job.space, refine(job.space, job.target, job.match, s.best[i].objective,
                                    start.x, solver, job.refine));
              r["start_index"] = start.index;
              o["solves"].push_back(r);
            }
          out["refine"].push_back(o);
        }
      }
      write_with_pareto(std::cout, out.dump(2), job, s.pareto);
      std::cout << '\n';
      return 0;
    };
  });
}

}  // namespace limbmatch::cli
