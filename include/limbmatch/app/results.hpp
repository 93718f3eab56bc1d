// The results of a design job: results.json (versioned), designs.csv and
// trajectory CSVs, each written atomically into the output directory.
#pragma once

#include <string>
#include <vector>

#include "limbmatch/io/job.hpp"
#include "limbmatch/app/run.hpp"

namespace limbmatch {

inline constexpr int kResultsFormatVersion = 1;

Json results_json(const Job& job, const RunReport& report);
Json verification_json(const Verification& v, MatchLevel level);

// One row per reported design: label, origin, variables, masses, lambda,
// coefficients, largest residual, verification verdict and its figures.
std::string designs_csv(const Job& job, const RunReport& report);

// Writes every results file into `dir` (created if missing); returns the
// files written. Each file appears whole or not at all.
std::vector<std::string> write_results(const Job& job, const RunReport& report,
                                       const std::string& dir);

}  // namespace limbmatch
