// A design job (README "Design jobs"): the versioned JSON document that names
// a reference limb, a design space and how to search, refine, verify and
// report. Parsed and validated here, with every problem named by JSON path.
#pragma once

#include <string>

#include "limbmatch/io/json_input.hpp"
#include "limbmatch/io/search_json.hpp"
#include "limbmatch/verify/verify.hpp"

namespace limbmatch {

inline constexpr int kJobFormatVersion = 1;

struct OutputOptions {
  bool trajectories = true;  // CSV trajectories of the reference and each objective's best design
  bool designs_csv = true;   // designs.csv, one row per reported design
};

struct Job {
  std::string source;  // the file it came from
  SearchJob search;    // reference, design space, match, search, objectives, refine
  VerifyOptions verify;
  OutputOptions output;
};

// Parses and checks a whole job document; throws InputError (naming `source`)
// with every problem found.
Job parse_job(const Json& doc, const std::string& source);
Job load_job(const std::string& filename);

// The job as resolved, every default filled in (written beside the results
// so that a run can be repeated exactly).
Json resolved_job_json(const Job& job);

}  // namespace limbmatch
