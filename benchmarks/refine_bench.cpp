// One minimum-mass local solve on paper 2's Sys H design space (kinematic
// equivalence) per backend, from Sys H itself (a feasible start).
#include <benchmark/benchmark.h>

#include "limbmatch/search/refine.hpp"

namespace limbmatch {
namespace {

struct SysHFixture {
  DesignSpace space;
  Coefficients target;
  DesignVector start{4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2};  // Sys H: l1a, l1b, l2a, l2b

  SysHFixture() {
    space.thigh.length = space.thigh.fixed.length = 0.6;
    space.shank.length = space.shank.fixed.length = 0.5;
    space.thigh.free = {{"m1a", {0, 8}, {0, 0.4}, PositionAnchor::joint},
                        {"m1b", {0, 7}, {0, 0.4}, PositionAnchor::previous}};
    space.shank.free = {{"m2a", {0, 4}, {0, 0.2}, PositionAnchor::joint},
                        {"m2b", {0, 3}, {0, 0.4}, PositionAnchor::previous}};
    Limb sys_h;
    sys_h.thigh = {0.6, {{4.0, 0.2}, {3.5, 0.4}}, {}};
    sys_h.shank = {0.5, {{2.0, 0.1}, {1.5, 0.3}}, {}};
    target = coefficients(sys_h);
  }
};

void run(benchmark::State& state, Solver solver) {
  // Also loads the Ipopt module (on first use) outside the timed loop.
  if (const SolverAvailability a = solver_availability(solver); !a.available) {
    state.SkipWithError(("unavailable: " + a.detail).c_str());
    return;
  }
  const SysHFixture fx;
  const Objective obj{ObjectiveKind::min_mass, {}};
  RefineReport r;
  for (auto _ : state) {
    r = refine(fx.space, fx.target, {}, obj, fx.start, solver, {});
    // The whole report, not one double field: benchmark 1.7's
    // DoNotOptimize(double&) under GCC 12 -O3 left r.objective stale.
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  state.counters["solver_iterations"] = r.iterations;
  state.counters["evaluations"] = r.evaluations;
  state.counters["mass_kg"] = r.objective;
  state.counters["residual"] = r.max_residual;
  state.counters["converged"] = r.status == RefineStatus::converged ? 1.0 : 0.0;
}

void BM_RefineMinMassSlsqp(benchmark::State& state) { run(state, Solver::nlopt_slsqp); }
void BM_RefineMinMassCobyla(benchmark::State& state) { run(state, Solver::nlopt_cobyla); }
void BM_RefineMinMassIpopt(benchmark::State& state) { run(state, Solver::ipopt); }

BENCHMARK(BM_RefineMinMassSlsqp)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RefineMinMassCobyla)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RefineMinMassIpopt)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace limbmatch
