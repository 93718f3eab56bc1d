// The impact laws of the hybrid swing (docs/model.md "Events: the hybrid
// swing"), as pure functions of the state at the instant of impact: the mass
// matrix M(q), the velocities q' = (theta1', phi') before, and for a foot
// impact the surface's normal mapped to joint space, jn = J_foot(q)^T n.
#pragma once

#include "limbmatch/dynamics/dynamics.hpp"
#include "limbmatch/sim/scenario.hpp"

namespace limbmatch {

// Plastic impact at the knee stop: the leg moves on as one body and the hip
// angular momentum 1^T M q' is conserved, so the common rate is
// omega = 1^T M q' / 1^T M 1 [rad/s].
double knee_lock_rate(const Mat2& mass, const Vec2& qd);

struct FootImpact {
  Vec2 qd = Vec2::Zero();  // (theta1', phi') after the impact [rad/s]
  bool locked = false;     // the knee is locked after the impact
  bool unlocked = false;   // a locked knee was released by the impulse
};

// A foot impact with restitution e in [0, 1] on a surface with normal n.
// Free knee: the impulse P along n gives M dq' = jn P with jn . q'+ = -e jn . q'-.
// Locked knee: with `rule` = rigid the lock holds and the straight leg's
// 1-DoF impact reverses its rate, theta1'+ = -e theta1'-; with `impulse` the
// free impulse is computed and, if it would flex the knee, the stop takes no
// impulse and lets go (otherwise the lock holds as with `rigid`).
FootImpact foot_impact(const Mat2& mass, const Vec2& jn, const Vec2& qd, double restitution,
                       bool locked, KneeImpact rule);

}  // namespace limbmatch
