// The swing of problems/sys_h_swing.json exactly as shipped (Sys H, 2 s from
// toe-off, knee lock on, the inelastic wall, samples every 0.01 s, rtol = atol
// = 1e-10) as benchmarks/run measures it: one trajectory per path and stepper,
// the right-hand-side cost per path (so evaluations x cost, the compute bound,
// can be set beside the trajectory time), and the throughput of verified
// swings of kinematic twins of Sys H on 1 and 2 threads.
//
// The counters carry each run's answer (final state, events, evaluations) so
// that the harness can check the scipy comparator against the same numbers.
#include <benchmark/benchmark.h>

#include "bench_support.hpp"

#include <cmath>
#include <cstring>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "limbmatch/dynamics/body_dynamics.hpp"
#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/dynamics/dynamics.hpp"
#include "limbmatch/sim/simulate.hpp"

namespace limbmatch {
namespace {

using bench::sys_h;

// problems/sys_h_swing.json as shipped, at another tolerance when asked.
Scenario shipped_scenario(double tolerance) {
  Scenario sc = bench::toe_off_scenario();
  sc.tolerance = {tolerance, tolerance};
  return sc;
}

// The verified swings' scenario: the same file's free swing (its wall
// removed) with the final state only, as verification compares it.
Scenario verify_scenario() {
  Scenario sc = bench::toe_off_scenario();
  sc.surfaces.clear();
  sc.sample_interval = sc.duration;
  return sc;
}

void answer_counters(benchmark::State& state, const SimResult& r) {
  state.counters["rhs_evaluations"] = static_cast<double>(r.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["events"] = static_cast<double>(r.events.size());
  state.counters["completed"] = r.status == SimStatus::completed ? 1.0 : 0.0;
  state.counters["samples"] = static_cast<double>(r.samples.size());
  state.counters["final_theta1"] = r.final_state.theta1;
  state.counters["final_phi"] = r.final_state.phi;
  state.counters["final_theta1_rate"] = r.final_state.theta1_rate;
  state.counters["final_phi_rate"] = r.final_state.phi_rate;
  state.counters["final_locked"] = r.final_locked ? 1.0 : 0.0;
  for (std::size_t i = 0; i < r.events.size() && i < 8; ++i) {
    const std::string k = "event" + std::to_string(i);
    state.counters[k + "_t"] = r.events[i].t;
    state.counters[k + "_lock"] = r.events[i].kind == EventKind::knee_lock ? 1.0 : 0.0;
  }
}

// One trajectory of the shipped file (its wall, its 201 samples with forces
// and energy). Args: path (0 coefficients, 1 bodies), tolerance exponent (10
// is the file's own), stepper (0 DOP853, 1 Odeint's Dormand-Prince 5(4), 2
// Odeint's Bulirsch-Stoer).
void BM_SwingSysH(benchmark::State& state) {
  const auto path = state.range(0) == 0 ? DynamicsPath::coefficients : DynamicsPath::bodies;
  const double tol = std::pow(10.0, -static_cast<double>(state.range(1)));
  Scenario sc = shipped_scenario(tol);
  constexpr StepperKind kSteppers[] = {StepperKind::dop853, StepperKind::dopri5,
                                       StepperKind::bulirsch_stoer};
  sc.stepper = kSteppers[state.range(2)];
  const SwingSystem sys = swing_system(sys_h(), sc.gravity, path);
  SimWorkspace ws;
  SimResult r;
  simulate(sys, sc, ws, r);  // warm: the buffers reach their size
  for (auto _ : state) {
    simulate(sys, sc, ws, r);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  answer_counters(state, r);
}
BENCHMARK(BM_SwingSysH)
    ->ArgNames({"bodies", "tol_exp", "stepper"})
    ->Args({0, 10, 0})
    ->Args({1, 10, 0})
    ->Args({0, 10, 1})
    ->Args({1, 10, 1})
    ->Args({0, 10, 2})
    ->Args({1, 10, 2})
    ->Unit(benchmark::kMicrosecond);

// A tight run (1e-13) for the harness's accuracy check: not a timing claim.
BENCHMARK(BM_SwingSysH)
    ->Name("BM_SwingSysHTight")
    ->ArgNames({"bodies", "tol_exp", "stepper"})
    ->Args({1, 13, 0})
    ->Iterations(1)
    ->Unit(benchmark::kMicrosecond);

// Right-hand side of the free swing on each path (what the integrator calls).
void BM_RhsCoefficients(benchmark::State& state) {
  const SwingModel m = swing_model(sys_h());
  Vec2 q(0.3, -0.2), qd(1.0, 2.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(qd);
    const Vec2 qdd = free_accelerations(m, q, qd);
    benchmark::DoNotOptimize(qdd);
  }
}
BENCHMARK(BM_RhsCoefficients);

void BM_RhsBodies(benchmark::State& state) {
  const BodyModel m = body_model(sys_h());
  Vec2 q(0.3, -0.2), qd(1.0, 2.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(qd);
    const Vec2 qdd = body_free_accelerations(m, q, qd);
    benchmark::DoNotOptimize(qdd);
  }
}
BENCHMARK(BM_RhsBodies);

// The same right-hand sides chained: each evaluation's state takes a step
// along the last one's accelerations, as an integrator's stages do, so
// their latency is measured rather than the throughput of independent
// evaluations that the loops above let the processor overlap. DOP853's
// evaluations form such a chain (a stage's state needs the last stage's
// derivative): evaluations x this cost is the bound a serial swing can reach.
template <class Model, class Accelerations>
void chained(benchmark::State& state, const Model& m, Accelerations accelerations) {
  Vec2 q(0.3, -0.2), qd(1.0, 2.0);
  for (auto _ : state) {
    const Vec2 qdd = accelerations(m, q, qd);
    // A step too small to move the state: the next evaluation waits for it.
    q += 1e-300 * qdd;
  }
  benchmark::DoNotOptimize(q);
}

void BM_RhsCoefficientsChained(benchmark::State& state) {
  chained(state, swing_model(sys_h()), [](const SwingModel& m, const Vec2& q, const Vec2& qd) {
    return free_accelerations(m, q, qd);
  });
}
BENCHMARK(BM_RhsCoefficientsChained);

void BM_RhsBodiesChained(benchmark::State& state) {
  chained(state, body_model(sys_h()), [](const BodyModel& m, const Vec2& q, const Vec2& qd) {
    return body_free_accelerations(m, q, qd);
  });
}
BENCHMARK(BM_RhsBodiesChained);

// Two point masses at r0 < r1 with first moment S and second moment J.
bool two_masses(double S, double J, double r0, double r1, std::vector<PointMass>& out) {
  const double m1 = (J - r0 * S) / (r1 * (r1 - r0));
  const double m0 = (r1 * S - J) / (r0 * (r1 - r0));
  if (!(m0 > 0.0 && m1 > 0.0)) return false;
  out = {{m0, r0}, {m1, r1}};
  return true;
}

// Kinematic twins of Sys H: other mass positions, masses solved for a, d, e, f.
std::vector<Limb> kinematic_twins(std::size_t n) {
  const Coefficients t = coefficients(sys_h());
  std::vector<Limb> out;
  for (int k = 0; out.size() < n; ++k) {
    const double s0 = 0.04 + 0.01 * (k % 13), s1 = 0.26 + 0.02 * ((k / 13) % 11);
    const double t0 = 0.05 + 0.02 * ((k / 143) % 9), t1 = 0.42 + 0.015 * ((k / 1287) % 11);
    Limb limb;
    limb.shank.length = 0.5;
    limb.thigh.length = 0.6;
    if (!two_masses(t.d, t.a, s0, s1, limb.shank.masses)) continue;
    const double M2 = limb.shank.masses[0].mass + limb.shank.masses[1].mass;
    if (!two_masses(t.e - M2 * 0.6, t.f - M2 * 0.36, t0, t1, limb.thigh.masses)) continue;
    out.push_back(limb);
  }
  return out;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Verified swings on the body path: every twin simulated from its own bodies
// and its final state compared with the reference's. Arg: threads.
void BM_VerifiedSwings(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const Scenario sc = verify_scenario();
  const std::vector<Limb> twins = kinematic_twins(512);
  std::vector<SwingSystem> systems;
  for (const Limb& l : twins) systems.push_back(swing_system(l, sc.gravity, DynamicsPath::bodies));
  const SimResult ref = simulate(sys_h(), sc, DynamicsPath::bodies);

  // Serial answers, to show that the parallel runs give the same bits.
  std::vector<SwingState> serial(twins.size());
  {
    SimWorkspace ws;
    SimResult r;
    for (std::size_t i = 0; i < twins.size(); ++i) {
      simulate(systems[i], sc, ws, r);
      serial[i] = r.final_state;
    }
  }

  struct Worker {
    SimWorkspace ws;
    SimResult r;
  };
  tbb::enumerable_thread_specific<Worker> workers;
  std::vector<SwingState> finals(twins.size());
  std::vector<char> verified(twins.size(), 0);
  tbb::task_arena arena(threads);
  for (auto _ : state) {
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, twins.size(), [&](std::size_t i) {
        Worker& w = workers.local();
        simulate(systems[i], sc, w.ws, w.r);
        finals[i] = w.r.final_state;
        // 1e-8 rad: the verification threshold of limbmatch (angles).
        verified[i] = w.r.status == ref.status && w.r.events.size() == ref.events.size() &&
                      std::abs(w.r.final_state.theta1 - ref.final_state.theta1) < 1e-8 &&
                      std::abs(w.r.final_state.phi - ref.final_state.phi) < 1e-8;
      });
    });
    benchmark::ClobberMemory();
  }
  double mismatches = 0.0, ok = 0.0;
  for (std::size_t i = 0; i < twins.size(); ++i) {
    ok += verified[i];
    const SwingState& a = finals[i];
    const SwingState& b = serial[i];
    if (!(same_bits(a.theta1, b.theta1) && same_bits(a.phi, b.phi) &&
          same_bits(a.theta1_rate, b.theta1_rate) && same_bits(a.phi_rate, b.phi_rate)))
      mismatches += 1.0;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(twins.size()));
  state.counters["designs"] = static_cast<double>(twins.size());
  state.counters["verified"] = ok;
  state.counters["mismatches_vs_serial"] = mismatches;
  state.counters["threads"] = threads;
}
BENCHMARK(BM_VerifiedSwings)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace limbmatch
