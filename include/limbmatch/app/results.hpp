// The documents of a design job: results.json (versioned), designs.csv and
// trajectory CSVs, published into the output directory as one set; and
// the summary `limbmatch search` prints. Large arrays (the Pareto set, the
// reported designs) are streamed design by design (json_writer.hpp).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "limbmatch/io/job.hpp"
#include "limbmatch/app/run.hpp"

namespace limbmatch {

inline constexpr int kResultsFormatVersion = 1;

// results.json as one document (write_results_json writes the same text
// without holding it).
Json results_json(const Job& job, const RunReport& report);
void write_results_json(std::ostream& os, const Job& job, const RunReport& report);
Json verification_json(const Verification& v, MatchLevel level);

// The search summary (search_json.hpp) with `threads` the threads used and,
// when the job refines, `refine`: per objective its grid best and every solve
// (start_index: the start's grid index, null for the centre of the space).
void write_search_json(std::ostream& os, const Job& job, const RunReport& report);

// One row per reported design: label, origin, variables, masses, lambda,
// coefficients, largest residual, verification verdict and its figures.
std::string designs_csv(const Job& job, const RunReport& report);

// Problems with `dir` as the place of a run's results, found before any work
// is done: an existing file that is no directory, or a directory (or the
// nearest existing parent of one to be created) the process cannot write.
std::vector<InputProblem> check_output_dir(const std::string& dir);

// Writes every results file into `dir` (created if missing) as one set
// (output_files.hpp's OutputSet: staged, then published together with
// `manifest.json` last); returns the files published. Throws WriteCancelled
// when `cancel` is requested before publishing began: `dir` then keeps the
// previous set untouched. `progress` hears the fraction of files staged.
std::vector<std::string> write_results(const Job& job, const RunReport& report,
                                       const std::string& dir,
                                       const Cancellation* cancel = nullptr,
                                       const ProgressCallback* progress = nullptr);

}  // namespace limbmatch
