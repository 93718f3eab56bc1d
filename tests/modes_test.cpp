#include "limbmatch/dynamics/modes.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace limbmatch {
namespace {

TEST(Modes, SatisfyTheGeneralisedEigenproblem) {
  for (const Limb& limb : {test::sys_h(), test::dantchev_table1()}) {
    const Coefficients c = coefficients(limb);
    Mat2 M0;
    M0 << c.f, c.b, c.b, c.a;
    const double g = 9.81;
    Mat2 K;
    K << g * c.e, 0.0, 0.0, g * c.d;
    const auto modes = normal_modes(c, g);
    EXPECT_LT(modes[0].omega, modes[1].omega);
    for (const auto& mode : modes) {
      EXPECT_EQ(mode.shape[0], 1.0);
      const Vec2 residual = K * mode.shape - mode.omega * mode.omega * M0 * mode.shape;
      EXPECT_LT(residual.norm(), 1e-12 * (K * mode.shape).norm());
      EXPECT_NEAR(mode.period * mode.omega, 2 * std::numbers::pi, 1e-12);
    }
    // The slow mode swings both links together, the fast one against each other.
    EXPECT_GT(modes[0].shape[1], 0.0);
    EXPECT_LT(modes[1].shape[1], 0.0);
    // M0-orthogonality of distinct modes.
    EXPECT_NEAR(modes[0].shape.dot(M0 * modes[1].shape), 0.0, 1e-12);
  }
}

TEST(Modes, EquivalentDesignsShareTheirModes) {
  const Coefficients target = coefficients(test::sys_h());
  const Limb twin = test::kinematic_twin(target, 0.6, 0.5, 0.3, 0.5, 0.2, 0.45);
  const auto a = normal_modes(target, 9.81), b = normal_modes(coefficients(twin), 9.81);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(a[i].omega, b[i].omega, 1e-12 * a[i].omega);
    EXPECT_NEAR(a[i].shape[1], b[i].shape[1], 1e-12);
  }
  // ... while a different limb does not.
  const auto other = normal_modes(coefficients(test::dantchev_table1()), 9.81);
  EXPECT_GT(std::abs(other[0].omega - a[0].omega), 0.01);
}

TEST(Modes, LockedModeIsTheCompoundPendulum) {
  // A straight leg of point masses: omega^2 = g sum(m r) / sum(m r^2).
  const Limb limb = test::sys_h();
  double S = 0, J = 0;
  for (const auto& p : limb.thigh.masses) S += p.mass * p.position, J += p.mass * p.position * p.position;
  for (const auto& p : limb.shank.masses) {
    const double r = 0.6 + p.position;
    S += p.mass * r, J += p.mass * r * r;
  }
  EXPECT_NEAR(locked_mode(coefficients(limb), 9.81).omega, std::sqrt(9.81 * S / J), 1e-12);
}

}  // namespace
}  // namespace limbmatch
