// Cost of the swing simulator: one Sys H swing from toe-off (2 s, knee-lock events and an inelastic wall,
// rtol = atol = 1e-10) on each path with a reused workspace.
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "bench_support.hpp"
#include "limbmatch/io/simulation_json.hpp"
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

// The parts of one answer to `limbmatch simulate` (and POST /v1/simulate) on
// problems/sys_h_swing.json (2 s, 201 samples): reading the document,
// simulating with samples, writing the result document.
std::string swing_text() {
  std::ifstream in(LIMBMATCH_SOURCE_DIR "/problems/sys_h_swing.json");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void BM_SwingDocument_Read(benchmark::State& state) {
  const std::string text = swing_text();
  for (auto _ : state) {
    Diagnostics diag;
    const SimulationFile file = parse_simulation(parse_json_text(text, "swing"), diag);
    benchmark::DoNotOptimize(file.scenario.duration);
  }
}
BENCHMARK(BM_SwingDocument_Read)->Unit(benchmark::kMicrosecond);

void BM_SwingDocument_Simulate(benchmark::State& state) {
  Diagnostics diag;
  const SimulationFile file = parse_simulation(parse_json_text(swing_text(), "swing"), diag);
  for (auto _ : state) {
    const SimResult result = simulate(file.limb, file.scenario, DynamicsPath::bodies);
    benchmark::DoNotOptimize(result.samples.data());
  }
}
BENCHMARK(BM_SwingDocument_Simulate)->Unit(benchmark::kMicrosecond);

void BM_SwingDocument_Write(benchmark::State& state) {
  Diagnostics diag;
  const SimulationFile file = parse_simulation(parse_json_text(swing_text(), "swing"), diag);
  const SimResult result = simulate(file.limb, file.scenario, DynamicsPath::bodies);
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::ostringstream out;
    write_simulation_json(out, result, file.scenario, DynamicsPath::bodies, 1);
    bytes = out.view().size();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["samples"] = static_cast<double>(result.samples.size());
}
BENCHMARK(BM_SwingDocument_Write)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace limbmatch
