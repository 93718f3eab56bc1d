// The swing leg's equations of motion on the coefficient path (docs/model.md):
// everything here is computed from the coefficients a..s, plus l1 and l2
// where geometry needs them, never from the limb's bodies.
//
// Generalised coordinates q = (theta1, phi): absolute angles of thigh and
// shank from the downward vertical, counter-clockwise positive. Knee flexion
// kappa = theta1 - phi >= 0.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "limbmatch/model/coefficients.hpp"

namespace limbmatch {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

// What the coefficient-path dynamics needs: the coefficients, the two link
// lengths (foot position, knee force; kinematically equivalent limbs share
// them since b = d l1 and h = l1 + l2) and gravity.
struct SwingModel {
  Coefficients coeffs;
  double l1 = 0.0;       // thigh length [m], > 0
  double l2 = 0.0;       // shank length [m], > 0
  double gravity = 9.81; // [m/s^2], >= 0 (simulated: the scenario's, simulate() checks)
};

SwingModel swing_model(const Limb& limb, double gravity = 9.81);

// Joint torques of the (optional) actuated model: hip torque on the thigh,
// positive in the flexion (+theta1) direction; knee torque between thigh and
// shank, positive in the flexion (+kappa) direction.
struct JointTorques {
  double hip = 0.0;   // [N m]
  double knee = 0.0;  // [N m]
};

// Unit vectors along a link, away from its proximal joint, and normal to it.
inline Vec2 along(double theta) { return {std::sin(theta), -std::cos(theta)}; }
inline Vec2 across(double theta) { return {std::cos(theta), std::sin(theta)}; }

// M(q) of  M q'' + C(q, q') + G(q) = Q.
Mat2 mass_matrix(const Coefficients& c, double knee_flexion);
// C(q, q') = (b sin(kappa) phi'^2, -b sin(kappa) theta1'^2).
Vec2 velocity_terms(const Coefficients& c, double knee_flexion, const Vec2& qd);
// G(q) = g (e sin theta1, d sin phi).
Vec2 gravity_terms(const Coefficients& c, const Vec2& q, double gravity);
// Q = generalised forces of the joint torques on (theta1, phi).
Vec2 generalized_forces(const JointTorques& tau);

// q'' with the knee free.
Vec2 free_accelerations(const SwingModel& m, const Vec2& q, const Vec2& qd,
                        const JointTorques& tau = {});

// theta1'' with the knee locked straight (phi = theta1):
// (f + a + 2b) theta1'' + g (e + d) sin theta1 = tau_hip.
double locked_acceleration(const SwingModel& m, double theta1, const JointTorques& tau = {});

// kappa'' the free equations would give at full extension (kappa = kappa' = 0)
// with the leg swinging at rate omega: positive means the stop cannot hold the
// knee and it flexes (the complementarity rule for unlocking).
double unlock_knee_acceleration(const SwingModel& m, double theta1, double omega,
                                const JointTorques& tau = {});

// Total mechanical energy E = T + V (V = 0 with the hip level, links hanging).
double energy(const SwingModel& m, const Vec2& q, const Vec2& qd);
double kinetic_energy(const Coefficients& c, const Vec2& q, const Vec2& qd);

// Angular momentum of the whole leg about the hip, (f + b c) theta1' + (a + b c) phi'.
double hip_angular_momentum(const Coefficients& c, const Vec2& q, const Vec2& qd);

// Foot (distal end of the shank) position and velocity Jacobian d p / d q.
Vec2 foot_position(const SwingModel& m, const Vec2& q);
Mat2 foot_jacobian(const SwingModel& m, const Vec2& q);

// Joint reaction forces: the hip's force on the thigh and the thigh's force on
// the shank, from Newton's law on the whole leg and on the shank, given the
// accelerations qdd of the motion (free or locked).
struct JointForces {
  Vec2 hip = Vec2::Zero();   // world frame (x forward, y up) [N]
  Vec2 knee = Vec2::Zero();  // world frame [N]
  // The same in link frames: radial along the link (away from its proximal
  // joint) and tangential (across it): hip force in the thigh frame, knee force
  // in the shank frame.
  Vec2 hip_link = Vec2::Zero();   // (radial, tangential) [N]
  Vec2 knee_link = Vec2::Zero();  // (radial, tangential) [N]
};

JointForces joint_forces(const SwingModel& m, const Vec2& q, const Vec2& qd, const Vec2& qdd);

}  // namespace limbmatch
