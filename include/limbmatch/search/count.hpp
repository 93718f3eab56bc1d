// Exact solution counts without visiting the solutions.
//
// For the kinematic level with two free masses per link, every thigh
// position tuple matches e, f for exactly one interval of shank masses M2
// (its solved masses are affine in M2 and must stay within their ranges),
// and every shank tuple fixes one M2. The count is therefore
// sum over thigh rows of #{shank masses in the row's interval}: with the
// shank masses sorted, two binary searches per thigh row, and the thigh rows
// are counted as they are built, never kept. The full level multiplies the
// two links' counts. Other methods and levels count by
// visiting the pairs (in parallel, without keeping anything).
#pragma once

#include <cstdint>

#include "limbmatch/core/cancellation.hpp"
#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/search/design_space.hpp"
#include "limbmatch/search/search_options.hpp"

namespace limbmatch {

struct CountResult {
  std::uint64_t solutions = 0;   // exact number of solutions (as search() counts them)
  std::uint64_t thigh_rows = 0;  // thigh tuples that match for some M2 (or all, full)
  std::uint64_t shank_rows = 0;  // shank tuples that match
  std::uint64_t degenerate = 0;  // tuples with a singular mass system (skipped)
  bool by_intervals = false;     // counted by interval ends rather than by pairs
  bool cancelled = false;        // stopped by the token: the counts are partial
};

// On options.threads worker threads (0 = all cores, threads.hpp); stops
// promptly once `cancel` is requested (then `cancelled` is set).
// Throws InputError ("count_solutions") for arguments that break
// validate_search (search/validate.hpp).
CountResult count_solutions(const DesignSpace& space, const Coefficients& target,
                            const MatchSpec& match, const SearchOptions& options,
                            const Cancellation* cancel = nullptr);

}  // namespace limbmatch
