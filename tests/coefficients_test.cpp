#include "limbmatch/model/coefficients.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace limbmatch {
namespace {

TEST(Coefficients, SysHByHand) {
  // Rasouli & Reed 2021, Table 1: m1a = 4 at 0.2, m1b = 3.5 at 0.2 + 0.2,
  // l1 = 0.6; m2a = 2 at 0.1, m2b = 1.5 at 0.1 + 0.2, l2 = 0.5.
  const Coefficients c = coefficients(test::sys_h());
  EXPECT_NEAR(c.a, 2.0 * 0.1 * 0.1 + 1.5 * 0.3 * 0.3, 1e-15);             // 0.155
  EXPECT_NEAR(c.d, 2.0 * 0.1 + 1.5 * 0.3, 1e-15);                         // 0.65
  EXPECT_NEAR(c.b, 0.65 * 0.6, 1e-15);                                    // 0.39
  EXPECT_NEAR(c.e, 4.0 * 0.2 + 3.5 * 0.4 + (2.0 + 1.5) * 0.6, 1e-15);     // 4.3
  EXPECT_NEAR(c.f, 4.0 * 0.04 + 3.5 * 0.16 + (2.0 + 1.5) * 0.36, 1e-15);  // 1.98
  EXPECT_NEAR(c.h, 1.1, 1e-15);
  EXPECT_NEAR(c.k, 11.0, 1e-15);
  EXPECT_NEAR(c.s, 3.5, 1e-15);
  EXPECT_DOUBLE_EQ(c.a, 0.155);
  EXPECT_DOUBLE_EQ(c.e, 4.3);
  EXPECT_DOUBLE_EQ(c.f, 1.98);
}

TEST(Coefficients, PaperTwoEquations3To7) {
  // Paper 2 writes the coefficients with offsets l1b, l2b from the first mass.
  const double m1a = 3.1, l1a = 0.15, m1b = 2.2, l1b = 0.3, l1 = 0.55;
  const double m2a = 1.7, l2a = 0.12, m2b = 0.9, l2b = 0.25, l2 = 0.45;
  Limb limb;
  limb.thigh = {l1, {{m1a, l1a}, {m1b, l1a + l1b}}, {}};
  limb.shank = {l2, {{m2a, l2a}, {m2b, l2a + l2b}}, {}};
  const Coefficients c = coefficients(limb);
  const double p2b = l2a + l2b, p1b = l1a + l1b;
  EXPECT_NEAR(c.a, m2a * l2a * l2a + m2b * p2b * p2b, 1e-15);
  EXPECT_NEAR(c.b, (m2a * l2a + m2b * p2b) * l1, 1e-15);
  EXPECT_NEAR(c.d, m2a * l2a + m2b * p2b, 1e-15);
  EXPECT_NEAR(c.e, m1a * l1a + m1b * p1b + (m2a + m2b) * l1, 1e-15);
  EXPECT_NEAR(c.f, m1a * l1a * l1a + m1b * p1b * p1b + (m2a + m2b) * l1 * l1, 1e-15);
}

TEST(Coefficients, ResidualsAndLevels) {
  const Coefficients target = coefficients(test::sys_h());
  Coefficients design = target;
  design.k *= 1.1;  // heavier, same motion
  EXPECT_EQ(max_relative_residual(design, target, MatchLevel::kinematic), 0.0);
  EXPECT_NEAR(max_relative_residual(design, target, MatchLevel::full), 0.1, 1e-15);
  const auto r = relative_residuals(design, target);
  EXPECT_NEAR(r[6], 0.1, 1e-15);
  EXPECT_EQ(r[0], 0.0);
  design.a *= 0.98;
  EXPECT_NEAR(max_relative_residual(design, target, MatchLevel::kinematic), 0.02, 1e-15);
}

TEST(Coefficients, SimilarLevelScalesTheDynamicCoefficients) {
  const Coefficients target = coefficients(test::sys_h());
  Coefficients design = target;
  for (double* x : {&design.a, &design.b, &design.d, &design.e, &design.f}) *x *= 0.7;
  design.k = 5.0;
  design.s = 2.0;
  EXPECT_NEAR(similarity_factor(design, target), 0.7, 1e-15);
  EXPECT_LT(max_relative_residual(design, target, MatchLevel::similar, 0.7), 1e-15);
  EXPECT_NEAR(max_relative_residual(design, target, MatchLevel::similar, 1.0), 0.3, 1e-12);
  design.h = 1.2;  // a different leg length is never similar
  EXPECT_GT(max_relative_residual(design, target, MatchLevel::similar, 0.7), 0.09);
}

TEST(Coefficients, KinematicTwinHasTheKinematicCoefficientsOnly) {
  const Coefficients target = coefficients(test::sys_h());
  const Limb twin = test::kinematic_twin(target, 0.6, 0.5, 0.3, 0.5, 0.2, 0.45);
  for (const Link* link : {&twin.thigh, &twin.shank})
    for (const auto& p : link->masses) EXPECT_GT(p.mass, 0.0);
  const Coefficients c = coefficients(twin);
  EXPECT_LT(max_relative_residual(c, target, MatchLevel::kinematic), 1e-14);
  EXPECT_GT(max_relative_residual(c, target, MatchLevel::full), 0.01);
}

}  // namespace
}  // namespace limbmatch
