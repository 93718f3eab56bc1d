#include "limbmatch/dynamics/body_dynamics.hpp"

#include "limbmatch/dynamics/link_trig.hpp"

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
  explicit Frames(const LinkTrig& t)
      : u1(along1(t)), t1(across1(t)), u2(along2(t)), t2(across2(t)) {}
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
  return body_terms(m, link_trig(q), qd);
}

BodyTerms body_terms(const BodyModel& m, const LinkTrig& t, const Vec2& qd) {
  // Each body's m J^T J, m J^T J'q' and m g J^T y written out: a body's
  // Jacobian columns are r t1 (thigh) or l1 t1 and r t2 (shank), so its terms
  // need only the frames' dot products t1.t2 = cos kappa, t1.u1 = t2.u2 = 0
  // and t2.u1 = -t1.u2 = sin kappa, shared by every body (the right-hand side
  // of every body-path swing; an Eigen 2x2 product per body cost twice this).
  const double ck = t.cos_kappa(), sk = t.sin_kappa();
  const double w1 = qd[0] * qd[0], w2 = qd[1] * qd[1], l1 = m.l1, g = m.gravity;
  double m00 = 0.0, m01 = 0.0, m11 = 0.0, c0 = 0.0, c1 = 0.0, g0 = 0.0, g1 = 0.0;
  for (const Body& b : m.bodies) {
    const double r = b.distance, mr = b.mass * r;
    if (b.link == 0) {
      // J = (r t1, 0), J'q' = -r theta1'^2 u1: no velocity product (t1.u1 = 0).
      m00 += mr * r + b.inertia_com;
      g0 += mr * g * t.s1;
    } else {
      // J = (l1 t1, r t2), J'q' = -l1 theta1'^2 u1 - r phi'^2 u2.
      const double ml1 = b.mass * l1;
      m00 += ml1 * l1;
      m01 += ml1 * r * ck;
      m11 += mr * r + b.inertia_com;
      c0 += ml1 * r * sk * w2;   // l1 t1 . (-r phi'^2 u2)
      c1 -= mr * l1 * sk * w1;   // r t2 . (-l1 theta1'^2 u1)
      g0 += ml1 * g * t.s1;
      g1 += mr * g * t.s2;
    }
  }
  BodyTerms T;
  T.mass << m00, m01, m01, m11;
  T.velocity = {c0, c1};
  T.gravity = {g0, g1};
  return T;
}

Vec2 body_generalized_forces(const JointTorques& tau) {
  // Power tau_hip theta1' + tau_knee (theta1' - phi') = Q . q'.
  return {tau.hip + tau.knee, -tau.knee};
}

Vec2 body_free_accelerations(const BodyModel& m, const Vec2& q, const Vec2& qd,
                             const JointTorques& tau) {
  return body_free_accelerations(m, link_trig(q), qd, tau);
}

Vec2 body_free_accelerations(const BodyModel& m, const LinkTrig& t, const Vec2& qd,
                             const JointTorques& tau) {
  const BodyTerms T = body_terms(m, t, qd);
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
  return body_energy(m, link_trig(q), qd);
}

double body_energy(const BodyModel& m, const LinkTrig& t, const Vec2& qd) {
  const Frames fr(t);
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
  const Frames fr(link_trig(q));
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
  return body_joint_forces(m, link_trig(q), qd, qdd);
}

JointForces body_joint_forces(const BodyModel& m, const LinkTrig& t, const Vec2& qd,
                              const Vec2& qdd) {
  const Frames fr(t);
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
