// What to simulate: the initial state, the surfaces the foot can strike, the
// integration tolerances and when to stop. Plain data with defaults; the JSON
// boundary (scenario_json.hpp) validates it, the simulator trusts it.
#pragma once

#include <string_view>
#include <vector>

#include "limbmatch/dynamics/dynamics.hpp"

namespace limbmatch {

// Clinical angles (docs/model.md): hip flexion theta1, knee flexion kappa = theta1 - phi.
struct InitialState {
  double hip = 0.0;        // hip flexion theta1 [rad], forward positive
  double knee = 0.0;       // knee flexion kappa [rad], >= 0 when the knee lock is on
  double hip_rate = 0.0;   // theta1' [rad/s]
  double knee_rate = 0.0;  // kappa' [rad/s]
};

enum class SurfaceKind { wall, ground, half_plane };

// Whether a locked knee survives a foot impact (docs/model.md "Foot contact").
enum class KneeImpact {
  rigid,    // the lock holds through the impact (1-DoF impact law)
  impulse,  // the impulse decides: it unlocks a knee it would flex
};

// A half-plane obstacle for the foot. The foot's gap n . (p - point) must stay
// >= 0; the hip (origin) lies in the free side.
struct Surface {
  SurfaceKind kind = SurfaceKind::wall;
  Vec2 point = Vec2(0.3, 0.0);    // a point on the boundary line [m]
  Vec2 normal = Vec2(-1.0, 0.0);  // unit normal out of the obstacle, into free space
  double restitution = 0.0;       // coefficient of restitution, in [0, 1]
  KneeImpact knee = KneeImpact::rigid;
};

// A vertical wall at x (in front of the hip for x > 0, behind for x < 0), x != 0.
Surface make_wall(double x, double restitution = 0.0, KneeImpact knee = KneeImpact::rigid);
// A ground line at height y < 0 (below the hip).
Surface make_ground(double y, double restitution = 0.0, KneeImpact knee = KneeImpact::rigid);

// The foot's gap to a surface [m]: >= 0 on the free side.
inline double surface_gap(const Surface& s, const Vec2& foot) {
  return s.normal.dot(foot - s.point);
}

struct Tolerance {
  // The local error test on (theta1, phi, theta1', phi'), with
  // sc_i = absolute + relative |x_i|: dop853 takes the RMS of err_i / sc_i
  // (|x_i| the larger of the step's two ends), as Hairer's DOP853 and scipy
  // do; dopri5 and bulirsch_stoer take Odeint's max_i |err_i| / sc_i (the
  // dt |dx/dt| term off). Below 1 is accepted.
  double relative = 1e-10;  // > 0
  double absolute = 1e-10;  // > 0
};

enum class StepperKind {
  dop853,          // Dormand-Prince 8(5,3) with 7th-order dense output (default)
  dopri5,          // Odeint's controlled Dormand-Prince 5(4) with its dense output
  bulirsch_stoer,  // Odeint's Bulirsch-Stoer with dense output, for tight tolerances
};
std::string_view to_string(StepperKind kind);

struct StopConditions {
  bool first_contact = false;  // stop after the first foot contact
  int after_events = 0;        // stop after this many events [count], 0 = never
};

// One knot of the joint torque table; linear in between, held constant
// before the first knot and after the last.
struct TorqueKnot {
  double t = 0.0;     // [s], strictly increasing along the table
  double hip = 0.0;   // hip torque on the thigh, flexion positive [N m]
  double knee = 0.0;  // knee torque, flexion positive [N m]
};

struct Scenario {
  InitialState initial;
  double duration = 1.0;         // end time [s], > 0
  double sample_interval = 0.01; // [s], > 0 (samples at k * interval, k = 0, 1, ...)
  double gravity = 9.81;         // [m/s^2], >= 0
  bool knee_lock = true;         // a stop at full extension (kappa >= 0)
  std::vector<Surface> surfaces;
  Tolerance tolerance;
  StepperKind stepper = StepperKind::dop853;
  StopConditions stop;
  int max_events = 100;   // cap on events [count], >= 1: reached = chattering, reported
  double max_step = 0.05; // largest integration step [s], > 0 (bounds what one step can hide)
  // Budget of accepted integration steps [count], >= 1: a run that spends it
  // ends with status step_budget instead of running on (a Sys H swing of 2 s
  // takes about 60; 10^6 steps cost about a second).
  int max_steps = 1000000;
  std::vector<TorqueKnot> torques;  // empty = passive swing
};

// The joint torques at time t from the table (zero if it is empty).
JointTorques torques_at(const std::vector<TorqueKnot>& table, double t);

}  // namespace limbmatch
