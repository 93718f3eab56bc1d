// The impact laws against what they must conserve: hip angular momentum at
// the knee lock, kinetic energy of an elastic foot impact, the impulse's
// direction, and the restitution law along the surface normal.
#include "limbmatch/sim/impact.hpp"

#include <random>

#include <gtest/gtest.h>

#include "limbmatch/model/coefficients.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

double kinetic(const Mat2& M, const Vec2& qd) { return 0.5 * qd.dot(M * qd); }

struct ImpactCase {
  Mat2 mass;
  Vec2 jn;
  Vec2 qd;
};

// Random configurations of Sys H, velocities and surface normals (seeded).
std::vector<ImpactCase> cases() {
  const Coefficients c = coefficients(test::sys_h());
  const SwingModel m = swing_model(test::sys_h());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-1.2, 1.2), rate(-6.0, 6.0), dir(0.0, 6.283);
  std::vector<ImpactCase> out;
  for (int i = 0; i < 200; ++i) {
    const Vec2 q(angle(rng), angle(rng));
    const double a = dir(rng);
    const Vec2 n(std::cos(a), std::sin(a));
    out.push_back({mass_matrix(c, q[0] - q[1]), foot_jacobian(m, q).transpose() * n,
                   Vec2(rate(rng), rate(rng))});
  }
  return out;
}

TEST(KneeLock, ConservesHipAngularMomentumAndLosesEnergy) {
  for (const ImpactCase& k : cases()) {
    // The lock is applied with the straight leg's mass matrix (kappa = 0).
    const Mat2 M = mass_matrix(coefficients(test::sys_h()), 0.0);
    const double omega = knee_lock_rate(M, k.qd);
    const Vec2 one(1.0, 1.0), after(omega, omega);
    // Relative to the momentum's scale, at round-off.
    const double scale = std::abs(one.dot(M * k.qd)) + one.dot(M * one) * k.qd.norm();
    EXPECT_NEAR(one.dot(M * after), one.dot(M * k.qd), 1e-14 * scale);
    // A plastic impact never gains energy.
    EXPECT_LE(kinetic(M, after), kinetic(M, k.qd) * (1.0 + 1e-14));
  }
}

TEST(FootImpact, ElasticFreeKneeConservesEnergyAndReversesTheNormalVelocity) {
  for (const ImpactCase& k : cases()) {
    const FootImpact r = foot_impact(k.mass, k.jn, k.qd, 1.0, false, KneeImpact::rigid);
    EXPECT_FALSE(r.locked);
    EXPECT_FALSE(r.unlocked);
    const double e = kinetic(k.mass, k.qd);
    EXPECT_NEAR(kinetic(k.mass, r.qd), e, 1e-12 * (1.0 + e));
    EXPECT_NEAR(k.jn.dot(r.qd), -k.jn.dot(k.qd), 1e-12 * (1.0 + k.jn.norm() * k.qd.norm()));
  }
}

TEST(FootImpact, ImpulseActsAlongTheNormalAndRestitutionScalesTheNormalVelocity) {
  for (double eps : {0.0, 0.3, 0.8}) {
    for (const ImpactCase& k : cases()) {
      const FootImpact r = foot_impact(k.mass, k.jn, k.qd, eps, false, KneeImpact::rigid);
      // M (q'+ - q'-) = jn P: the generalised impulse is parallel to jn.
      const Vec2 p = k.mass * (r.qd - k.qd);
      const double cross = p[0] * k.jn[1] - p[1] * k.jn[0];
      EXPECT_NEAR(cross, 0.0, 1e-12 * (1.0 + p.norm() * k.jn.norm()));
      EXPECT_NEAR(k.jn.dot(r.qd), -eps * k.jn.dot(k.qd),
                  1e-12 * (1.0 + k.jn.norm() * k.qd.norm()));
      // An impact with eps <= 1 never gains energy.
      EXPECT_LE(kinetic(k.mass, r.qd), kinetic(k.mass, k.qd) * (1.0 + 1e-12) + 1e-15);
    }
  }
}

TEST(FootImpact, RigidLockReversesTheStraightLegsRate) {
  const Mat2 M = mass_matrix(coefficients(test::sys_h()), 0.0);
  const FootImpact r = foot_impact(M, Vec2(0.3, 0.2), Vec2(2.0, 2.0), 0.25, true, KneeImpact::rigid);
  EXPECT_TRUE(r.locked);
  EXPECT_FALSE(r.unlocked);
  EXPECT_DOUBLE_EQ(r.qd[0], -0.5);
  EXPECT_DOUBLE_EQ(r.qd[1], -0.5);
}

TEST(FootImpact, ImpulseRuleReleasesAKneeOnlyWhenItWouldFlex) {
  int released = 0, held = 0;
  const Mat2 M = mass_matrix(coefficients(test::sys_h()), 0.0);
  for (const ImpactCase& k : cases()) {
    const Vec2 qd(k.qd[0], k.qd[0]);  // a straight leg moves as one body
    const FootImpact free = foot_impact(M, k.jn, qd, 0.5, false, KneeImpact::rigid);
    const FootImpact r = foot_impact(M, k.jn, qd, 0.5, true, KneeImpact::impulse);
    if (free.qd[0] - free.qd[1] > 0.0) {
      ++released;
      EXPECT_TRUE(r.unlocked);
      EXPECT_FALSE(r.locked);
      EXPECT_EQ(r.qd, free.qd);
    } else {
      ++held;
      EXPECT_TRUE(r.locked);
      EXPECT_FALSE(r.unlocked);
      EXPECT_DOUBLE_EQ(r.qd[0], -0.5 * qd[0]);
    }
  }
  // The seeded cases exercise both branches.
  EXPECT_GT(released, 10);
  EXPECT_GT(held, 10);
}

}  // namespace
}  // namespace limbmatch
