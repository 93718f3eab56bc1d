// Enumeration and exact counting on paper 2's Sys H set-up.
//   CountKinematic1mm/threads:N  exact kinematic count on a 1 mm position grid
//   BruteForceCount10mm          the same count on a 10 mm grid by a plain loop over
//                                every position tuple (tests/brute_force.hpp),
//                                checked against count_solutions
//   GridMethod                   tolerance grid over every variable (>= 1e9 points)
#include <benchmark/benchmark.h>

#include "limbmatch/search/count.hpp"
#include "limbmatch/search/search.hpp"
#include "limbmatch/io/search_json.hpp"
#include "../tests/brute_force.hpp"  // the test suite's reference enumeration

namespace limbmatch {
namespace {

SearchJob sys_h_job() {
  Diagnostics diag;
  SearchJob job = parse_search_job(
      load_json_file(std::string(LIMBMATCH_SOURCE_DIR) + "/problems/sys_h_kinematic.json"), diag);
  diag.throw_if_any("sys_h_kinematic.json");
  return job;
}

// Position tuples of a link with l_a in [0, A], offset l_b in [0, B] and
// l_a + l_b <= L, on a grid of n steps per metre (integer arithmetic).
double link_tuples(long A, long B, long L) {
  double n = 0;
  for (long a = 0; a <= A; ++a)
    for (long b = 0; b <= B; ++b) n += (a + b <= L) ? 1 : 0;
  return n;
}

void CountKinematic1mm(benchmark::State& state) {
  SearchJob job = sys_h_job();
  job.options.position_step = 0.001;
  // count_solutions runs in an arena of options.threads of its own: an
  // arena around the call would not limit it.
  job.options.threads = static_cast<int>(state.range(0));
  CountResult c;
  for (auto _ : state) {
    c = count_solutions(job.space, job.target, job.match, job.options);
    benchmark::DoNotOptimize(c.solutions);
  }
  state.counters["solutions"] = static_cast<double>(c.solutions);
  state.counters["grid_points"] = static_cast<double>(grid_points(job.space, job.match, job.options));
  state.counters["on_link_tuples"] = link_tuples(400, 400, 600) * link_tuples(200, 400, 500);
  state.counters["thigh_rows"] = static_cast<double>(c.thigh_rows);
  state.counters["shank_rows"] = static_cast<double>(c.shank_rows);
  state.counters["degenerate"] = static_cast<double>(c.degenerate);
}
BENCHMARK(CountKinematic1mm)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond);

// Independent of enumerate.cpp: the test suite's nested-loop brute force
// (masses from the linear system probed through coefficients(realize()),
// checked for admissibility) over every position tuple of a 10 mm grid.
void BruteForceCount10mm(benchmark::State& state) {
  SearchJob job = sys_h_job();
  job.options.position_step = 0.01;
  std::uint64_t brute = 0;
  for (auto _ : state) {
    brute = test::brute_force_eliminate(job.space, job.target, job.match, 0.01).size();
    benchmark::DoNotOptimize(brute);
  }
  const CountResult c = count_solutions(job.space, job.target, job.match, job.options);
  state.counters["brute_force"] = static_cast<double>(brute);
  state.counters["count_solutions"] = static_cast<double>(c.solutions);
  if (brute != c.solutions) state.SkipWithError("brute force and interval count differ");
}
BENCHMARK(BruteForceCount10mm)->Iterations(1)->Unit(benchmark::kMillisecond);

void GridMethod(benchmark::State& state) {
  SearchJob job = sys_h_job();
  job.options.method = SearchMethod::grid;
  job.options.mass_step = 0.1;
  job.options.position_step = 0.05;
  job.options.tolerance = 1e-3;
  job.options.threads = 2;
  SearchSummary s;
  for (auto _ : state) {
    s = search(job.space, job.target, job.match, job.options, job.objectives);
    benchmark::DoNotOptimize(s.solutions);
  }
  state.counters["points"] = static_cast<double>(s.points);
  state.counters["solutions"] = static_cast<double>(s.solutions);
}
BENCHMARK(GridMethod)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace limbmatch
