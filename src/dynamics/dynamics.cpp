#include "limbmatch/dynamics/dynamics.hpp"

#include "limbmatch/dynamics/link_trig.hpp"
#include "link_trig_inline.hpp"

#include <cmath>

namespace limbmatch {

SwingModel swing_model(const Limb& limb, double gravity) {
  return {coefficients(limb), limb.thigh.length, limb.shank.length, gravity};
}

Mat2 mass_matrix(const Coefficients& c, double knee_flexion) {
  const double bc = c.b * std::cos(knee_flexion);
  Mat2 M;
  M << c.f, bc, bc, c.a;
  return M;
}

Vec2 velocity_terms(const Coefficients& c, double knee_flexion, const Vec2& qd) {
  const double bs = c.b * std::sin(knee_flexion);
  return {bs * qd[1] * qd[1], -bs * qd[0] * qd[0]};
}

Vec2 gravity_terms(const Coefficients& c, const Vec2& q, double gravity) {
  return {gravity * c.e * std::sin(q[0]), gravity * c.d * std::sin(q[1])};
}

Vec2 generalized_forces(const JointTorques& tau) { return {tau.hip + tau.knee, -tau.knee}; }

namespace {

// The free accelerations at known link trigonometry, inlined into both
// overloads (the right-hand side: no call and no memory trip of its own).
[[gnu::always_inline]] inline Vec2 free_acc(const SwingModel& m, const LinkTrig& t, const Vec2& qd,
                                            const JointTorques& tau) {
  const Coefficients& c = m.coeffs;
  // The knee's sine and cosine from the two links' (this is the
  // integrator's right-hand side; the trigonometry is most of its cost).
  const double sn = t.sin_kappa(), cs = t.cos_kappa();
  // Right-hand side Q - C - G, then the 2x2 solve by Cramer's rule (det > 0
  // for every physical leg: f a - b^2 c^2 >= f a - b^2 > 0 by Cauchy-Schwarz).
  const double r1 = tau.hip + tau.knee - c.b * sn * qd[1] * qd[1] - m.gravity * c.e * t.s1;
  const double r2 = -tau.knee + c.b * sn * qd[0] * qd[0] - m.gravity * c.d * t.s2;
  const double bc = c.b * cs;
  const double det = c.f * c.a - bc * bc;
  return {(c.a * r1 - bc * r2) / det, (c.f * r2 - bc * r1) / det};
}

}  // namespace

Vec2 free_accelerations(const SwingModel& m, const Vec2& q, const Vec2& qd,
                        const JointTorques& tau) {
  return free_acc(m, detail::link_trig_inline(q), qd, tau);
}

Vec2 free_accelerations(const SwingModel& m, const LinkTrig& t, const Vec2& qd,
                        const JointTorques& tau) {
  return free_acc(m, t, qd, tau);
}

double locked_acceleration(const SwingModel& m, double theta1, const JointTorques& tau) {
  const Coefficients& c = m.coeffs;
  return (tau.hip - m.gravity * (c.e + c.d) * std::sin(theta1)) / (c.f + c.a + 2.0 * c.b);
}

double unlock_knee_acceleration(const SwingModel& m, double theta1, double omega,
                                const JointTorques& tau) {
  const Vec2 qdd = free_accelerations(m, {theta1, theta1}, {omega, omega}, tau);
  return qdd[0] - qdd[1];
}

double kinetic_energy(const Coefficients& c, const Vec2& q, const Vec2& qd) {
  const double bc = c.b * std::cos(q[0] - q[1]);
  return 0.5 * c.f * qd[0] * qd[0] + bc * qd[0] * qd[1] + 0.5 * c.a * qd[1] * qd[1];
}

double energy(const SwingModel& m, const Vec2& q, const Vec2& qd) {
  return energy(m, link_trig(q), qd);
}

double energy(const SwingModel& m, const LinkTrig& t, const Vec2& qd) {
  const Coefficients& c = m.coeffs;
  const double bc = c.b * t.cos_kappa();
  return 0.5 * c.f * qd[0] * qd[0] + bc * qd[0] * qd[1] + 0.5 * c.a * qd[1] * qd[1] -
         m.gravity * (c.e * t.c1 + c.d * t.c2);
}

double hip_angular_momentum(const Coefficients& c, const Vec2& q, const Vec2& qd) {
  const double bc = c.b * std::cos(q[0] - q[1]);
  return (c.f + bc) * qd[0] + (c.a + bc) * qd[1];
}

Vec2 foot_position(const SwingModel& m, const Vec2& q) {
  return m.l1 * along(q[0]) + m.l2 * along(q[1]);
}

Vec2 foot_position(const SwingModel& m, const LinkTrig& t) {
  // l1 along1 + l2 along2 in scalars (see joint_forces).
  return {m.l1 * t.s1 + m.l2 * t.s2, m.l1 * -t.c1 + m.l2 * -t.c2};
}

Mat2 foot_jacobian(const SwingModel& m, const Vec2& q) {
  Mat2 J;
  J.col(0) = m.l1 * across(q[0]);
  J.col(1) = m.l2 * across(q[1]);
  return J;
}

JointForces joint_forces(const SwingModel& m, const Vec2& q, const Vec2& qd, const Vec2& qdd) {
  return joint_forces(m, link_trig(q), qd, qdd);
}

JointForces joint_forces(const SwingModel& m, const LinkTrig& t, const Vec2& qd, const Vec2& qdd) {
  const Coefficients& c = m.coeffs;
  // Second derivative of a link's unit vector: u'' = theta'' t - theta'^2 u,
  // with u1 = (s1, -c1), t1 = (c1, s1) and the same for the shank. Written
  // in scalars, the same operations in the same order as the 2-vector
  // expressions: those built their vectors from the LinkTrig's separate
  // numbers in halves and read them back whole (a store-forwarding stall
  // that was most of a sample's force time).
  const double w1 = qd[0] * qd[0], w2 = qd[1] * qd[1];
  const double a1x = qdd[0] * t.c1 - w1 * t.s1, a1y = qdd[0] * t.s1 - w1 * -t.c1;
  const double a2x = qdd[1] * t.c2 - w2 * t.s2, a2y = qdd[1] * t.s2 - w2 * -t.c2;
  // The weight terms c g up, up = (0, 1); the x parts keep their `+ c g 0`
  // of the vector form (it turns a -0 into +0: the same bits as before).
  const double kg = c.k * m.gravity, sg = c.s * m.gravity, sl1 = c.s * m.l1;
  const double hx = (c.e * a1x + c.d * a2x) + kg * 0.0, hy = (c.e * a1y + c.d * a2y) + kg;
  const double kx = (sl1 * a1x + c.d * a2x) + sg * 0.0, ky = (sl1 * a1y + c.d * a2y) + sg;
  JointForces F;
  F.hip = {hx, hy};
  F.knee = {kx, ky};
  F.hip_link = {hx * t.s1 + hy * -t.c1, hx * t.c1 + hy * t.s1};
  F.knee_link = {kx * t.s2 + ky * -t.c2, kx * t.c2 + ky * t.s2};
  return F;
}

}  // namespace limbmatch
