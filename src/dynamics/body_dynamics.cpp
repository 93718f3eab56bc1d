#include "limbmatch/dynamics/body_dynamics.hpp"

#include "limbmatch/dynamics/link_trig.hpp"
#include "link_trig_inline.hpp"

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
  // Each body's products in the order body_terms once formed them per call
  // ((m r) r + I, (m l1) r, ...): the sums below and in body_terms have the
  // same bits as when every evaluation multiplied them out.
  const double l1 = m.l1;
  for (const Body& b : m.bodies) {
    const double r = b.distance, mr = b.mass * r;
    BodyProducts p;
    p.link = b.link;
    if (b.link == 0) {
      p.mass_matrix = mr * r + b.inertia_com;
      p.moment1 = mr;
    } else {
      const double ml1 = b.mass * l1;
      p.mass_matrix = ml1 * l1;
      p.coupling = ml1 * r;
      p.shank_row = mr * r + b.inertia_com;
      p.moment1 = ml1;
      p.moment2 = mr;
      p.coupling_t = mr * l1;
    }
    m.m00 += p.mass_matrix;
    m.m11 += p.shank_row;
    m.products.push_back(p);
  }
  return m;
}

BodyTerms body_terms(const BodyModel& m, const Vec2& q, const Vec2& qd) {
  return body_terms(m, link_trig(q), qd);
}

namespace {

// body_terms itself, inlined into the free accelerations (the right-hand
// side) so that its sums need no call and no trip through memory.
[[gnu::always_inline]] inline BodyTerms terms(const BodyModel& m, const LinkTrig& t,
                                              const Vec2& qd) {
  // Each body's m J^T J, m J^T J'q' and m g J^T y written out: a body's
  // Jacobian columns are r t1 (thigh) or l1 t1 and r t2 (shank), so its terms
  // need only the frames' dot products t1.t2 = cos kappa, t1.u1 = t2.u2 = 0
  // and t2.u1 = -t1.u2 = sin kappa, shared by every body (the right-hand side
  // of every body-path swing; an Eigen 2x2 product per body cost twice this).
  // The state-free parts (m r^2 + I, m l1 r, ...) are the body's products,
  // formed once by body_model().
  const double ck = t.cos_kappa(), sk = t.sin_kappa();
  const double w1 = qd[0] * qd[0], w2 = qd[1] * qd[1], g = m.gravity;
  double m01 = 0.0, c0 = 0.0, c1 = 0.0, g0 = 0.0, g1 = 0.0;
  for (const BodyProducts& p : m.products) {
    if (p.link == 0) {
      // J = (r t1, 0), J'q' = -r theta1'^2 u1: no velocity product (t1.u1 = 0).
      g0 += p.moment1 * g * t.s1;
    } else {
      // J = (l1 t1, r t2), J'q' = -l1 theta1'^2 u1 - r phi'^2 u2.
      m01 += p.coupling * ck;
      c0 += p.coupling * sk * w2;    // l1 t1 . (-r phi'^2 u2)
      c1 -= p.coupling_t * sk * w1;  // r t2 . (-l1 theta1'^2 u1)
      g0 += p.moment1 * g * t.s1;
      g1 += p.moment2 * g * t.s2;
    }
  }
  BodyTerms T;
  T.mass << m.m00, m01, m01, m.m11;
  T.velocity = {c0, c1};
  T.gravity = {g0, g1};
  return T;
}

}  // namespace

BodyTerms body_terms(const BodyModel& m, const LinkTrig& t, const Vec2& qd) {
  return terms(m, t, qd);
}

Vec2 body_generalized_forces(const JointTorques& tau) {
  // Power tau_hip theta1' + tau_knee (theta1' - phi') = Q . q'.
  return {tau.hip + tau.knee, -tau.knee};
}

namespace {

[[gnu::always_inline]] inline Vec2 free_acc(const BodyModel& m, const LinkTrig& t, const Vec2& qd,
                                            const JointTorques& tau) {
  const BodyTerms T = terms(m, t, qd);
  // body_generalized_forces(tau), written here so that it is no call.
  const Vec2 Q(tau.hip + tau.knee, -tau.knee);
  return solve2(T.mass, Q - T.velocity - T.gravity);
}

}  // namespace

Vec2 body_free_accelerations(const BodyModel& m, const Vec2& q, const Vec2& qd,
                             const JointTorques& tau) {
  return free_acc(m, detail::link_trig_inline(q), qd, tau);
}

Vec2 body_free_accelerations(const BodyModel& m, const LinkTrig& t, const Vec2& qd,
                             const JointTorques& tau) {
  return free_acc(m, t, qd, tau);
}

double body_locked_acceleration(const BodyModel& m, double theta1, double omega,
                                const JointTorques& tau) {
  // The free equations at q = (theta, theta) projected on 1 = (1, 1):
  // 1^T (Q - C - G) / 1^T M 1, with body_terms' sums of a straight leg. Its
  // velocity terms vanish (sin kappa = s c - c s is exactly zero) and so
  // drop out, whatever omega is; the rest are body_terms' own products.
  static_cast<void>(omega);
  const LinkTrig t = detail::link_trig_inline({theta1, theta1});
  const double ck = t.cos_kappa(), g = m.gravity;
  double m01 = 0.0, g0 = 0.0, g1 = 0.0;
  for (const BodyProducts& p : m.products) {
    g0 += p.moment1 * g * t.s1;
    if (p.link != 0) {
      m01 += p.coupling * ck;
      g1 += p.moment2 * g * t.s2;
    }
  }
  // The knee torque is internal to the rigid leg: it drops out of 1^T Q.
  const Vec2 Q = body_generalized_forces(tau);
  return ((Q[0] - g0) + (Q[1] - g1)) / ((m.m00 + m01) + (m01 + m.m11));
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
