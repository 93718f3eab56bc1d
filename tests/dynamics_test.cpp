#include "limbmatch/dynamics/dynamics.hpp"
#include "limbmatch/dynamics/link_trig.hpp"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace limbmatch {
namespace {

struct State {
  Vec2 q, qd;
};

State random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-1.5, 1.5), rate(-4.0, 4.0);
  return {{angle(rng), angle(rng)}, {rate(rng), rate(rng)}};
}

std::vector<Limb> test_limbs() {
  return {test::sys_h(), test::dantchev_table1(),
          test::kinematic_twin(coefficients(test::sys_h()), 0.6, 0.5, 0.3, 0.5, 0.2, 0.45)};
}

// Body-level kinematics, independent of the coefficients: every point mass's
// position and velocity, and each segment's centre and angular rate.
struct Body {
  double mass, inertia_com;
  Vec2 r, v;
  double omega;
};

std::vector<Body> bodies(const Limb& limb, const Vec2& q, const Vec2& qd, bool shank_only = false) {
  std::vector<Body> out;
  auto add_link = [&](const Link& link, Vec2 base, Vec2 base_v, double th, double w) {
    for (const auto& p : link.masses)
      out.push_back({p.mass, 0.0, base + p.position * along(th),
                     base_v + p.position * w * across(th), w});
    for (const auto& s : link.segments)
      out.push_back({s.mass, s.inertia_com, base + s.com * along(th),
                     base_v + s.com * w * across(th), w});
  };
  const double l1 = limb.thigh.length;
  if (!shank_only) add_link(limb.thigh, Vec2::Zero(), Vec2::Zero(), q[0], qd[0]);
  add_link(limb.shank, l1 * along(q[0]), l1 * qd[0] * across(q[0]), q[1], qd[1]);
  return out;
}

double body_energy(const Limb& limb, const Vec2& q, const Vec2& qd, double g) {
  double E = 0.0;
  for (const auto& b : bodies(limb, q, qd))
    E += 0.5 * b.mass * b.v.squaredNorm() + 0.5 * b.inertia_com * b.omega * b.omega +
         b.mass * g * b.r.y();
  return E;
}

Vec2 body_momentum(const Limb& limb, const Vec2& q, const Vec2& qd, bool shank_only) {
  Vec2 P = Vec2::Zero();
  for (const auto& b : bodies(limb, q, qd, shank_only)) P += b.mass * b.v;
  return P;
}

// The one sine-cosine of both angles (SLEEF) against the C library's, angle
// by angle, and the knee's by the difference identities against sin and cos
// of theta1 - phi: a few units in the last place, over swings far beyond
// the physical range (the argument reduction must hold too).
TEST(Dynamics, LinkTrigIsTheSineAndCosineOfEachAngle) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-40.0, 40.0);
  double worst = 0.0, worst_knee = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const Vec2 q(angle(rng), angle(rng));
    const LinkTrig t = link_trig(q);
    for (const double d : {t.s1 - std::sin(q[0]), t.c1 - std::cos(q[0]), t.s2 - std::sin(q[1]),
                           t.c2 - std::cos(q[1])})
      worst = std::max(worst, std::abs(d));
    // cos and sin of a difference lose up to ~|q| ulp of q's rounding in q[0] - q[1].
    const double k = q[0] - q[1];
    worst_knee = std::max({worst_knee, std::abs(t.sin_kappa() - std::sin(k)),
                           std::abs(t.cos_kappa() - std::cos(k))});
  }
  EXPECT_LE(worst, 2.3e-16);  // 1 ulp of a value below 1, each side
  EXPECT_LE(worst_knee, 1e-14);
  // The frames are those of along() and across().
  const Vec2 q(0.4, -1.1);
  const LinkTrig t = link_trig(q);
  EXPECT_NEAR((along1(t) - along(q[0])).norm(), 0.0, 1e-15);
  EXPECT_NEAR((across2(t) - across(q[1])).norm(), 0.0, 1e-15);
}

TEST(Dynamics, EnergyAndMomentumMatchTheBodies) {
  std::mt19937 rng(7);
  for (const Limb& limb : test_limbs()) {
    const SwingModel m = swing_model(limb, 9.81);
    for (int i = 0; i < 50; ++i) {
      const State s = random_state(rng);
      EXPECT_NEAR(energy(m, s.q, s.qd), body_energy(limb, s.q, s.qd, 9.81), 1e-12);
      double H = 0.0;  // angular momentum about the hip: r x m v + I_c omega
      for (const auto& b : bodies(limb, s.q, s.qd))
        H += b.mass * (b.r.x() * b.v.y() - b.r.y() * b.v.x()) + b.inertia_com * b.omega;
      EXPECT_NEAR(hip_angular_momentum(m.coeffs, s.q, s.qd), H, 1e-12);
    }
  }
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  for (const Limb& limb : test_limbs()) {
    const Coefficients c = coefficients(limb);
    for (double kappa = -3.1; kappa < 3.2; kappa += 0.1) {
      const Mat2 M = mass_matrix(c, kappa);
      EXPECT_EQ(M(0, 1), M(1, 0));
      EXPECT_GT(M(0, 0), 0.0);
      EXPECT_GT(M.determinant(), 0.0);
    }
  }
}

// The equations of motion satisfy Euler-Lagrange for L = T - V built from the
// energy functions: d/dt dL/dqd - dL/dq = Q, with the time derivative taken
// along the motion (q' = qd, qd' = the computed accelerations) by nested
// central differences, Richardson-extrapolated from steps h and h/2
// (h = 2e-3): truncation ~h^4 ~1e-10, round-off ~eps |L| / h^2 ~1e-8, against
// terms of order g e ~ 40 N m. A wrong term would leave a residual of O(1).
TEST(Dynamics, EulerLagrangeResidualVanishes) {
  std::mt19937 rng(11);
  for (const Limb& limb : test_limbs()) {
    const SwingModel m = swing_model(limb, 9.81);
    auto lagrangian = [&](const Vec2& q, const Vec2& qd) {
      const double T = kinetic_energy(m.coeffs, q, qd);
      return T - (energy(m, q, qd) - T);
    };
    auto residual = [&](const State& s, const Vec2& qdd, double h) {
      auto dL_dqd = [&](const Vec2& q, const Vec2& qd) {
        Vec2 g;
        for (int j = 0; j < 2; ++j) {
          Vec2 e = Vec2::Zero();
          e[j] = h;
          g[j] = (lagrangian(q, qd + e) - lagrangian(q, qd - e)) / (2 * h);
        }
        return g;
      };
      const Vec2 ddt = (dL_dqd(s.q + h * s.qd, s.qd + h * qdd) -
                        dL_dqd(s.q - h * s.qd, s.qd - h * qdd)) / (2 * h);
      Vec2 dL_dq;
      for (int j = 0; j < 2; ++j) {
        Vec2 e = Vec2::Zero();
        e[j] = h;
        dL_dq[j] = (lagrangian(s.q + e, s.qd) - lagrangian(s.q - e, s.qd)) / (2 * h);
      }
      return Vec2(ddt - dL_dq);
    };
    for (int i = 0; i < 50; ++i) {
      const State s = random_state(rng);
      const JointTorques tau{std::uniform_real_distribution<double>(-20, 20)(rng),
                             std::uniform_real_distribution<double>(-10, 10)(rng)};
      const Vec2 qdd = free_accelerations(m, s.q, s.qd, tau);
      const double h = 2e-3;
      const Vec2 r = (4.0 * residual(s, qdd, h / 2) - residual(s, qdd, h)) / 3.0 -
                     generalized_forces(tau);
      EXPECT_LT(r.norm(), 1e-6) << "state " << i << " residual " << r.transpose();
    }
  }
}

// Generalised forces by virtual work: the hip torque does work on theta1, the
// knee torque on kappa = theta1 - phi.
TEST(Dynamics, TorquesDoVirtualWorkOnHipAndKneeAngles) {
  const JointTorques tau{3.0, 2.0};
  const Vec2 Q = generalized_forces(tau);
  const Vec2 dq(0.3, -0.2);
  EXPECT_DOUBLE_EQ(Q.dot(dq), tau.hip * dq[0] + tau.knee * (dq[0] - dq[1]));
}

// The locked knee as a constrained free system: [M A^T; A 0] with A = (1, -1)
// (kappa'' = 0) gives the same theta1'' as the 1-DoF equation.
TEST(Dynamics, LockedEquationIsTheConstrainedFreeSystem) {
  std::mt19937 rng(3);
  for (const Limb& limb : test_limbs()) {
    const SwingModel m = swing_model(limb, 9.81);
    for (int i = 0; i < 20; ++i) {
      const double th = std::uniform_real_distribution<double>(-1.2, 1.2)(rng);
      const double w = std::uniform_real_distribution<double>(-3, 3)(rng);
      const JointTorques tau{std::uniform_real_distribution<double>(-5, 5)(rng), 1.5};
      const Vec2 q(th, th), qd(w, w);
      Eigen::Matrix3d K = Eigen::Matrix3d::Zero();
      K.topLeftCorner<2, 2>() = mass_matrix(m.coeffs, 0.0);
      K(0, 2) = K(2, 0) = 1.0;
      K(1, 2) = K(2, 1) = -1.0;
      Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
      rhs.head<2>() = generalized_forces(tau) - velocity_terms(m.coeffs, 0.0, qd) -
                      gravity_terms(m.coeffs, q, m.gravity);
      const Eigen::Vector3d x = K.partialPivLu().solve(rhs);
      EXPECT_NEAR(x[0], x[1], 1e-12);
      EXPECT_NEAR(locked_acceleration(m, th, tau), x[0], 1e-12);
      // The stop's reaction: the knee unlocks exactly when the free system
      // would flex it, i.e. when holding it would need a pulling stop.
      const double stop = -x[2];  // torque the stop applies in the +kappa direction
      EXPECT_EQ(unlock_knee_acceleration(m, th, w, tau) > 0.0, stop < 0.0);
    }
  }
}

// Joint forces against Newton: F_hip + sum(m g) = d/dt (momentum of the whole
// leg) and F_knee + M2 g = d/dt (momentum of the shank), momenta summed over
// the bodies, time derivatives by central differences along the motion.
TEST(Dynamics, JointForcesAreTheRateOfChangeOfMomentum) {
  std::mt19937 rng(5);
  const double h = 1e-6;
  for (const Limb& limb : test_limbs()) {
    const SwingModel m = swing_model(limb, 9.81);
    const double M1 = moments(limb.thigh).mass, M2 = moments(limb.shank).mass;
    for (int i = 0; i < 30; ++i) {
      const State s = random_state(rng);
      const Vec2 qdd = free_accelerations(m, s.q, s.qd);
      auto ddt = [&](bool shank_only) -> Vec2 {
        return (body_momentum(limb, s.q + h * s.qd, s.qd + h * qdd, shank_only) -
                body_momentum(limb, s.q - h * s.qd, s.qd - h * qdd, shank_only)) / (2 * h);
      };
      const JointForces F = joint_forces(m, s.q, s.qd, qdd);
      const Vec2 up(0, 1);
      EXPECT_LT((F.hip - (ddt(false) + (M1 + M2) * 9.81 * up)).norm(), 1e-6);
      EXPECT_LT((F.knee - (ddt(true) + M2 * 9.81 * up)).norm(), 1e-6);
      // Link frames are rotations of the world frame.
      EXPECT_NEAR(F.hip_link.norm(), F.hip.norm(), 1e-12);
      EXPECT_NEAR(F.knee_link[0], F.knee.dot(along(s.q[1])), 1e-12);
    }
  }
}

TEST(Dynamics, HangingAtRestFeelsOnlyWeight) {
  const SwingModel m = swing_model(test::sys_h(), 9.81);
  const JointForces F = joint_forces(m, Vec2::Zero(), Vec2::Zero(), Vec2::Zero());
  EXPECT_NEAR(F.hip.y(), 11.0 * 9.81, 1e-12);
  EXPECT_NEAR(F.knee.y(), 3.5 * 9.81, 1e-12);
  // The hip pulls up along -u: radial component negative (tension).
  EXPECT_NEAR(F.hip_link[0], -11.0 * 9.81, 1e-12);
  EXPECT_EQ(free_accelerations(m, Vec2::Zero(), Vec2::Zero()), Vec2::Zero());
}

TEST(Dynamics, FootJacobianIsTheDerivativeOfTheFootPosition) {
  const SwingModel m = swing_model(test::sys_h(), 9.81);
  const Vec2 q(0.4, -0.3);
  const double h = 1e-6;
  const Mat2 J = foot_jacobian(m, q);
  for (int j = 0; j < 2; ++j) {
    Vec2 e = Vec2::Zero();
    e[j] = h;
    const Vec2 col = (foot_position(m, q + e) - foot_position(m, q - e)) / (2 * h);
    EXPECT_LT((col - J.col(j)).norm(), 1e-9);
  }
  EXPECT_NEAR(foot_position(m, Vec2::Zero()).y(), -1.1, 1e-15);
}

}  // namespace
}  // namespace limbmatch
