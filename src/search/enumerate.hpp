// Enumeration of a design space against target coefficients.
//
// Kinematic equivalence decouples: the shank's a, d involve only the shank's
// variables; the thigh's e, f involve the thigh's variables and the shank
// mass M2 (full also fixes M2 = s and M1 = k - s). The enumeration therefore
// builds two lists, the shank candidates (shank assignments that match a, d)
// and the thigh rows (thigh assignments with the interval of M2 for which
// they match e, f), and a solution is a compatible (thigh row, shank
// candidate) pair. `count.hpp` counts the pairs without visiting them.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "limbmatch/core/cancellation.hpp"
#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/search/design_space.hpp"
#include "limbmatch/search/count.hpp"
#include "limbmatch/search/search_options.hpp"

namespace limbmatch {

// The grid of one variable: value(i) = lo + i * step, i < count.
struct GridAxis {
  double lo = 0.0;        // first value
  double step = 0.0;      // > 0
  std::size_t count = 0;  // number of values, >= 1 (0 for an empty range)
  double value(std::size_t i) const { return lo + static_cast<double>(i) * step; }
};

// The values of `r` on a grid of `step` from r.lo (the upper end is included
// when it lies on the grid within 1e-9 steps).
GridAxis grid_axis(Range r, double step);

// Number of grid values of the link's gridded variables (eliminate with
// solve = masses: its position variables, for full all but the last one;
// solve = positions: its masses, for full all but the last one; grid: all of
// its variables). Saturates at UINT64_MAX.
std::uint64_t link_grid_size(const DesignLink& link, const MatchSpec& match,
                             const SearchOptions& options);

// Variables of one link (mass, position variable per free mass), fixed size.
using LinkVars = std::array<double, 2 * kMaxFreePerLink>;

// A link assignment whose masses may depend linearly on lambda (similar
// level): vars(lambda) = x0 + lambda * x1 (positions never do).
struct LinkCandidate {
  std::uint64_t index = 0;   // index in the link's grid (mixed radix, first variable slowest)
  LinkVars x0{};
  LinkVars x1{};
  Range lambda{1.0, 1.0};    // admissible lambda of this link alone
  LinkMoments moments;       // grid method: the link's moments
  double mass0 = 0.0;        // link mass M(lambda) = mass0 + lambda * mass1 [kg]
  double mass1 = 0.0;
};

// A thigh assignment. eliminate: masses = u - M2 * w (kinematic) or
// c + lambda * g - M2 * w (similar); grid: x0 as it is.
struct ThighRow {
  LinkCandidate link;
  LinkVars u{}, c{}, g{}, w{};
  Range m2{0.0, 0.0};  // shank masses M2 [kg] for which the row matches (kinematic, grid)
};

enum class PairRule {
  m2_interval,      // eliminate, kinematic: the shank's M2 lies in the row's interval
  always,           // eliminate, full: the links are independent
  lambda_interval,  // eliminate, similar: the thigh's and shank's lambda intervals meet
  residual,         // grid: the pair's max relative residual is within the tolerance
  positions,        // eliminate, kinematic, solve = positions: the thigh's positions are
                    // solved for the shank's M2, pair by pair
};

// Everything an enumeration needs, built once (in parallel) and then shared
// read-only by every worker.
struct EnumerationPlan {
  DesignSpace space;
  Coefficients target;
  MatchSpec match;
  SearchOptions options;
  PairRule rule = PairRule::m2_interval;
  std::uint64_t thigh_grid = 0;  // grid sizes of the links (gridded variables only)
  std::uint64_t shank_grid = 0;
  std::uint64_t degenerate = 0;  // link tuples with a singular mass system (eliminate)
  bool rows_kept = true;             // shank and thigh hold the rows (keep_rows)
  std::vector<LinkCandidate> shank;  // in increasing index (empty unless rows are kept)
  std::vector<ThighRow> thigh;       // in increasing index (empty unless rows are kept)
  std::uint64_t shank_rows = 0;      // shank candidates (kept or not)
  std::uint64_t thigh_rows = 0;      // thigh rows (kept or not)
  std::uint64_t m2_pairs = 0;        // without rows, kinematic: the (thigh row, shank
                                     // candidate) pairs whose M2 lies in the row's interval
  bool cancelled = false;            // planning stopped early by the token: rows are missing
  // Grid method without kept rows: the thigh rows are built later, a range
  // of slabs at a time (grid_thigh_rows); a slab is one value of the thigh's
  // first free mass (its mass and position variable).
  std::vector<GridAxis> grid_thigh_axes;
  std::size_t grid_thigh_slabs = 0;  // 0 when no shank candidate survived
  Range grid_shank_mass{0.0, 0.0};   // the shank candidates' masses M2 [kg]
};

// Builds the plan. Throws InputError ("plan_enumeration") for arguments that
// break validate_search (search/validate.hpp). Without `keep_rows`
// (eliminate, kinematic or full level) nothing per row is kept: the rows are
// counted as they are built (shank_rows, thigh_rows, m2_pairs), which keeps
// memory to the shank candidates' masses however fine the grid. For the grid
// method without `keep_rows` the shank candidates are kept and the thigh rows
// are left to for_each_thigh_chunk.
// `progress` gets the fraction of the planning done, from any thread
// (serialised). Once `cancel` is requested the planning stops within a few
// microseconds of work per worker and returns a partial plan marked
// `cancelled`. Runs in the caller's TBB arena.
EnumerationPlan plan_enumeration(const DesignSpace& space, const Coefficients& target,
                                 const MatchSpec& match, const SearchOptions& options,
                                 bool keep_rows = true,
                                 const ProgressCallback* progress = nullptr,
                                 const Cancellation* cancel = nullptr);

// #{x in sorted_xs : r.lo <= x <= r.hi}. The search for each end starts
// where `hint` says the previous query's end was (and leaves it there), so
// that a run of close intervals costs a few comparisons each rather than two
// full binary searches; the count is exact whatever the hint.
struct SortedHint {
  std::size_t lo = 0, hi = 0;
};
std::uint64_t count_sorted_in(const std::vector<double>& sorted_xs, Range r, SortedHint& hint);

// One solution, valid during the visit: the design x(lambda) = x0 + lambda x1
// over the admissible interval `lambda` ([1, 1] unless similar).
struct SolutionView {
  std::uint64_t index = 0;  // thigh index * shank_grid + shank index (solve = positions:
                            // link index = 2 x mass-grid index + root)
  const DesignVector* x0 = nullptr;
  const DesignVector* x1 = nullptr;
  Range lambda{1.0, 1.0};
};

// Visits, in increasing thigh row order, every solution whose shank candidate
// lies in [begin, end) of plan.shank, and returns how many there were. Stops
// early (within 4096 pairs) once `cancel` is requested.
std::uint64_t visit_solutions(const EnumerationPlan& plan, std::size_t begin, std::size_t end,
                              const std::function<void(const SolutionView&)>& visit,
                              const Cancellation* cancel = nullptr);
// The same against `rows` (a chunk of the plan's thigh rows) instead of plan.thigh.
std::uint64_t visit_solutions(const EnumerationPlan& plan, const std::vector<ThighRow>& rows,
                              std::size_t begin, std::size_t end,
                              const std::function<void(const SolutionView&)>& visit,
                              const Cancellation* cancel = nullptr);

// The thigh rows of a grid plan built without kept rows, for its slabs
// [first, last), in increasing index; `stopped` (may be null) says whether
// `cancel` cut them short.
std::vector<ThighRow> grid_thigh_rows(const EnumerationPlan& plan, std::size_t first,
                                      std::size_t last, const Cancellation* cancel = nullptr,
                                      bool* stopped = nullptr);

// Calls chunk(rows, fraction) for the plan's thigh rows: once with
// plan.thigh when the plan keeps them, else (a grid plan without kept rows)
// for successive chunks built by grid_thigh_rows, each of about
// `chunk_rows` rows (whole slabs), `fraction` the share of the thigh's
// slabs done after it. Every row is passed exactly once, in increasing index.
// Returns false when cancelled part way.
inline constexpr std::size_t kThighChunkRows = std::size_t{1} << 16;
bool for_each_thigh_chunk(const EnumerationPlan& plan,
                          const std::function<void(const std::vector<ThighRow>&, double)>& chunk,
                          const Cancellation* cancel = nullptr,
                          std::size_t chunk_rows = kThighChunkRows);

// Counting a plan (count.hpp explains how).
// #{i : lo[i] <= x <= hi[i]} for every x, given the intervals (lo[i] <= hi[i]).
// Returns the sum over `xs`.
std::uint64_t count_interval_hits(const std::vector<Range>& intervals,
                                  const std::vector<double>& xs);

CountResult count_solutions(const EnumerationPlan& plan, const Cancellation* cancel = nullptr);

}  // namespace limbmatch
