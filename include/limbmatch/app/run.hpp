// One design job end to end, the one pipeline every front end calls (the
// command line's `run` and `search`, a service, the Python module):
//
//   validate (grid-size check) -> search -> refine -> nearest (that level only)
//   -> verify -> write (optional)
//
// Numerical orchestration only; the results documents are written by
// results.hpp. A cancellation token stops any phase within 0.1 s of work;
// the report then says which phases finished, and nothing is written: a
// request while the results are staged leaves the output directory's
// previous set as it was; one while they are published (a few renames) comes
// too late, and the set completes (RunReport::interrupted_while_publishing).
#pragma once

#include <cstdint>
#include <functional>
#include <string_view>
#include <optional>
#include <string>
#include <vector>

#include "limbmatch/core/cancellation.hpp"
#include "limbmatch/core/threads.hpp"
#include "limbmatch/io/job.hpp"
#include "limbmatch/search/feasibility.hpp"
#include "limbmatch/search/multistart.hpp"
#include "limbmatch/search/nearest.hpp"
#include "limbmatch/search/refine.hpp"
#include "limbmatch/search/search.hpp"
#include "limbmatch/verify/verify.hpp"

namespace limbmatch {

// A design that the run reports, with where it came from.
struct ReportedDesign {
  std::string label;   // "best:min_mass", "pareto:3", "sample:7", "refined:min_mass:ipopt:0"
  std::string origin;  // "grid" (the search), "refine" or "nearest"
  KeptDesign design;
  std::optional<RefineReport> refine;  // refined designs: the solver's report
  std::optional<Verification> verification;
};

// The answer for one objective: the best reported design (a converged
// refinement when it beats the grid, else the grid's best) with the grid's
// best beside it. Indices into RunReport::designs; none when not found.
struct Headline {
  static constexpr std::size_t none = static_cast<std::size_t>(-1);
  Objective objective;
  std::size_t best = none;  // the answer
  std::size_t grid = none;  // the grid's best ("best:<objective>")
  double value = 0.0;       // objective_value of the answer (smaller is better)
  double grid_value = 0.0;
};

// Why the search found no design (feasibility.hpp), computed over the
// continuous space once the grid came up empty.
struct NoSolution {
  ScaleRange range;
  std::string message;  // no_solution_explanation
};

// The `nearest` level's answer (search/nearest.hpp) with every front
// design's deviation recomputed from its own bodies.
struct NearestReport {
  NearestResult result;
  std::vector<SwingDeviation> bodies;     // per front entry: body path (empty deviation if none)
  std::vector<std::size_t> designs;       // per front entry: index into RunReport::designs
                                          // ("nearest:<i>"), Headline::none if none found
  // Largest |body-path value - coefficient-path value| over the front [rad]:
  // the two paths' agreement, which the verification expects at round-off.
  double path_difference = 0.0;
};

struct PhaseTime {
  std::string phase;  // "validate", "search", "refine", "nearest", "verify"
  double seconds = 0.0;
};

// The grid a job's search would cover, against its search.max_points.
struct GridSize {
  std::uint64_t points = 0;
  double max_points = 0.0;
  double estimated_seconds = 0.0;  // the search's time on the job's threads [s]
                                   // (estimated_search_seconds, search.hpp)
  bool within = true;              // points <= max_points
  std::string message;             // when not within: why the run is refused and what to do
};

// `force_hint` is how the caller's user forces a run, quoted in the
// message (the command line's "--force", a service's request field).
GridSize grid_size(const Job& job, std::string_view force_hint = "RunOptions::force");

struct RunOptions {
  // Worker threads for every phase: 0 = all cores; absent = the job's
  // search.threads (whose default is 0). More than the cores is clamped to
  // them (RunReport::threads says so).
  std::optional<int> threads;
  bool force = false;   // run even a grid larger than search.max_points
  bool verify = true;   // verify as the job says; false = never (limbmatch search)
  // Where to write the results files (write_results) once every phase has
  // finished; empty = write nothing.
  std::string output_dir;
  // A progress sink: (phase, fraction of it done), from any thread
  // (serialised). May be empty. The phases are "search", "refine", "nearest",
  // "verify" and "write", in that order, each that runs; each reports 0 as it starts
  // and 1 once finished, and between them a fraction linear in its work
  // (search: tuples enumerated, then pairs visited; refine: solves; verify:
  // designs, each a swing per scenario; nearest: budgets; write: files staged).
  std::function<void(const std::string& phase, double fraction)> progress;
  const Cancellation* cancel = nullptr;  // null = never cancelled
  // How `force` is given where the user is, for the grid-size refusal's
  // message (the command line: "--force").
  std::string force_hint = "RunOptions::force";
};

struct RunReport {
  ThreadCount threads;                  // requested (option or job) and used
  SearchSummary summary;
  // Every refinement solve, per objective (empty unless the job refines).
  // Converged solves are also reported as designs; the others only here.
  std::vector<ObjectiveRefinement> refinements;
  std::vector<ReportedDesign> designs;
  std::vector<Headline> headlines;        // one per objective, in the job's order
  std::optional<NoSolution> no_solution;  // the search found no design
  std::optional<NearestReport> nearest;   // the nearest level (phase "nearest")
  std::vector<SimResult> reference_runs;  // one per verify scenario
  std::vector<PhaseTime> phases;
  bool cancelled = false;                 // stopped by the cancellation token
  std::vector<std::string> finished;      // phases completed: "search", "refine", "nearest", "verify"
  std::vector<std::string> files;         // files written (RunOptions::output_dir)
  std::string run_id;                     // a random UUID, in results.json and manifest.json
  // The cancellation came while the results were being published: too late
  // to stop, the set was completed (`files`), and `cancelled` stays false.
  bool interrupted_while_publishing = false;
};

// The answer per objective among `report.designs` (fills report.headlines).
std::vector<Headline> headlines(const SearchJob& job, const RunReport& report);

// The label of a refinement solve: "refined:<objective>:<solver>:<start>".
std::string refinement_label(const Objective& objective, const RefineSolve& solve);

// Runs the job. Throws InputError (naming the job's source and
// search.max_points) for a grid larger than search.max_points unless
// options.force; everything else is reported.
RunReport run_job(const Job& job, const RunOptions& options);

}  // namespace limbmatch
