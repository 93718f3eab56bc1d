#include "limbmatch/count.hpp"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

namespace limbmatch {

std::uint64_t count_interval_hits(const std::vector<Range>& intervals,
                                  const std::vector<double>& xs) {
  std::vector<double> lo(intervals.size()), hi(intervals.size());
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    lo[i] = intervals[i].lo;
    hi[i] = intervals[i].hi;
  }
  tbb::parallel_sort(lo.begin(), lo.end());
  tbb::parallel_sort(hi.begin(), hi.end());
  // An interval contains x iff lo <= x and not hi < x; every interval with
  // hi < x also has lo <= x, so the difference of the two counts is exact.
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, xs.size()), std::uint64_t{0},
      [&](const tbb::blocked_range<std::size_t>& r, std::uint64_t n) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
          const double x = xs[i];
          const auto below_or_at = std::upper_bound(lo.begin(), lo.end(), x) - lo.begin();
          const auto ended = std::lower_bound(hi.begin(), hi.end(), x) - hi.begin();
          n += static_cast<std::uint64_t>(below_or_at - ended);
        }
        return n;
      },
      [](std::uint64_t a, std::uint64_t b) { return a + b; });
}

CountResult count_solutions(const EnumerationPlan& plan) {
  CountResult out;
  out.thigh_rows = plan.thigh_m2.size();
  out.shank_rows = plan.shank_m2.size();
  out.degenerate = plan.degenerate;
  if (plan.rule == PairRule::always) {
    out.solutions = out.thigh_rows * out.shank_rows;
    out.by_intervals = true;
  } else if (plan.rule == PairRule::m2_interval) {
    out.solutions = count_interval_hits(plan.thigh_m2, plan.shank_m2);
    out.by_intervals = true;
  } else {
    const auto none = [](const SolutionView&) {};
    out.solutions = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, plan.shank.size()), std::uint64_t{0},
        [&](const tbb::blocked_range<std::size_t>& r, std::uint64_t n) {
          return n + visit_solutions(plan, r.begin(), r.end(), none);
        },
        [](std::uint64_t a, std::uint64_t b) { return a + b; });
  }
  return out;
}

CountResult count_solutions(const DesignSpace& space, const Coefficients& target,
                            const MatchSpec& match, const SearchOptions& options) {
  // The exact-interval rules need no rows; the pair rules visit them.
  const bool lean = options.method == SearchMethod::eliminate && match.level != MatchLevel::similar;
  return count_solutions(plan_enumeration(space, target, match, options, !lean));
}

}  // namespace limbmatch
