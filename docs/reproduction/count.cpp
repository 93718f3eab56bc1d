// limbmatch_reproduce_count JOB.json: the exact solution count of a design
// job's grid without visiting the solutions (count_solutions), as JSON on
// stdout. The reproduction document uses it for grids too fine to enumerate
// (Sys H at 1 mm: ~1.3e10 position tuples); `limbmatch search` gives the same
// count on grids it can enumerate.
#include <cstdio>
#include <exception>
#include <iostream>

#include <nlohmann/json.hpp>

#include "limbmatch/search/count.hpp"
#include "limbmatch/search/search.hpp"
#include "limbmatch/io/search_json.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: limbmatch_reproduce_count JOB.json\n";
    return 2;
  }
  try {
    limbmatch::Diagnostics diag;
    limbmatch::SearchJob job = limbmatch::parse_search_job(limbmatch::load_json_file(argv[1]), diag);
    diag.throw_if_any(argv[1]);
    const limbmatch::CountResult c =
        limbmatch::count_solutions(job.space, job.target, job.match, job.options);
    nlohmann::json out = {
        {"points", limbmatch::grid_points(job.space, job.match, job.options)},
        {"solutions", c.solutions},
        {"degenerate", c.degenerate},
        {"thigh_rows", c.thigh_rows},
        {"shank_rows", c.shank_rows},
        {"by_intervals", c.by_intervals},
    };
    std::cout << out.dump(2) << "\n";
    return 0;
  } catch (const limbmatch::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
