// The swing leg's equations of motion on the body path: assembled from every
// point mass and segment of the limb itself, never from the coefficients.
// Verification simulates designs on this path so that "equal coefficients give
// equal motion" is checked rather than assumed; it must agree with the
// coefficient path of dynamics.hpp to round-off on any limb.
//
// Same coordinates as dynamics.hpp: q = (theta1, phi), absolute angles from
// the downward vertical, counter-clockwise positive.
#pragma once

#include <vector>

#include "limbmatch/dynamics/dynamics.hpp"
#include "limbmatch/dynamics/link_trig.hpp"
#include "limbmatch/model/limb.hpp"

namespace limbmatch {

// One rigid body of the leg as the planar dynamics sees it.
struct Body {
  int link = 0;              // 0 = thigh (hangs from the hip), 1 = shank (from the knee)
  double mass = 0.0;         // [kg], >= 0
  double distance = 0.0;     // centre of mass from the link's proximal joint [m], >= 0
  double inertia_com = 0.0;  // about its own centre of mass [kg m^2], >= 0 (0 for a point)
};

// One body's constant factors in the sums of body_terms (derived from its
// Body by body_model()).
struct BodyProducts {
  int link = 0;
  double mass_matrix = 0.0;  // m r^2 + I_c (thigh) or m l1^2 (shank) on theta1's row [kg m^2]
  double coupling = 0.0;     // shank: m l1 r, the factor of cos kappa [kg m^2]
  double shank_row = 0.0;    // shank: m r^2 + I_c on phi's row [kg m^2]
  double moment1 = 0.0;      // m r (thigh) or m l1 (shank): the factor of g sin theta1 [kg m]
  double moment2 = 0.0;      // shank: m r, the factor of g sin phi [kg m]
  double coupling_t = 0.0;   // shank: m r l1 (the velocity term's other order) [kg m^2]
};

// The limb as a list of bodies (built once; evaluating it never allocates).
// `products` and the two constant mass-matrix entries are derived from
// `bodies` by body_model(): build the model again after changing a body.
struct BodyModel {
  std::vector<Body> bodies;
  double l1 = 0.0;        // thigh length [m], > 0
  double l2 = 0.0;        // shank length [m], > 0
  double gravity = 9.81;  // [m/s^2], >= 0 (simulated: the scenario's, simulate() checks)
  std::vector<BodyProducts> products;  // one per body, in the same order
  double m00 = 0.0, m11 = 0.0;         // sums of the mass_matrix and shank_row products
};

BodyModel body_model(const Limb& limb, double gravity = 9.81);

// M(q), C(q, q') and G(q) of  M q'' + C + G = Q, each summed over the bodies:
// M = sum m J^T J + sum I_c R^T R (J the body's centre-of-mass Jacobian, R its
// rotation row), C = sum m J^T (J' q'), G = sum m g J^T y.
struct BodyTerms {
  Mat2 mass = Mat2::Zero();      // [kg m^2]
  Vec2 velocity = Vec2::Zero();  // [N m]
  Vec2 gravity = Vec2::Zero();   // [N m]
};

BodyTerms body_terms(const BodyModel& m, const Vec2& q, const Vec2& qd);

// Generalised forces of the joint torques, from their power
// tau_hip theta1' + tau_knee (theta1' - phi').
Vec2 body_generalized_forces(const JointTorques& tau);

// q'' with the knee free.
Vec2 body_free_accelerations(const BodyModel& m, const Vec2& q, const Vec2& qd,
                             const JointTorques& tau = {});

// theta1'' with the knee locked straight (q = (theta, theta)): the free
// equations projected on the one remaining direction (1, 1).
double body_locked_acceleration(const BodyModel& m, double theta1, double omega,
                                const JointTorques& tau = {});

// kappa'' of the free equations at full extension (kappa = kappa' = 0):
// positive means the stop cannot hold the knee.
double body_unlock_knee_acceleration(const BodyModel& m, double theta1, double omega,
                                     const JointTorques& tau = {});

// Sum over the bodies of 1/2 m v^2 + 1/2 I_c w^2 + m g y [J].
double body_energy(const BodyModel& m, const Vec2& q, const Vec2& qd);
// Sum over the bodies of m (r x v) + I_c w about the hip [kg m^2/s].
double body_hip_angular_momentum(const BodyModel& m, const Vec2& q, const Vec2& qd);

// Newton on each body set: the hip's force on the thigh is the whole leg's
// sum m (a + g y), the thigh's force on the shank the shank's.
JointForces body_joint_forces(const BodyModel& m, const Vec2& q, const Vec2& qd, const Vec2& qdd);

// The same at a state whose LinkTrig is known (link_trig.hpp).
BodyTerms body_terms(const BodyModel& m, const LinkTrig& t, const Vec2& qd);
Vec2 body_free_accelerations(const BodyModel& m, const LinkTrig& t, const Vec2& qd,
                             const JointTorques& tau = {});
double body_energy(const BodyModel& m, const LinkTrig& t, const Vec2& qd);
JointForces body_joint_forces(const BodyModel& m, const LinkTrig& t, const Vec2& qd,
                              const Vec2& qdd);

}  // namespace limbmatch
