// One design job end to end: reference coefficients, search, refinement,
// verification of every reported design. Numerical orchestration only; the
// results documents are written by results.hpp.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "limbmatch/core/cancellation.hpp"
#include "limbmatch/io/job.hpp"
#include "limbmatch/search/refine.hpp"
#include "limbmatch/search/search.hpp"
#include "limbmatch/verify/verify.hpp"

namespace limbmatch {

// A design that the run reports, with where it came from.
struct ReportedDesign {
  std::string label;   // "best:min_mass", "pareto:3", "sample:7", "refined:min_mass:ipopt:0"
  std::string origin;  // "grid" (the search) or "refine"
  KeptDesign design;
  std::optional<RefineReport> refine;  // refined designs: the solver's report
  std::optional<Verification> verification;
};

struct PhaseTime {
  std::string phase;  // "validate", "search", "refine", "verify", "write"
  double seconds = 0.0;
};

struct RunOptions {
  int threads = 0;  // overrides the job's search.threads when > 0
  // A progress sink: (phase, fraction done) while a phase runs; may be empty.
  std::function<void(const std::string&, double)> progress;
  // Requested, stops the run at the next check of any phase (within 0.1 s of
  // work); null = never.
  const Cancellation* cancel = nullptr;
};

struct RunReport {
  SearchSummary summary;
  std::vector<ReportedDesign> designs;
  // Refinement solves that did not converge: (label, report), not designs.
  std::vector<std::pair<std::string, RefineReport>> unconverged;
  std::vector<SimResult> reference_runs;  // one per verify scenario
  std::vector<PhaseTime> phases;
  bool interrupted = false;               // stopped by the cancellation token
  std::vector<std::string> finished;      // phases completed
  int threads = 0;
};

RunReport run_job(const Job& job, const RunOptions& options);

}  // namespace limbmatch
