// The `nearest` match level (docs/model.md "Nearest under a mass budget"):
// within a mass budget, the design whose passive swing departs least from
// the reference's, and by how much.
//
// The passive swing is homogeneous of degree one in (a, b, d, e, f), so its
// departure depends only on their ratios. A budget at or above the lightest
// `similar` design admits deviation zero: that design is the answer. Below it
// the ratios must give way, and the answer is found in two stages:
//   1. surrogate: rho^T W rho with rho = ln(c / c_ref) over a, d, e, f (b
//      moves with d, h is fixed) and W the Gauss-Newton matrix of the swing's
//      sensitivities to those log-coefficients along the reference swing
//      (central finite differences of the coefficient-path simulation),
//      minimised under the budget by SLSQP from many starts;
//   2. truth: the simulated deviation itself (coefficient path), minimised
//      under the budget by COBYLA from the best surrogate designs and the
//      next smaller budget's answer.
// Both stages share one DesignProblem (design_problem.hpp): bounds, link
// constraints and the budget as one more linear inequality.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "limbmatch/core/cancellation.hpp"
#include "limbmatch/core/input_error.hpp"
#include "limbmatch/model/limb.hpp"
#include "limbmatch/search/design_space.hpp"
#include "limbmatch/search/refine.hpp"
#include "limbmatch/search/search_options.hpp"
#include "limbmatch/sim/scenario.hpp"
#include "limbmatch/sim/simulate.hpp"

namespace limbmatch {

// What a budget bounds.
enum class BudgetKind {
  total_mass,       // the whole limb's mass, fixed parts included [kg]
  prosthesis_mass,  // the free masses only: what the design adds to its fixed parts
                    // (a socket, a residual limb), which are not counted [kg]
};
std::string to_string(BudgetKind kind);

enum class DeviationMeasure {
  max_angle,  // max over scenarios and samples of |hip| and |knee| angle difference [rad]
  rms_angle,  // root mean square of both angle differences over every sample [rad]
};
std::string to_string(DeviationMeasure measure);

// The scalar a design is judged by:
//   value = angle measure + event_weight x max |event-time difference|.
// The default 1 rad/s prices 1 ms of event timing like 1 mrad (0.057 deg)
// of angle: about the hip's mean angular speed over the swing (0.7 rad in
// 0.4 s from toe-off to knee lock), so neither term dominates by units alone.
struct DeviationSpec {
  DeviationMeasure measure = DeviationMeasure::max_angle;
  double event_weight = 1.0;  // [rad/s], >= 0
};

struct NearestSpec {
  BudgetKind kind = BudgetKind::total_mass;
  std::vector<double> budgets;  // [kg], ascending, each > 0
  bool sweep = false;           // given as `budgets: [lo, hi, n]` (n points, ends included)
  DeviationSpec deviation;
};

// The budgets of a sweep [lo, hi, n]: n evenly spaced values, ends included
// (n = 1: lo).
std::vector<double> budget_sweep(double lo, double hi, std::size_t n);

// The spec's own rules, paths relative to `match`: `budget.total_mass` (or
// `budget.prosthesis_mass`, `budgets`) finite and > 0, a sweep ascending
// with n >= 1 (`budgets`), `deviation.event_weight` finite and >= 0.
std::vector<InputProblem> validate(const NearestSpec& spec);

// Whether the space can meet every budget at all: each budget at least the
// space's lightest design (every free mass at its lower end, with the fixed
// parts for a total_mass budget).
// Paths as validate's.
std::vector<InputProblem> validate_budgets(const NearestSpec& spec, const DesignSpace& space);

// A design's swing against the reference's, scenario by scenario. Samples are
// paired by time (the regular sample grid common to both runs; event samples
// fall between grid points and are compared through the event times), events
// by index up to the first that differs in kind or surface.
struct ScenarioDeviation {
  SimStatus status = SimStatus::completed;  // the design's run
  bool same_events = false;   // same status, event count, kinds and surfaces
  std::size_t samples = 0;    // samples paired
  double hip_max = 0.0;       // max |theta1 difference| [rad]
  double knee_max = 0.0;      // max |kappa difference| [rad]
  double hip_rms = 0.0;       // rms theta1 difference [rad]
  double knee_rms = 0.0;      // rms kappa difference [rad]
  double event_time = 0.0;    // max |t_design - t_reference| over the paired events [s]
  double hip_force = 0.0;     // max |F_hip difference| [N]
  double knee_force = 0.0;    // max |F_knee difference| [N]
};

struct SwingDeviation {
  std::vector<ScenarioDeviation> scenarios;
  bool same_events = false;  // on every scenario
  double hip_max = 0.0, knee_max = 0.0;  // max over the scenarios [rad]
  double hip_rms = 0.0, knee_rms = 0.0;  // over every paired sample of every scenario [rad]
  double event_time = 0.0;               // max over the scenarios [s]
  double hip_force = 0.0, knee_force = 0.0;  // max over the scenarios [N]
  double value = 0.0;  // the spec's measure [rad]; kNoSwing when a run failed or paired nothing
};

// The value of a design whose swing could not be compared (a failed run):
// larger than any angle difference, finite for the solvers.
inline constexpr double kNoSwing = 1e3;

// One run per scenario each; runs.size() == reference.size().
SwingDeviation swing_deviation(const std::vector<SimResult>& runs,
                               const std::vector<SimResult>& reference,
                               const DeviationSpec& spec);

// d(theta1, kappa)/d ln c at every sample of the reference swing, and
// d t_event / d ln c at every event, for c = a, d, e, f (d with b = d l1).
struct SwingSensitivity {
  static constexpr std::size_t kRatios = 4;  // a, d, e, f
  std::vector<std::array<double, kRatios>> hip, knee;  // per paired sample [rad]
  std::vector<std::array<double, kRatios>> events;     // per event [s]
  // Gauss-Newton weights: mean over samples of (s_hip s_hip^T + s_knee s_knee^T) / 2
  // plus event_weight^2 x the sum of s_event s_event^T, row-major [rad^2].
  std::array<double, kRatios * kRatios> weights{};
  int swings = 0;  // simulations run
};

// By central differences (step 1e-4 in ln c) of the coefficient-path swing
// of `reference` on every scenario.
SwingSensitivity swing_sensitivity(const Limb& reference, const std::vector<Scenario>& scenarios,
                                   const DeviationSpec& spec);

// The surrogate's value for log-coefficient residuals rho (a, d, e, f): the
// spec's measure of the linearised swing (max or rms of S rho) plus
// event_weight x max |S_event rho| [rad].
double surrogate_deviation(const SwingSensitivity& s, const std::array<double, 4>& rho,
                           const DeviationSpec& spec);

struct NearestOptions {
  int surrogate_starts = 24;        // Halton starts of stage 1 per budget (besides the others)
  std::size_t truth_starts = 3;     // best distinct surrogate designs refined by stage 2
  int truth_evaluations = 400;      // COBYLA evaluations per stage-2 solve
  double truth_tolerance = 1e-7;    // COBYLA's relative objective tolerance
  double truth_step = 0.02;         // COBYLA's initial step, relative to each variable's range
  int threads = 0;                  // unused: every stage runs on one thread (deterministic)
};

// One budget's answer.
struct NearestDesign {
  double budget = 0.0;            // [kg] of the spec's kind
  bool similar = false;           // the budget admits the lightest similar design: this is it
  bool found = false;             // some design was evaluated
  DesignVector x;
  double lambda = 0.0;            // similar: its common factor; else the least-squares one
  double total_mass = 0.0;        // [kg]
  double prosthesis_mass = 0.0;   // the total less the residual limb (design_prosthesis_mass) [kg]
  double free_mass = 0.0;         // the free masses' sum (what a prosthesis_mass budget bounds) [kg]
  std::array<double, 4> rho{};    // ln(c / c_ref) for a, d, e, f [-]
  double surrogate = 0.0;         // surrogate_deviation of rho [rad]
  SwingDeviation deviation;       // simulated, coefficient path
  RefineReport surrogate_solve;   // stage 1's best solve (solver nlopt_slsqp)
  RefineReport truth_solve;       // stage 2's best solve (solver nlopt_cobyla); none when similar
  int surrogate_solves = 0;       // stage-1 solves run
  int truth_solves = 0;           // stage-2 solves run
  int evaluations = 0;            // simulated deviations evaluated (stage 2 and checks)
  int swings = 0;                 // simulations run for this budget
  double seconds = 0.0;           // wall time of this budget [s]
};

struct NearestResult {
  bool similar_found = false;     // some similar design exists in the space
  DesignVector similar_x;         // the lightest similar design found
  double similar_lambda = 0.0;
  double similar_budget = 0.0;    // its mass of the spec's kind [kg]
  RefineReport similar_solve;     // the solve that found it
  SwingSensitivity sensitivity;
  std::vector<NearestDesign> front;  // one per budget, ascending
  int swings = 0;                 // every simulation run
  int evaluations = 0;
  double seconds = 0.0;
  bool cancelled = false;
};

// Solves every budget of `spec` (ascending, each warm-started from the one
// below). `scenarios` are the ones the deviation is measured on; `starts` are
// further design vectors tried by both the similar minimum and stage 1 (the
// grid's best, say). Throws InputError ("nearest") when the space, the
// spec, the budgets or the scenarios break their rules; numerical trouble is
// reported in the solves. `progress` hears the fraction of budgets done;
// `cancel` is polled in every evaluation.
NearestResult solve_nearest(const DesignSpace& space, const Limb& reference,
                            const Range& lambda, const NearestSpec& spec,
                            const std::vector<Scenario>& scenarios,
                            const NearestOptions& options = {},
                            const std::vector<DesignVector>& starts = {},
                            const ProgressCallback* progress = nullptr,
                            const Cancellation* cancel = nullptr);

// The simulated deviation of one design on the given path, its runs against
// the reference's runs on the same scenarios (for verification: the body
// path from the design's own bodies).
SwingDeviation design_deviation(const DesignSpace& space, const DesignVector& x,
                                const std::vector<Scenario>& scenarios,
                                const std::vector<SimResult>& reference_runs,
                                const DeviationSpec& spec, DynamicsPath path);

}  // namespace limbmatch
