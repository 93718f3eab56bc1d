#include "limbmatch/sim/impact.hpp"

namespace limbmatch {

namespace {

// M^-1 r of a 2x2 matrix by Cramer's rule (M is symmetric positive definite).
Vec2 solve2(const Mat2& M, const Vec2& r) {
  const double det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
  return {(M(1, 1) * r[0] - M(0, 1) * r[1]) / det, (M(0, 0) * r[1] - M(1, 0) * r[0]) / det};
}

}  // namespace

double knee_lock_rate(const Mat2& mass, const Vec2& qd) {
  const Vec2 one(1.0, 1.0);
  return one.dot(mass * qd) / one.dot(mass * one);
}

FootImpact foot_impact(const Mat2& mass, const Vec2& jn, const Vec2& qd, double restitution,
                       bool locked, KneeImpact rule) {
  const Vec2 minv_jn = solve2(mass, jn);
  const double impulse = -(1.0 + restitution) * jn.dot(qd) / jn.dot(minv_jn);
  const Vec2 qd_free = qd + impulse * minv_jn;
  FootImpact out;
  if (!locked) {
    out.qd = qd_free;
  } else if (rule == KneeImpact::impulse && qd_free[0] - qd_free[1] > 0.0) {
    out.qd = qd_free;
    out.unlocked = true;
  } else {
    const double omega = -restitution * qd[0];
    out.qd = {omega, omega};
    out.locked = true;
  }
  return out;
}

}  // namespace limbmatch
