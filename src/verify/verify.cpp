#include "limbmatch/verify/verify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>

#include "limbmatch/core/threads.hpp"
#include "limbmatch/model/validate.hpp"
#include "limbmatch/verify/validate.hpp"

namespace limbmatch {

namespace {

std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

}  // namespace

std::vector<Scenario> default_verify_scenarios() {
  Scenario swing;
  swing.initial = {-0.349066, 0.698132, 0.5, 0.0};
  swing.duration = 1.5;
  swing.sample_interval = 0.005;
  swing.knee_lock = true;
  Scenario wall = swing;
  wall.surfaces.push_back(make_wall(0.3, 0.0, KneeImpact::rigid));
  return {swing, wall};
}

std::vector<SimResult> simulate_reference(const Limb& reference, const VerifyOptions& options,
                                          const Cancellation* cancel) {
  std::vector<InputProblem> problems;
  append_problems(problems, "reference", validate_numbers(reference));
  append_problems(problems, "verify", validate(options));
  throw_if_any("simulate_reference", problems);
  std::vector<SimResult> runs;
  for (const Scenario& sc : options.scenarios)
    runs.push_back(simulate(reference, sc, options.path, cancel));
  return runs;
}

ScenarioComparison compare_runs(const SimResult& design, const SimResult& reference) {
  ScenarioComparison c;
  c.status = design.status;
  c.events = design.events.size();
  c.same_events = design.status == reference.status &&
                  design.events.size() == reference.events.size() &&
                  design.samples.size() == reference.samples.size();
  for (std::size_t i = 0; c.same_events && i < design.events.size(); ++i) {
    const Event &a = design.events[i], &b = reference.events[i];
    if (a.kind != b.kind || a.surface != b.surface) c.same_events = false;
    c.event_time = std::max(c.event_time, std::abs(a.t - b.t));
  }
  if (!c.same_events) c.event_time = INFINITY;
  double design_hip_peak = 0.0, design_knee_peak = 0.0;
  const std::size_t n = std::min(design.samples.size(), reference.samples.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Sample &a = design.samples[i], &b = reference.samples[i];
    c.hip_angle = std::max(c.hip_angle, std::abs(a.state.theta1 - b.state.theta1));
    c.knee_angle = std::max(c.knee_angle, std::abs(a.state.knee() - b.state.knee()));
    c.hip_force = std::max(c.hip_force, (a.forces.hip - b.forces.hip).norm());
    c.knee_force = std::max(c.knee_force, (a.forces.knee - b.forces.knee).norm());
    c.hip_force_peak = std::max(c.hip_force_peak, b.forces.hip.norm());
    c.knee_force_peak = std::max(c.knee_force_peak, b.forces.knee.norm());
    design_hip_peak = std::max(design_hip_peak, a.forces.hip.norm());
    design_knee_peak = std::max(design_knee_peak, a.forces.knee.norm());
  }
  if (n == 0) c.hip_angle = c.knee_angle = INFINITY;
  c.hip_force_ratio = c.hip_force_peak > 0 ? design_hip_peak / c.hip_force_peak : 0.0;
  c.knee_force_ratio = c.knee_force_peak > 0 ? design_knee_peak / c.knee_force_peak : 0.0;
  return c;
}

Verification judge(const std::vector<ScenarioComparison>& scenarios, MatchLevel level,
                   const VerifyThresholds& thresholds) {
  Verification v;
  v.forces_required = level == MatchLevel::full;
  v.scenarios = scenarios;
  auto fail = [&](std::size_t i, const std::string& why) {
    if (v.reason.empty()) v.reason = "scenario " + std::to_string(i) + ": " + why;
  };
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const ScenarioComparison& c = scenarios[i];
    if (!c.same_events) {
      fail(i, "the event sequence differs from the reference's");
      continue;
    }
    if (c.event_time > thresholds.event_time) fail(i, "event times differ by " + short_number(c.event_time) + " s");
    const double angle = std::max(c.hip_angle, c.knee_angle);
    if (!(angle <= thresholds.angle)) fail(i, "angles differ by " + short_number(angle) + " rad");
    if (v.forces_required) {
      const double hip = c.hip_force / std::max(c.hip_force_peak, 1e-300);
      const double knee = c.knee_force / std::max(c.knee_force_peak, 1e-300);
      if (!(std::max(hip, knee) <= thresholds.force))
        fail(i, "joint forces differ by " + short_number(std::max(hip, knee)) +
                    " of the reference's peak");
    }
  }
  v.verified = v.reason.empty() && !scenarios.empty();
  if (scenarios.empty()) v.reason = "no scenario";
  return v;
}

std::vector<Verification> verify_designs(const std::vector<Limb>& designs,
                                         const std::vector<SimResult>& reference_runs,
                                         MatchLevel level, const VerifyOptions& options,
                                         const Cancellation* cancel) {
  // Checked once here: the simulations below then only repeat simulate()'s
  // few comparisons on each scenario.
  std::vector<InputProblem> problems;
  append_problems(problems, "verify", validate(options));
  if (reference_runs.size() != options.scenarios.size())
    problems.push_back({"reference_runs", "must hold one run per scenario (" +
                                              std::to_string(options.scenarios.size()) +
                                              "); got " + std::to_string(reference_runs.size())});
  for (std::size_t i = 0; i < designs.size(); ++i)
    append_problems(problems, index_path("designs", i), validate_numbers(designs[i]));
  throw_if_any("verify_designs", problems);
  std::vector<Verification> out(designs.size());
  struct Worker {
    SimWorkspace workspace;
    SimResult result;
  };
  tbb::enumerable_thread_specific<Worker> workers;
  std::size_t done = 0;  // designs judged (under progress_mutex)
  std::mutex progress_mutex;
  run_with_threads(resolve_threads(options.threads).used, [&] {
    tbb::parallel_for(std::size_t{0}, designs.size(), [&](std::size_t i) {
      Worker& w = workers.local();
      std::vector<ScenarioComparison> comparisons;
      comparisons.reserve(options.scenarios.size());
      // One system per design, built again only for a scenario of another
      // gravity (the scenarios usually share theirs).
      std::optional<SwingSystem> system;
      for (std::size_t s = 0; s < options.scenarios.size() && !cancelled(cancel); ++s) {
        const Scenario& sc = options.scenarios[s];
        if (!system || system->coefficient_model.gravity != sc.gravity)
          system = swing_system(designs[i], sc.gravity, options.path);
        simulate(*system, sc, w.workspace, w.result, cancel);
        comparisons.push_back(compare_runs(w.result, reference_runs[s]));
      }
      // A design whose simulations were cut short is not judged.
      if (cancelled(cancel)) {
        out[i] = Verification{};
        out[i].reason = "not verified: cancelled";
        return;
      }
      out[i] = judge(comparisons, level, options.thresholds);
      if (options.progress) {
        // Counted under the lock that serialises the calls, so the
        // fractions reach the sink in increasing order.
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(static_cast<double>(++done) / static_cast<double>(designs.size()));
      }
    });
  });
  return out;
}

}  // namespace limbmatch
