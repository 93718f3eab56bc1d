// Sines and cosines of the two link angles of one state, computed together
// once and shared by everything evaluated at that state (the right-hand side,
// a sample's forces, energy and foot, a surface guard). The trigonometry was
// most of the swing's cost: one vectorised sine-cosine of both angles costs
// about half of two scalar ones.
#pragma once

#include "limbmatch/dynamics/dynamics.hpp"

namespace limbmatch {

struct LinkTrig {
  double s1 = 0.0, c1 = 1.0;  // sin, cos of theta1 (thigh)
  double s2 = 0.0, c2 = 1.0;  // sin, cos of phi (shank)
  // Not an aggregate: a braced angle pair {theta1, phi} stays a Vec2 in the
  // overloads below.
  LinkTrig() = default;
  LinkTrig(double sin1, double cos1, double sin2, double cos2)
      : s1(sin1), c1(cos1), s2(sin2), c2(cos2) {}
  // Of the knee flexion kappa = theta1 - phi, by the angle-difference identities.
  double sin_kappa() const { return s1 * c2 - c1 * s2; }
  double cos_kappa() const { return c1 * c2 + s1 * s2; }
};

// Both pairs in one SLEEF call (Sleef_sincosd2_u10: at most 1.0 ULP, the
// same bound as glibc's sin and cos; the same bits on every thread).
LinkTrig link_trig(const Vec2& q);

// The link frames of dynamics.hpp from a LinkTrig: along(theta), across(theta).
inline Vec2 along1(const LinkTrig& t) { return {t.s1, -t.c1}; }
inline Vec2 across1(const LinkTrig& t) { return {t.c1, t.s1}; }
inline Vec2 along2(const LinkTrig& t) { return {t.s2, -t.c2}; }
inline Vec2 across2(const LinkTrig& t) { return {t.c2, t.s2}; }

// The functions of dynamics.hpp at a state whose LinkTrig is known.
Vec2 free_accelerations(const SwingModel& m, const LinkTrig& t, const Vec2& qd,
                        const JointTorques& tau = {});
double energy(const SwingModel& m, const LinkTrig& t, const Vec2& qd);
Vec2 foot_position(const SwingModel& m, const LinkTrig& t);
JointForces joint_forces(const SwingModel& m, const LinkTrig& t, const Vec2& qd, const Vec2& qdd);

}  // namespace limbmatch
