// The hybrid swing (docs/model.md "Events: the hybrid swing"): free double
// pendulum, knee lock (plastic impact), knee unlock by the complementarity
// rule, and foot impacts on half-plane surfaces with restitution. Integrated
// with DOP853 (default, dop853.hpp) or Boost.Odeint's steppers; every event is
// located by root finding (toms748) on the dense output to 1e-12 s.
//
// For repeated runs (parallel verification): build one SwingSystem, share it
// read-only, give each worker its own SimWorkspace and SimResult; after the
// first run nothing in the integration loop allocates (with dop853 or dopri5;
// Odeint's Bulirsch-Stoer allocates two small vectors per step attempt inside
// Boost), and the result does not depend on which worker ran it.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "limbmatch/core/cancellation.hpp"
#include "limbmatch/dynamics/body_dynamics.hpp"
#include "limbmatch/dynamics/dynamics.hpp"
#include "limbmatch/model/limb.hpp"
#include "limbmatch/sim/scenario.hpp"

namespace limbmatch {

// Which equations of motion drive the simulation.
enum class DynamicsPath {
  coefficients,  // mass matrix from a, b, d, e, f (fast)
  bodies,        // assembled from the limb's own bodies (for verification)
};

std::string_view to_string(DynamicsPath path);

// A limb prepared for simulation on one path (immutable while simulating).
// Its models carry the gravity they were built for; the scenario's gravity is
// the one that counts, and simulate() refuses a system built for another.
struct SwingSystem {
  DynamicsPath path = DynamicsPath::bodies;
  SwingModel coefficient_model;  // used on the coefficient path (and for l1, l2)
  BodyModel body_model;          // used on the body path
};

// Both models of a (valid, model/validate.hpp) limb, for a scenario's gravity.
SwingSystem swing_system(const Limb& limb, double gravity, DynamicsPath path);

// The state in absolute coordinates.
struct SwingState {
  double theta1 = 0.0;       // [rad]
  double phi = 0.0;          // [rad]
  double theta1_rate = 0.0;  // [rad/s]
  double phi_rate = 0.0;     // [rad/s]
  double knee() const { return theta1 - phi; }            // kappa [rad]
  double knee_rate() const { return theta1_rate - phi_rate; }  // kappa' [rad/s]
};

struct Sample {
  double t = 0.0;  // [s]
  SwingState state;
  double theta1_acc = 0.0;  // [rad/s^2]
  double phi_acc = 0.0;     // [rad/s^2]
  double knee_acc() const { return theta1_acc - phi_acc; }
  JointForces forces;       // hip on thigh, thigh on shank [N]
  double energy = 0.0;      // [J], zero potential at hip level
  Vec2 foot = Vec2::Zero(); // [m]
  bool locked = false;      // knee held at full extension by the stop
};

// A simulation holds every sample in memory (one Sample each, plus the event
// samples), so the sample count is bounded by memory: at most kMaxSampleBytes
// of samples, kMaxSamples of them (validate(Scenario) refuses a duration and
// sample_interval that would need more). Written as CSV, a sample takes
// about 740 bytes more.
inline constexpr std::size_t kMaxSampleBytes = std::size_t{512} << 20;  // 512 MiB
inline constexpr std::size_t kMaxSamples = kMaxSampleBytes / sizeof(Sample);

enum class EventKind { knee_lock, knee_unlock, contact };
std::string_view to_string(EventKind kind);

struct Event {
  EventKind kind = EventKind::contact;
  double t = 0.0;     // [s]
  int surface = -1;   // index into Scenario::surfaces for a contact, else -1
  SwingState before, after;
  bool locked_before = false, locked_after = false;
  double energy_before = 0.0, energy_after = 0.0;  // [J]
  double energy_lost() const { return energy_before - energy_after; }
};

enum class SimStatus {
  completed,           // reached the end time
  first_contact,       // stopped at the first foot contact, as asked
  event_count,         // stopped after stop.after_events events, as asked
  event_cap,           // max_events reached: chattering or a cascade of impacts
  resting_contact,     // the foot stays pressed against a surface (sliding is not modelled)
  step_failure,        // the integrator failed (non-finite state or no acceptable step)
  step_budget,         // Scenario::max_steps accepted steps spent before the end time
  invalid_initial_state,  // the foot starts inside a surface
  cancelled,           // stopped early by a cancellation request (the samples end there)
};
std::string_view to_string(SimStatus status);

struct SimResult {
  SimStatus status = SimStatus::completed;
  std::string message;
  std::vector<Sample> samples;
  std::vector<Event> events;
  long steps = 0;            // accepted integration steps [count]
  long rhs_evaluations = 0;  // right-hand-side evaluations [count]
  double end_time = 0.0;     // where the simulation stopped [s]
  SwingState final_state;
  bool final_locked = false;
};

// Every buffer of a simulation (integrators, guard values), reused from run to
// run. One per worker; not shared between threads.
struct SimBuffers;
struct SimWorkspace {
  SimWorkspace();
  ~SimWorkspace();
  SimWorkspace(SimWorkspace&&) noexcept;
  SimWorkspace& operator=(SimWorkspace&&) noexcept;
  std::unique_ptr<SimBuffers> buffers;
};

// The prepared form. `result` is overwritten (its vectors keep their
// capacity). Throws InputError ("simulate", paths `scenario.duration`, ...)
// for a scenario that breaks its rules (sim/validate.hpp) or a system built
// for another gravity than the scenario's; checking costs a few comparisons.
// The integration polls `cancel` every 16 steps and stops with
// SimStatus::cancelled once it is requested.
void simulate(const SwingSystem& system, const Scenario& sc, SimWorkspace& ws, SimResult& result,
              const Cancellation* cancel = nullptr);

// One-off convenience; throws InputError for a limb the equations cannot
// take (`limb.thigh.length`, validate_numbers in model/validate.hpp) or an
// invalid scenario (`scenario...`).
SimResult simulate(const Limb& limb, const Scenario& sc, DynamicsPath path,
                   const Cancellation* cancel = nullptr);

// Initial absolute state of a scenario.
SwingState initial_state(const InitialState& init);

}  // namespace limbmatch
