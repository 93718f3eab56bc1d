// The two dynamics paths behind one set of calls, and the integrated
// right-hand side (internal to the simulation layer).
#pragma once

#include <array>

#include "limbmatch/dynamics/link_trig.hpp"
#include "limbmatch/sim/simulate.hpp"

namespace limbmatch::detail {

// (theta1, phi, theta1', phi'). With the knee locked the same four numbers are
// integrated with phi = theta1 kept exactly (both rows get the same derivative).
using State = std::array<double, 4>;

inline Vec2 q_of(const State& x) { return {x[0], x[1]}; }
inline Vec2 qd_of(const State& x) { return {x[2], x[3]}; }
inline SwingState swing_state(const State& x) { return {x[0], x[1], x[2], x[3]}; }

// The scenario's joint torques at t; a passive swing (no table, the usual
// case) makes no call: this runs at every evaluation and sample.
inline JointTorques torques_of(const Scenario& sc, double t) {
  return sc.torques.empty() ? JointTorques{} : torques_at(sc.torques, t);
}

inline Vec2 free_acc(const SwingSystem& s, const Vec2& q, const Vec2& qd, const JointTorques& tau) {
  return s.path == DynamicsPath::coefficients
             ? free_accelerations(s.coefficient_model, q, qd, tau)
             : body_free_accelerations(s.body_model, q, qd, tau);
}

// The same at a state whose link sines and cosines are known.
inline Vec2 free_acc(const SwingSystem& s, const LinkTrig& t, const Vec2& qd,
                     const JointTorques& tau) {
  return s.path == DynamicsPath::coefficients
             ? free_accelerations(s.coefficient_model, t, qd, tau)
             : body_free_accelerations(s.body_model, t, qd, tau);
}

inline double locked_acc(const SwingSystem& s, double theta, double omega,
                         const JointTorques& tau) {
  return s.path == DynamicsPath::coefficients
             ? locked_acceleration(s.coefficient_model, theta, tau)
             : body_locked_acceleration(s.body_model, theta, omega, tau);
}

inline double unlock_acc(const SwingSystem& s, double theta, double omega,
                         const JointTorques& tau) {
  return s.path == DynamicsPath::coefficients
             ? unlock_knee_acceleration(s.coefficient_model, theta, omega, tau)
             : body_unlock_knee_acceleration(s.body_model, theta, omega, tau);
}

inline Mat2 mass_of(const SwingSystem& s, const Vec2& q) {
  return s.path == DynamicsPath::coefficients
             ? mass_matrix(s.coefficient_model.coeffs, q[0] - q[1])
             : body_terms(s.body_model, q, Vec2::Zero()).mass;
}

inline double energy_of(const SwingSystem& s, const Vec2& q, const Vec2& qd) {
  return s.path == DynamicsPath::coefficients ? energy(s.coefficient_model, q, qd)
                                              : body_energy(s.body_model, q, qd);
}

inline double energy_of(const SwingSystem& s, const LinkTrig& t, const Vec2& qd) {
  return s.path == DynamicsPath::coefficients ? energy(s.coefficient_model, t, qd)
                                              : body_energy(s.body_model, t, qd);
}

inline JointForces forces_of(const SwingSystem& s, const LinkTrig& t, const Vec2& qd,
                             const Vec2& qdd) {
  return s.path == DynamicsPath::coefficients ? joint_forces(s.coefficient_model, t, qd, qdd)
                                              : body_joint_forces(s.body_model, t, qd, qdd);
}

inline JointForces forces_of(const SwingSystem& s, const Vec2& q, const Vec2& qd,
                             const Vec2& qdd) {
  return s.path == DynamicsPath::coefficients ? joint_forces(s.coefficient_model, q, qd, qdd)
                                              : body_joint_forces(s.body_model, q, qd, qdd);
}

// The integrated right-hand side. Copied by value into the steppers; counts
// through a pointer. Inlined into every stage of the stepper, so that the
// stage sums are scheduled around the dynamics' call and the state stays in
// registers (a fifth of a body-path swing's time when it was a call).
struct Rhs {
  const SwingSystem* sys;
  const Scenario* sc;
  bool locked;
  long* evaluations;

  [[gnu::always_inline]] void operator()(const State& x, State& dx, double t) const {
    ++*evaluations;
    const JointTorques tau = torques_of(*sc, t);
    dx[0] = x[2];
    dx[1] = x[3];
    if (locked) {
      const double a = locked_acc(*sys, x[0], x[2], tau);
      dx[2] = a;
      dx[3] = a;
    } else {
      const Vec2 a = free_acc(*sys, q_of(x), qd_of(x), tau);
      dx[2] = a[0];
      dx[3] = a[1];
    }
  }
};

}  // namespace limbmatch::detail
