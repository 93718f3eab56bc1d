// The search of paper 2's Sys H design space (problems/sys_h_kinematic.json:
// 8 free variables, each in [0, 2x its Sys H value]) as benchmarks/run
// measures it, against grid size and thread count:
//   - exact counting (count.hpp) of kinematic solutions, position grid in um;
//   - the full search (search.hpp), which visits every solution;
//   - the tolerance `grid` method with the masses gridded too.
// The counters carry the answers (solutions, grid sizes) that the harness
// checks against the numpy comparator and the brute-force count.
#include <benchmark/benchmark.h>

#include "limbmatch/search/count.hpp"
#include "limbmatch/search/search.hpp"
#include "limbmatch/io/search_json.hpp"

#ifndef LIMBMATCH_SOURCE_DIR
#define LIMBMATCH_SOURCE_DIR "."
#endif

namespace limbmatch {
namespace {

const SearchJob& sys_h_job() {
  static const SearchJob job = [] {
    Diagnostics diag;
    SearchJob j =
        parse_search_job(load_json_file(LIMBMATCH_SOURCE_DIR "/problems/sys_h_kinematic.json"), diag);
    diag.throw_if_any("problems/sys_h_kinematic.json");
    return j;
  }();
  return job;
}

// Args: position step [um], threads.
void BM_CountKinematic(benchmark::State& state) {
  const SearchJob& job = sys_h_job();
  SearchOptions o = job.options;
  o.method = SearchMethod::eliminate;
  o.position_step = static_cast<double>(state.range(0)) * 1e-6;
  // count_solutions runs in an arena of o.threads of its own: an arena
  // around the call would not limit it.
  o.threads = static_cast<int>(state.range(1));
  CountResult r;
  for (auto _ : state) {
    r = count_solutions(job.space, job.target, job.match, o);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  state.counters["solutions"] = static_cast<double>(r.solutions);
  state.counters["tuples"] = static_cast<double>(grid_points(job.space, job.match, o));
  state.counters["thigh_rows"] = static_cast<double>(r.thigh_rows);
  state.counters["shank_rows"] = static_cast<double>(r.shank_rows);
  state.counters["threads"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_CountKinematic)
    ->ArgNames({"step_um", "threads"})
    ->ArgsProduct({{20000, 10000, 5000, 4000, 2000, 1000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The whole search (every solution visited for the best designs, Pareto set
// and sample). Args: position step [um], threads. Visiting costs about a
// microsecond per solution, so the grids stop at 4 mm (8e6 solutions).
void BM_SearchKinematic(benchmark::State& state) {
  const SearchJob& job = sys_h_job();
  SearchOptions o = job.options;
  o.method = SearchMethod::eliminate;
  o.position_step = static_cast<double>(state.range(0)) * 1e-6;
  o.threads = static_cast<int>(state.range(1));
  SearchSummary s;
  for (auto _ : state) {
    s = search(job.space, job.target, job.match, o, job.objectives);
    benchmark::DoNotOptimize(s);
    benchmark::ClobberMemory();
  }
  state.counters["solutions"] = static_cast<double>(s.solutions);
  state.counters["tuples"] = static_cast<double>(s.points);
  state.counters["threads"] = static_cast<double>(s.threads);
}
BENCHMARK(BM_SearchKinematic)
    ->ArgNames({"step_um", "threads"})
    ->ArgsProduct({{20000, 10000, 8000, 6000, 5000, 4000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The tolerance grid method, masses gridded too. Args: position step [mm],
// mass step [g], threads; the job's tolerance (1e-3 relative). Sys H itself
// lies on both grids.
void BM_GridMethodKinematic(benchmark::State& state) {
  const SearchJob& job = sys_h_job();
  SearchOptions o = job.options;
  o.method = SearchMethod::grid;
  o.position_step = static_cast<double>(state.range(0)) * 1e-3;
  o.mass_step = static_cast<double>(state.range(1)) * 1e-3;
  o.threads = static_cast<int>(state.range(2));  // count_solutions' own arena
  CountResult r;
  for (auto _ : state) {
    r = count_solutions(job.space, job.target, job.match, o);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  state.counters["solutions"] = static_cast<double>(r.solutions);
  state.counters["points"] = static_cast<double>(grid_points(job.space, job.match, o));
  state.counters["threads"] = static_cast<double>(state.range(2));
}
BENCHMARK(BM_GridMethodKinematic)
    ->ArgNames({"pos_mm", "mass_g", "threads"})
    ->ArgsProduct({{50}, {100}, {1, 2}})
    ->Args({10, 500, 1})
    ->Args({10, 500, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace limbmatch
