// Cost of one right-hand-side evaluation on the coefficient path.
#include <benchmark/benchmark.h>

#include "bench_support.hpp"

#include "limbmatch/dynamics/dynamics.hpp"

namespace limbmatch {
namespace {

using bench::sys_h;

void BM_FreeAccelerations(benchmark::State& state) {
  const SwingModel m = swing_model(sys_h());
  Vec2 q(0.3, -0.2), qd(1.0, 2.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    const Vec2 qdd = free_accelerations(m, q, qd);
    benchmark::DoNotOptimize(qdd);
  }
}
BENCHMARK(BM_FreeAccelerations);

void BM_JointForces(benchmark::State& state) {
  const SwingModel m = swing_model(sys_h());
  Vec2 q(0.3, -0.2), qd(1.0, 2.0), qdd(0.5, -1.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    const JointForces F = joint_forces(m, q, qd, qdd);
    benchmark::DoNotOptimize(F);
  }
}
BENCHMARK(BM_JointForces);

}  // namespace
}  // namespace limbmatch
