#include "limbmatch/search/count.hpp"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

#include "limbmatch/core/threads.hpp"

#include "limbmatch/search/validate.hpp"
#include "enumerate.hpp"

namespace limbmatch {

std::uint64_t count_interval_hits(const std::vector<Range>& intervals,
                                  const std::vector<double>& xs) {
  // Summed per interval rather than per point: the same pairs, and only the
  // points need to be held sorted (the plan streams its intervals this way).
  std::vector<double> sorted(xs);
  tbb::parallel_sort(sorted.begin(), sorted.end());
  std::uint64_t n = 0;
  SortedHint hint;
  for (const Range& r : intervals) n += count_sorted_in(sorted, r, hint);
  return n;
}

CountResult count_solutions(const EnumerationPlan& plan, const Cancellation* cancel) {
  CountResult out;
  out.cancelled = plan.cancelled;
  out.thigh_rows = plan.thigh_rows;
  out.shank_rows = plan.shank_rows;
  out.degenerate = plan.degenerate;
  if (plan.rule == PairRule::always) {
    out.solutions = out.thigh_rows * out.shank_rows;
    out.by_intervals = true;
  } else if (plan.rule == PairRule::m2_interval) {
    if (plan.rows_kept) {
      std::vector<Range> intervals;
      std::vector<double> masses;
      for (const ThighRow& r : plan.thigh) intervals.push_back(r.m2);
      for (const LinkCandidate& c : plan.shank) masses.push_back(c.mass0);
      out.solutions = count_interval_hits(intervals, masses);
    } else {
      out.solutions = plan.m2_pairs;
    }
    out.by_intervals = true;
  } else {
    const auto none = [](const SolutionView&) {};
    const bool streamed = !plan.rows_kept && plan.options.method == SearchMethod::grid;
    if (streamed) out.thigh_rows = 0;
    const bool complete = for_each_thigh_chunk(plan, [&](const std::vector<ThighRow>& rows, double) {
      if (streamed) out.thigh_rows += rows.size();
      out.solutions += tbb::parallel_reduce(
          tbb::blocked_range<std::size_t>(0, plan.shank.size()), std::uint64_t{0},
          [&](const tbb::blocked_range<std::size_t>& r, std::uint64_t n) {
            return n + visit_solutions(plan, rows, r.begin(), r.end(), none, cancel);
          },
          [](std::uint64_t a, std::uint64_t b) { return a + b; });
    }, cancel);
    out.cancelled = out.cancelled || !complete || cancelled(cancel);
  }
  return out;
}

CountResult count_solutions(const DesignSpace& space, const Coefficients& target,
                            const MatchSpec& match, const SearchOptions& options,
                            const Cancellation* cancel) {
  throw_if_any("count_solutions", validate_search(space, match, options));
  // The exact-interval rules need no rows: the plan counts them as it builds
  // them. The pair rules visit the rows.
  // The grid method keeps its shank candidates and builds the thigh rows a
  // chunk at a time.
  const bool lean = options.method == SearchMethod::grid ||
                    match.level != MatchLevel::similar;
  CountResult out;
  run_with_threads(resolve_threads(options.threads).used, [&] {
    const EnumerationPlan plan =
        plan_enumeration(space, target, match, options, !lean, nullptr, cancel);
    if (plan.cancelled) {
      out.cancelled = true;
      return;
    }
    out = count_solutions(plan, cancel);
  });
  return out;
}

}  // namespace limbmatch
