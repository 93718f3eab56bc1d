// Exact counting: interval counting against direct loops, and the counts of
// count_solutions against search() and against the brute force.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "brute_force.hpp"
#include "limbmatch/core/threads.hpp"
#include "limbmatch/search/count.hpp"
#include "search/enumerate.hpp"
#include "limbmatch/search/search.hpp"
#include "limbmatch/io/search_json.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

using test::load_search_job;

// run_with_threads: the work sees the concurrency asked, whether it runs in
// the caller's arena (as many threads there already) or in one of its own.
TEST(Count, WorkRunsWithTheThreadsAsked) {
  const int cores = available_threads();
  const auto concurrency_in = [](int threads) {
    int seen = 0;
    run_with_threads(threads, [&] { seen = tbb::this_task_arena::max_concurrency(); });
    return seen;
  };
  EXPECT_EQ(concurrency_in(1), 1);
  EXPECT_EQ(concurrency_in(cores), cores);
  // From inside a one-thread arena, all cores again.
  tbb::task_arena one(1);
  one.execute([&] { EXPECT_EQ(concurrency_in(cores), cores); });
}

TEST(Count, IntervalHitsMatchDirectLoop) {
  std::mt19937 rng(7);
  // Values on a coarse lattice so that many points sit exactly on interval ends.
  std::uniform_int_distribution<int> u(0, 40);
  std::vector<Range> intervals;
  for (int i = 0; i < 500; ++i) {
    double a = 0.25 * u(rng), b = 0.25 * u(rng);
    if (a > b) std::swap(a, b);
    intervals.push_back({a, b});
  }
  std::vector<double> xs;
  for (int i = 0; i < 300; ++i) xs.push_back(0.25 * u(rng) - 0.5);
  std::uint64_t direct = 0;
  for (double x : xs)
    for (const auto& r : intervals) direct += (r.lo <= x && x <= r.hi) ? 1 : 0;
  EXPECT_EQ(count_interval_hits(intervals, xs), direct);
  EXPECT_EQ(count_interval_hits({}, xs), 0u);
}

// Galloping from any hint finds what two plain binary searches find.
TEST(Count, SortedInMatchesBinarySearchFromAnyHint) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> u(0, 60);
  std::vector<double> xs;
  for (int i = 0; i < 400; ++i) xs.push_back(0.5 * u(rng));  // many equal values
  std::sort(xs.begin(), xs.end());
  std::uniform_int_distribution<std::size_t> h(0, xs.size() + 3);
  SortedHint hint;
  for (int i = 0; i < 3000; ++i) {
    double a = 0.5 * u(rng) - 1.0, b = 0.5 * u(rng) - 1.0;
    if (a > b && i % 7 != 0) std::swap(a, b);  // every 7th may be empty (lo > hi)
    if (i % 3 == 0) hint = {h(rng), h(rng)};  // arbitrary, even out of range
    const auto lo = std::lower_bound(xs.begin(), xs.end(), a);
    const auto hi = std::upper_bound(xs.begin(), xs.end(), b);
    const std::uint64_t want = a <= b ? static_cast<std::uint64_t>(hi - lo) : 0;
    EXPECT_EQ(count_sorted_in(xs, {a, b}, hint), want) << a << " " << b;
  }
  SortedHint none;
  EXPECT_EQ(count_sorted_in({}, {0.0, 1.0}, none), 0u);
}

// The count streamed while the rows are built (nothing kept) against the
// count over the kept rows, on a grid fine enough for ~10^7 solutions.
TEST(Count, StreamedCountEqualsCountOverKeptRows) {
  for (const char* file : {"problems/sys_h_kinematic.json", "problems/sys_h_full.json"}) {
    SearchJob job = load_search_job(file);
    job.options.position_step = job.match.level == MatchLevel::full ? 0.0005 : 0.004;
    const EnumerationPlan lean =
        plan_enumeration(job.space, job.target, job.match, job.options, false);
    const EnumerationPlan kept = plan_enumeration(job.space, job.target, job.match, job.options);
    EXPECT_FALSE(lean.rows_kept);
    EXPECT_TRUE(lean.thigh.empty() && lean.shank.empty());
    const CountResult a = count_solutions(lean), b = count_solutions(kept);
    EXPECT_GT(a.solutions, 1000u) << file;
    EXPECT_EQ(a.solutions, b.solutions) << file;
    EXPECT_EQ(a.thigh_rows, kept.thigh.size()) << file;
    EXPECT_EQ(a.shank_rows, kept.shank.size()) << file;
    EXPECT_EQ(a.degenerate, b.degenerate) << file;
  }
}

// The grid method without kept rows builds its thigh rows a chunk of slabs
// at a time: the chunks hold every kept row exactly once, in order, and the
// count and the search over them equal those over the kept rows.
TEST(Count, GridThighRowsInChunksEqualTheKeptRows) {
  SearchJob job = load_search_job("problems/sys_h_kinematic_grid.json");
  const EnumerationPlan kept = plan_enumeration(job.space, job.target, job.match, job.options);
  const EnumerationPlan lean =
      plan_enumeration(job.space, job.target, job.match, job.options, false);
  EXPECT_TRUE(kept.rows_kept);
  EXPECT_FALSE(lean.rows_kept);
  EXPECT_TRUE(lean.thigh.empty());
  EXPECT_EQ(lean.shank.size(), kept.shank.size());
  ASSERT_GT(kept.thigh.size(), 100u);
  for (std::size_t chunk_rows : {std::size_t{8}, std::size_t{64}, kThighChunkRows}) {
    std::vector<std::uint64_t> indices;
    std::size_t chunks = 0;
    double last_fraction = 0.0;
    EXPECT_TRUE(for_each_thigh_chunk(lean, [&](const std::vector<ThighRow>& rows, double f) {
      ++chunks;
      EXPECT_GT(f, last_fraction);
      last_fraction = f;
      for (const ThighRow& r : rows) indices.push_back(r.link.index);
    }, nullptr, chunk_rows));
    EXPECT_DOUBLE_EQ(last_fraction, 1.0);
    ASSERT_EQ(indices.size(), kept.thigh.size()) << chunk_rows;
    for (std::size_t i = 0; i < indices.size(); ++i)
      ASSERT_EQ(indices[i], kept.thigh[i].link.index) << chunk_rows << " row " << i;
    if (chunk_rows == 8) {
      EXPECT_GT(chunks, 10u);
    }
  }
  const CountResult a = count_solutions(lean), b = count_solutions(kept);
  EXPECT_EQ(a.solutions, b.solutions);
  EXPECT_EQ(a.solutions, 3721u);
  EXPECT_EQ(a.thigh_rows, kept.thigh.size());
}

TEST(Count, EqualsSearchForEveryLevelAndMethod) {
  SearchJob kin = load_search_job("problems/sys_h_kinematic.json");
  kin.options.position_step = 0.01;
  SearchJob full = load_search_job("problems/sys_h_full.json");
  full.options.position_step = 0.002;
  SearchJob similar = kin;
  similar.match = {MatchLevel::similar, {0.6, 1.0}};
  similar.space.shank.fixed.masses.push_back({0.3, 0.2});
  similar.options.position_step = 0.025;
  SearchJob grid = load_search_job("problems/sys_h_kinematic.json");
  grid.options.method = SearchMethod::grid;
  grid.options.mass_step = 0.25;
  grid.options.tolerance = 0.01;
  SearchJob positions = load_search_job("problems/sys_h_kinematic.json");
  positions.options.solve = SolveFor::positions;
  positions.options.mass_step = 0.1;
  for (SearchJob* job : {&kin, &full, &similar, &grid, &positions}) {
    const CountResult c = count_solutions(job->space, job->target, job->match, job->options);
    const SearchSummary s = search(job->space, job->target, job->match, job->options, {});
    EXPECT_GT(c.solutions, 0u);
    EXPECT_EQ(c.solutions, s.solutions);
    EXPECT_EQ(c.degenerate, s.degenerate);
    EXPECT_FALSE(c.cancelled);
    // The count runs on the threads asked for, with the same result.
    for (int threads : {1, 2}) {
      job->options.threads = threads;
      const CountResult t = count_solutions(job->space, job->target, job->match, job->options);
      EXPECT_EQ(t.solutions, c.solutions) << threads << " threads";
      EXPECT_EQ(t.degenerate, c.degenerate) << threads << " threads";
    }
  }
  EXPECT_TRUE(count_solutions(kin.space, kin.target, kin.match, kin.options).by_intervals);
}

// The interval count on a 0.02 m grid against the brute force over every
// position tuple (~10^5 tuples, each realised and solved by the test itself).
TEST(Count, KinematicIntervalCountMatchesBruteForce) {
  SearchJob job = load_search_job("problems/sys_h_kinematic.json");
  job.options.position_step = 0.02;
  const CountResult c = count_solutions(job.space, job.target, job.match, job.options);
  ASSERT_TRUE(c.by_intervals);
  const auto brute =
      test::brute_force_eliminate(job.space, job.target, job.match, job.options.position_step);
  EXPECT_EQ(c.solutions, brute.size());
  EXPECT_GT(brute.size(), 1000u);
}

TEST(Count, FullIsTheProductOfTheLinks) {
  const SearchJob job = load_search_job("problems/sys_h_full.json");
  const CountResult c = count_solutions(job.space, job.target, job.match, job.options);
  EXPECT_EQ(c.solutions, c.thigh_rows * c.shank_rows);
  EXPECT_GT(c.thigh_rows, 1u);
  EXPECT_GT(c.shank_rows, 1u);
}

}  // namespace
}  // namespace limbmatch
