#include "limbmatch/dynamics/body_dynamics.hpp"

#include <cmath>

namespace limbmatch {

namespace {

// Kinematics of one body's centre of mass: Jacobian J (p' = J q'), the
// velocity-product acceleration J' q', and the rotation row index.
struct BodyKinematics {
  Mat2 jacobian;
  Vec2 bias;
};

struct Frames {
  Vec2 u1, t1, u2, t2;
  explicit Frames(const Vec2& q)
      : u1(along(q[0])), t1(across(q[0])), u2(along(q[1])), t2(across(q[1])) {}
};

BodyKinematics kinematics(const Body& b, double l1, const Frames& fr, const Vec2& qd) {
  BodyKinematics k;
  if (b.link == 0) {
    k.jacobian.col(0) = b.distance * fr.t1;
    k.jacobian.col(1).setZero();
    k.bias = -b.distance * qd[0] * qd[0] * fr.u1;
  } else {
    k.jacobian.col(0) = l1 * fr.t1;
    k.jacobian.col(1) = b.distance * fr.t2;
    k.bias = -l1 * qd[0] * qd[0] * fr.u1 - b.distance * qd[1] * qd[1] * fr.u2;
  }
  return k;
}

Vec2 position(const Body& b, double l1, const Frames& fr) {
  return b.link == 0 ? Vec2(b.distance * fr.u1) : Vec2(l1 * fr.u1 + b.distance * fr.u2);
}

Vec2 solve2(const Mat2& M, const Vec2& r) {
  const double det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
  return {(M(1, 1) * r[0] - M(0, 1) * r[1]) / det, (M(0, 0) * r[1] - M(1, 0) * r[0]) / det};
}

}  // namespace

BodyModel body_model(const Limb& limb, double gravity) {
  BodyModel m;
  m.l1 = limb.thigh.length;
  m.l2 = limb.shank.length;
  m.gravity = gravity;
  const Link* links[2] = {&limb.thigh, &limb.shank};
  for (int i = 0; i < 2; ++i) {
    for (const auto& p : links[i]->masses) m.bodies.push_back({i, p.mass, p.position, 0.0});
    for (const auto& s : links[i]->segments)
      m.bodies.push_back({i, s.mass, s.com, s.inertia_com});
  }
  return m;
}

BodyTerms body_terms(const BodyModel& m, const Vec2& q, const Vec2& qd) {
  const Frames fr(q);
  const Vec2 up(0.0, 1.0);
  BodyTerms T;
  for (const Body& b : m.bodies) {
    const BodyKinematics k = kinematics(b, m.l1, fr, qd);
    T.mass.noalias() += b.mass * k.jacobian.transpose() * k.jacobian;
    T.mass(b.link, b.link) += b.inertia_com;  // rotation row R = e_link
    T.velocity.noalias() += b.mass * k.jacobian.transpose() * k.bias;
    T.gravity.noalias() += b.mass * m.gravity * k.jacobian.transpose() * up;
  }
  return T;
}

Vec2 body_generalized_forces(const JointTorques& tau) {
  // Power tau_hip theta1' + tau_knee (theta1' - phi') = Q . q'.
  return {tau.hip + tau.knee, -tau.knee};
}

Vec2 body_free_accelerations(const BodyModel& m, const Vec2& q, const Vec2& qd,
                             const JointTorques& tau) {
  const BodyTerms T = body_terms(m, q, qd);
  return solve2(T.mass, body_generalized_forces(tau) - T.velocity - T.gravity);
}

double body_locked_acceleration(const BodyModel& m, double theta1, double omega,
                                const JointTorques& tau) {
  const Vec2 one(1.0, 1.0);
  const BodyTerms T = body_terms(m, {theta1, theta1}, {omega, omega});
  // The knee torque is internal to the rigid leg: it drops out of 1^T Q.
  return one.dot(body_generalized_forces(tau) - T.velocity - T.gravity) /
         one.dot(T.mass * one);
}

double body_unlock_knee_acceleration(const BodyModel& m, double theta1, double omega,
                                     const JointTorques& tau) {
  const Vec2 qdd = body_free_accelerations(m, {theta1, theta1}, {omega, omega}, tau);
  return qdd[0] - qdd[1];
}

double body_energy(const BodyModel& m, const Vec2& q, const Vec2& qd) {
  const Frames fr(q);
  double E = 0.0;
  for (const Body& b : m.bodies) {
    const Vec2 v = kinematics(b, m.l1, fr, qd).jacobian * qd;
    const double w = qd[b.link];
    E += 0.5 * b.mass * v.squaredNorm() + 0.5 * b.inertia_com * w * w +
         b.mass * m.gravity * position(b, m.l1, fr).y();
  }
  return E;
}

double body_hip_angular_momentum(const BodyModel& m, const Vec2& q, const Vec2& qd) {
  const Frames fr(q);
  double H = 0.0;
  for (const Body& b : m.bodies) {
    const Vec2 r = position(b, m.l1, fr);
    const Vec2 v = kinematics(b, m.l1, fr, qd).jacobian * qd;
    H += b.mass * (r.x() * v.y() - r.y() * v.x()) + b.inertia_com * qd[b.link];
  }
  return H;
}

JointForces body_joint_forces(const BodyModel& m, const Vec2& q, const Vec2& qd,
                              const Vec2& qdd) {
  const Frames fr(q);
  const Vec2 up(0.0, 1.0);
  JointForces F;
  for (const Body& b : m.bodies) {
    const BodyKinematics k = kinematics(b, m.l1, fr, qd);
    const Vec2 f = b.mass * (k.jacobian * qdd + k.bias + m.gravity * up);
    F.hip += f;
    if (b.link == 1) F.knee += f;
  }
  F.hip_link = {F.hip.dot(fr.u1), F.hip.dot(fr.t1)};
  F.knee_link = {F.knee.dot(fr.u2), F.knee.dot(fr.t2)};
  return F;
}

}  // namespace limbmatch
