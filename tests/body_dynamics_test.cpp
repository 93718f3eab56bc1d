// The body path against the coefficient path (two independent assemblies of
// the same physics) and against laws of physics computed in the test itself.
#include "limbmatch/dynamics/body_dynamics.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "limbmatch/dynamics/dynamics.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

// A limb mixing point masses and segments on both links.
Limb mixed_limb() {
  Limb limb;
  limb.thigh = {0.55, {{1.2, 0.1}, {0.8, 0.5}}, {{6.0, 0.22, 0.09}}};
  limb.shank = {0.45, {{0.6, 0.44}}, {{2.5, 0.18, 0.03}, {0.4, 0.3, 0.002}}};
  return limb;
}

std::vector<Limb> limbs() {
  return {test::sys_h(), test::dantchev_table1(), mixed_limb(),
          test::kinematic_twin(coefficients(test::sys_h()), 0.6, 0.5, 0.3, 0.5, 0.2, 0.45)};
}

struct State {
  Vec2 q, qd;
  JointTorques tau;
};

State random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-2.0, 2.0), rate(-5.0, 5.0), torque(-20, 20);
  return {{angle(rng), angle(rng)}, {rate(rng), rate(rng)}, {torque(rng), torque(rng)}};
}

// Round-off: every quantity is a short sum of O(1) products; 1e-12 relative
// to the quantity's scale leaves three orders of magnitude of headroom.
void expect_close(const Vec2& a, const Vec2& b, double scale) {
  EXPECT_NEAR(a[0], b[0], 1e-12 * scale);
  EXPECT_NEAR(a[1], b[1], 1e-12 * scale);
}

TEST(BodyDynamics, AgreesWithTheCoefficientPathToRoundOff) {
  std::mt19937 rng(11);
  for (const Limb& limb : limbs()) {
    const double g = 9.81;
    const SwingModel cm = swing_model(limb, g);
    const BodyModel bm = body_model(limb, g);
    const double scale = 1.0 + cm.coeffs.f + g * cm.coeffs.e;
    for (int i = 0; i < 200; ++i) {
      const State s = random_state(rng);
      const double kappa = s.q[0] - s.q[1];
      const BodyTerms T = body_terms(bm, s.q, s.qd);
      const Mat2 M = mass_matrix(cm.coeffs, kappa);
      for (int r = 0; r < 2; ++r) expect_close(T.mass.row(r).transpose(), M.row(r).transpose(), scale);
      expect_close(T.velocity, velocity_terms(cm.coeffs, kappa, s.qd), scale * 25.0);
      expect_close(T.gravity, gravity_terms(cm.coeffs, s.q, g), scale);
      const Vec2 qdd = free_accelerations(cm, s.q, s.qd, s.tau);
      expect_close(body_free_accelerations(bm, s.q, s.qd, s.tau), qdd, 1e3 * scale);
      EXPECT_NEAR(body_locked_acceleration(bm, s.q[0], s.qd[0], s.tau),
                  locked_acceleration(cm, s.q[0], s.tau), 1e-11 * scale);
      EXPECT_NEAR(body_unlock_knee_acceleration(bm, s.q[0], s.qd[0], s.tau),
                  unlock_knee_acceleration(cm, s.q[0], s.qd[0], s.tau), 1e-10 * scale);
      EXPECT_NEAR(body_energy(bm, s.q, s.qd), energy(cm, s.q, s.qd), 25.0e-12 * scale);
      EXPECT_NEAR(body_hip_angular_momentum(bm, s.q, s.qd),
                  hip_angular_momentum(cm.coeffs, s.q, s.qd), 5.0e-12 * scale);
      const JointForces a = body_joint_forces(bm, s.q, s.qd, qdd);
      const JointForces b = joint_forces(cm, s.q, s.qd, qdd);
      const double fs = 1e3 * scale;
      expect_close(a.hip, b.hip, fs);
      expect_close(a.knee, b.knee, fs);
      expect_close(a.hip_link, b.hip_link, fs);
      expect_close(a.knee_link, b.knee_link, fs);
    }
  }
}

// Power balance: along the body path's own accelerations the body-summed
// energy changes at the rate the joint torques do work, tau_hip theta1' +
// tau_knee kappa'. Central differences in time with h = 1e-5: truncation
// ~h^2 |E'''| ~ 1e-8, so 1e-6 relative to the power scale.
TEST(BodyDynamics, EnergyRateEqualsTorquePower) {
  std::mt19937 rng(5);
  for (const Limb& limb : limbs()) {
    const BodyModel bm = body_model(limb, 9.81);
    for (int i = 0; i < 50; ++i) {
      const State s = random_state(rng);
      const Vec2 qdd = body_free_accelerations(bm, s.q, s.qd, s.tau);
      const double h = 1e-5;
      auto E = [&](double t) {
        // Taylor-advance the state (second order is enough for dE/dt at t = 0).
        const Vec2 q = s.q + t * s.qd + 0.5 * t * t * qdd;
        const Vec2 qd = s.qd + t * qdd;
        return body_energy(bm, q, qd);
      };
      const double dEdt = (E(h) - E(-h)) / (2.0 * h);
      const double power = s.tau.hip * s.qd[0] + s.tau.knee * (s.qd[0] - s.qd[1]);
      const double scale = 1.0 + std::abs(power) + 10.0 * (std::abs(s.qd[0]) + std::abs(s.qd[1]));
      EXPECT_NEAR(dEdt, power, 1e-6 * scale);
    }
  }
}

// Newton's law from positions alone: the hip force is the weight plus the
// rate of change of the whole leg's momentum, the knee force the same for the
// shank, each body's acceleration by second differences of its position.
// h = 1e-4: truncation ~h^2 |p''''| and round-off ~1e-16/h^2, both ~1e-8 m/s^2.
TEST(BodyDynamics, JointForcesAreNewtonOnTheBodies) {
  std::mt19937 rng(3);
  const double g = 9.81;
  for (const Limb& limb : limbs()) {
    const BodyModel bm = body_model(limb, g);
    for (int i = 0; i < 20; ++i) {
      const State s = random_state(rng);
      const Vec2 qdd = body_free_accelerations(bm, s.q, s.qd, s.tau);
      const double h = 1e-4;
      auto q_at = [&](double t) -> Vec2 { return s.q + t * s.qd + 0.5 * t * t * qdd; };
      auto link_point = [&](int link, double r, const Vec2& q) -> Vec2 {
        return link == 0 ? Vec2(r * along(q[0]))
                         : Vec2(limb.thigh.length * along(q[0]) + r * along(q[1]));
      };
      Vec2 hip = Vec2::Zero(), knee = Vec2::Zero();
      auto add = [&](int link, double m, double r) {
        const Vec2 a = (link_point(link, r, q_at(h)) - 2.0 * link_point(link, r, q_at(0.0)) +
                        link_point(link, r, q_at(-h))) /
                       (h * h);
        const Vec2 f = m * (a + Vec2(0.0, g));
        hip += f;
        if (link == 1) knee += f;
      };
      for (const auto& p : limb.thigh.masses) add(0, p.mass, p.position);
      for (const auto& sg : limb.thigh.segments) add(0, sg.mass, sg.com);
      for (const auto& p : limb.shank.masses) add(1, p.mass, p.position);
      for (const auto& sg : limb.shank.segments) add(1, sg.mass, sg.com);
      const JointForces F = body_joint_forces(bm, s.q, s.qd, qdd);
      const double tol = 1e-5 * (1.0 + hip.norm());
      EXPECT_NEAR(F.hip.x(), hip.x(), tol);
      EXPECT_NEAR(F.hip.y(), hip.y(), tol);
      EXPECT_NEAR(F.knee.x(), knee.x(), tol);
      EXPECT_NEAR(F.knee.y(), knee.y(), tol);
    }
  }
}

TEST(BodyDynamics, BodiesKeepEveryPartOfTheLimb) {
  const BodyModel bm = body_model(mixed_limb(), 9.81);
  ASSERT_EQ(bm.bodies.size(), 6u);
  int shank = 0;
  for (const Body& b : bm.bodies) shank += b.link;
  EXPECT_EQ(shank, 3);
}

}  // namespace
}  // namespace limbmatch
