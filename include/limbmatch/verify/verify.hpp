// Verification of candidate designs by simulation: every design is simulated
// from its own physical parameters (on the body path by default, so that
// "equal coefficients give equal motion" is checked rather than assumed) and
// compared with the reference's simulation of the same scenario.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "limbmatch/core/cancellation.hpp"
#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/model/limb.hpp"
#include "limbmatch/sim/scenario.hpp"
#include "limbmatch/sim/simulate.hpp"

namespace limbmatch {

struct VerifyThresholds {
  double angle = 1e-8;       // max |hip| and |knee| angle difference [rad]
  double force = 1e-6;       // max joint-force difference / reference's peak force (full match)
  double event_time = 1e-8;  // max difference of corresponding event times [s]
};

struct VerifyOptions {
  bool enabled = true;
  std::vector<Scenario> scenarios;  // default: default_verify_scenarios()
  DynamicsPath path = DynamicsPath::bodies;
  VerifyThresholds thresholds;
  std::size_t max_sample = 20;      // cap on the sampled solutions verified
  int threads = 0;                  // 0 = all cores (at most the cores, threads.hpp)
  // A progress sink: the fraction of designs done, from any worker (serialised).
  std::function<void(double)> progress;
};

// Paper 2's swing from toe-off (hip -20 deg, knee 40 deg, hip rate 0.5 rad/s)
// with the knee lock, 1.5 s, no surface; and the same swing stopped by an
// inelastic wall 0.3 m ahead of the hip with a rigid knee.
std::vector<Scenario> default_verify_scenarios();

// One design against the reference on one scenario.
struct ScenarioComparison {
  SimStatus status = SimStatus::completed;  // the design's run
  std::size_t events = 0;                   // the design's event count
  bool same_events = false;     // same sequence of event kinds (and surfaces)
  double event_time = 0.0;      // max |t_design - t_reference| over the events [s]
  double hip_angle = 0.0;       // max |theta1 difference| over the samples [rad]
  double knee_angle = 0.0;      // max |kappa difference| [rad]
  double hip_force = 0.0;       // max |F_hip difference| (world frame) [N]
  double knee_force = 0.0;      // max |F_knee difference| [N]
  double hip_force_peak = 0.0;  // reference's peak |F_hip| [N]
  double knee_force_peak = 0.0; // reference's peak |F_knee| [N]
  double hip_force_ratio = 0.0;  // design's peak |F_hip| / reference's
  double knee_force_ratio = 0.0; // design's peak |F_knee| / reference's
};

struct Verification {
  bool verified = false;
  bool forces_required = false;  // full match: forces must agree too
  std::string reason;            // why not verified ("" when verified)
  std::vector<ScenarioComparison> scenarios;
};

// Simulations of the reference, one per scenario (shared read-only by the
// workers). A cancelled one has status SimStatus::cancelled. Throws
// InputError ("simulate_reference") for a reference the equations cannot
// take (`reference...`, validate_numbers) or invalid options
// (`verify.scenarios[0]...`, verify/validate.hpp).
std::vector<SimResult> simulate_reference(const Limb& reference, const VerifyOptions& options,
                                          const Cancellation* cancel = nullptr);

// Verifies every design in parallel (TBB, one workspace per worker, results
// stored by index: identical for any thread count). Throws InputError
// ("verify_designs") for invalid options (`verify...`), a design the
// equations cannot take (`designs[3].thigh...`, validate_numbers) or not one
// reference run per scenario. `cancel` is polled before each design and
// inside each simulation: once it is requested the designs not done are not
// verified (their reason says so) and the call returns within a few
// milliseconds.
std::vector<Verification> verify_designs(const std::vector<Limb>& designs,
                                         const std::vector<SimResult>& reference_runs,
                                         MatchLevel level, const VerifyOptions& options,
                                         const Cancellation* cancel = nullptr);

// The comparison of one run against the reference run, and the verdict.
ScenarioComparison compare_runs(const SimResult& design, const SimResult& reference);
Verification judge(const std::vector<ScenarioComparison>& scenarios, MatchLevel level,
                   const VerifyThresholds& thresholds);

}  // namespace limbmatch
