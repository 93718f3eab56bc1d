// The nearest level on its shipped case (problems/sys_h_nearest_socket.json,
// Sys H with a residual limb and a socket): one budget below the lightest
// similar design (4 kg of prosthesis), and the job's own 10-budget sweep.
// Counters: simulated deviations evaluated and swings simulated per solve.
#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "limbmatch/io/job.hpp"
#include "limbmatch/search/nearest.hpp"

namespace limbmatch {
namespace {

void run(benchmark::State& state, bool sweep) {
  const Job job = load_job(bench::source_path("problems/sys_h_nearest_socket.json"));
  NearestSpec spec = *job.search.nearest;
  if (!sweep) {
    spec.sweep = false;
    spec.budgets = {4.0};
  }
  NearestResult r;
  for (auto _ : state) {
    r = solve_nearest(job.search.space, job.search.reference, job.search.match.lambda, spec,
                      job.verify.scenarios);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  state.counters["budgets"] = static_cast<double>(r.front.size());
  state.counters["evaluations"] = r.evaluations;
  state.counters["swings"] = r.swings;
  state.counters["deviation_rad"] = r.front.front().deviation.value;
}

void BM_NearestOneBudget(benchmark::State& state) { run(state, false); }
void BM_NearestSweep10(benchmark::State& state) { run(state, true); }

BENCHMARK(BM_NearestOneBudget)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_NearestSweep10)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace limbmatch
