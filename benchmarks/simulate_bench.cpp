// Cost of the swing simulator: one Sys H swing from toe-off (2 s, knee-lock events and an inelastic wall,
// rtol = atol = 1e-10) on each path with a reused workspace.
#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "limbmatch/sim/simulate.hpp"

namespace limbmatch {
namespace {

using bench::sys_h;

Scenario toe_off() { return bench::toe_off_scenario(); }

// (The right-hand side alone is measured on both paths in swing_scaling_bench,
// the coefficient path's functions in dynamics_bench.)
void BM_SysHSwing(benchmark::State& state, DynamicsPath path, StepperKind stepper) {
  Scenario sc = toe_off();
  sc.stepper = stepper;
  const SwingSystem sys = swing_system(sys_h(), sc.gravity, path);
  SimWorkspace ws;
  SimResult result;
  simulate(sys, sc, ws, result);  // warm: buffers reach their size
  for (auto _ : state) {
    simulate(sys, sc, ws, result);
    benchmark::DoNotOptimize(result.final_state);
  }
  state.counters["rhs_per_swing"] = static_cast<double>(result.rhs_evaluations);
  state.counters["steps_per_swing"] = static_cast<double>(result.steps);
  state.counters["events"] = static_cast<double>(result.events.size());
}
BENCHMARK_CAPTURE(BM_SysHSwing, coefficients, DynamicsPath::coefficients, StepperKind::dop853)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SysHSwing, bodies, DynamicsPath::bodies, StepperKind::dop853)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SysHSwing, bodies_dopri5, DynamicsPath::bodies, StepperKind::dopri5)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SysHSwing, bodies_bulirsch_stoer, DynamicsPath::bodies,
                  StepperKind::bulirsch_stoer)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace limbmatch
