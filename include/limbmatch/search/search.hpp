// A design search: enumerate a design space against a reference's
// coefficients (src/search/enumerate.hpp), count the solutions exactly and keep only
// what is reported: the best design per objective, the Pareto set of
// (total mass, mass ratio) and a deterministic sample.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "limbmatch/core/cancellation.hpp"
#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/search/design_space.hpp"
#include "limbmatch/search/search_options.hpp"

namespace limbmatch {


// One kept solution.
struct KeptDesign {
  std::uint64_t index = 0;  // grid index of the design (ties are broken by it)
  DesignVector x;           // design variables (design_space.hpp order)
  double lambda = 1.0;      // similar level: the common factor; 1 otherwise
  double total_mass = 0.0;  // [kg], fixed parts included
  double mass_ratio = 0.0;  // thigh-to-shank mass ratio M1 / M2
};

struct ObjectiveBest {
  Objective objective;
  bool found = false;  // false when there is no solution
  double value = 0.0;  // objective_value (smaller is better)
  KeptDesign design;
};

struct SearchSummary {
  MatchLevel level = MatchLevel::kinematic;
  SearchMethod method = SearchMethod::eliminate;
  std::uint64_t points = 0;      // grid points covered (grid_points)
  std::uint64_t solutions = 0;   // designs that match (similar: position tuples with an
                                 // admissible lambda interval)
  std::uint64_t degenerate = 0;  // eliminate: link tuples skipped because their mass system is
                                 // singular (two masses at one point, a mass at the joint)
  std::vector<ObjectiveBest> best;   // one per requested objective, in request order
  std::vector<KeptDesign> pareto;    // non-dominated in (min total mass, max mass ratio),
                                     // sorted by total mass; at most options.max_pareto of
                                     // them, thinned evenly along total mass (thin_pareto)
  std::uint64_t pareto_count = 0;    // every non-dominated design, before thinning
  std::vector<KeptDesign> sample;    // up to options.sample solutions, sorted by index
  int threads = 0;                   // threads used
  double seconds = 0.0;              // wall time
  bool cancelled = false;            // stopped by the cancellation token: everything above
                                     // covers only part of the grid
};

// The search's work model: how many seconds of one worker thread its two
// stages take. The planning enumerates the tuples of both links' grids; the
// visit tests (thigh row, shank candidate) pairs and keeps the solutions.
// eliminate: every tuple is a row, so the pairs are the grid points:
//   plan = 1e-7 s x tuples, visit = 1.5e-8 s x points + 3e-7 s x solutions;
// grid: pruning leaves the pairs near the target, a share of the points
// that grows as the square of the tolerance:
//   plan = 2e-7 s x tuples, visit = 3e-8 s x points x tolerance^2.
// Calibrated on 2 cores (benchmarks/estimate/estimate_vs_measured.py, the
// shipped jobs and Sys H grids of 2-50 mm, tolerances 1e-3 and 1e-2: every
// estimate within 3x of the measured search time). `solutions` < 0 =
// unknown: 0.15 per grid point (Sys H's kinematic density).
struct SearchWork {
  double plan = 0.0;   // [s of one thread]
  double visit = 0.0;  // [s of one thread]
};
SearchWork search_work(const DesignSpace& space, const MatchSpec& match,
                       const SearchOptions& options, double solutions = -1.0);

// The seconds a search should take on `threads` threads: 0.1 ms of fixed
// costs plus search_work over the threads, the solutions counted exactly
// where that is cheap (eliminate, kinematic or full: count_solutions, from
// the rows alone). Positive, and non-decreasing in the grid's size.
double estimated_search_seconds(const DesignSpace& space, const Coefficients& target,
                                const MatchSpec& match, const SearchOptions& options,
                                int threads);

// Grid points the search would cover: the product of the number of grid
// values of every gridded variable. Throws nothing; 0 for an empty space.
std::uint64_t grid_points(const DesignSpace& space, const MatchSpec& match,
                          const SearchOptions& options);

// Enumerates the design space on options.threads worker threads (0 = all
// cores, threads.hpp). The result does not depend on the thread count.
// Throws InputError ("search", paths `design.thigh.free`,
// `search.position_step`, `objectives[1].closest`, ...) for arguments that
// break validate_search (search/validate.hpp). `progress` (may be null)
// hears the fraction done; once `cancel` is requested the search returns
// within a few milliseconds of work, its summary marked `cancelled`.
SearchSummary search(const DesignSpace& space, const Coefficients& target, const MatchSpec& match,
                     const SearchOptions& options, const std::vector<Objective>& objectives,
                     ProgressCallback* progress = nullptr, const Cancellation* cancel = nullptr);

// The members of a non-dominated set sorted by increasing total mass that
// are kept when it has more than `max` (>= 1): the lightest, the heaviest
// and, between them, for each of `max` evenly spaced total masses the first
// member at or above it not yet taken (indices strictly increasing, so
// exactly `max` members). Depends only on the set, not on how it was found.
std::vector<std::size_t> thin_pareto(const std::vector<double>& total_masses, std::size_t max);

// Up to `n` distinct kept designs (best, Pareto set, sample) ranked by the
// summary's objective `which` (ties by index): the starts of a multi-start
// refinement.
std::vector<KeptDesign> refinement_starts(const DesignSpace& space, const SearchSummary& summary,
                                          std::size_t which, std::size_t n);

}  // namespace limbmatch
