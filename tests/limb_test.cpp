#include "limbmatch/model/limb.hpp"

#include <cmath>
#include <numbers>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <gtest/gtest.h>

namespace limbmatch {
namespace {

using boost::math::quadrature::gauss_kronrod;

TEST(Limb, PointMassAndSegmentMoments) {
  const LinkMoments p = moments(PointMass{2.0, 0.3});
  EXPECT_DOUBLE_EQ(p.mass, 2.0);
  EXPECT_DOUBLE_EQ(p.first, 0.6);
  EXPECT_DOUBLE_EQ(p.second, 0.18);
  // A segment's second moment is I_c + m c^2 (parallel-axis theorem).
  const LinkMoments s = moments(Segment{11.0, 0.211, 0.1});
  EXPECT_DOUBLE_EQ(s.first, 11.0 * 0.211);
  EXPECT_DOUBLE_EQ(s.second, 0.1 + 11.0 * 0.211 * 0.211);
  const Segment back = segment_from_proximal_inertia(11.0, 0.211, s.second);
  EXPECT_NEAR(back.inertia_com, 0.1, 1e-15);
}

TEST(Limb, LinkMomentsSumItsParts) {
  const Link link{0.6, {{4.0, 0.2}, {3.5, 0.4}}, {{1.0, 0.3, 0.01}}};
  const LinkMoments m = moments(link);
  EXPECT_DOUBLE_EQ(m.mass, 8.5);
  EXPECT_DOUBLE_EQ(m.first, 0.8 + 1.4 + 0.3);
  EXPECT_DOUBLE_EQ(m.second, 0.16 + 0.56 + 0.01 + 0.09);
}

// The cone's moments against direct numerical integration of its mass
// density, slice by slice (slender) and over the solid (disc by disc, each
// disc integrated over its area). Quadrature is converged to ~1e-14.
class ConeTest : public ::testing::TestWithParam<TruncatedCone> {};

TEST_P(ConeTest, MomentsMatchNumericIntegration) {
  const TruncatedCone c = GetParam();
  const double pi = std::numbers::pi;
  auto radius = [&](double s) {
    return c.radius_proximal + (c.radius_distal - c.radius_proximal) * s / c.length;
  };
  auto integrate = [&](auto f) { return gauss_kronrod<double, 31>::integrate(f, 0.0, c.length); };
  const double mass = integrate([&](double s) { return c.density * pi * radius(s) * radius(s); });
  const double first =
      integrate([&](double s) { return c.density * pi * radius(s) * radius(s) * s; });
  const double second_slender =
      integrate([&](double s) { return c.density * pi * radius(s) * radius(s) * s * s; });
  // A disc of radius R at s: integral over its area of (s^2 + y^2) dA, in
  // polar coordinates (rho, psi) with y = rho cos psi.
  const double second_solid = integrate([&](double s) {
    const double R = radius(s);
    const double disc = gauss_kronrod<double, 31>::integrate(
        [&](double rho) {
          return gauss_kronrod<double, 31>::integrate(
              [&](double psi) {
                const double y = rho * std::cos(psi);
                return (s * s + y * y) * rho;
              },
              0.0, 2.0 * pi);
        },
        0.0, R);
    return c.density * disc;
  });

  for (ConeInertia model : {ConeInertia::slender, ConeInertia::solid}) {
    const LinkMoments m = moments(truncated_cone(c, model));
    EXPECT_NEAR(m.mass, mass, 1e-12 * mass);
    EXPECT_NEAR(m.first, first, 1e-12 * first);
    const double expected = model == ConeInertia::slender ? second_slender : second_solid;
    EXPECT_NEAR(m.second, expected, 1e-12 * expected);
  }
  EXPECT_GT(second_solid, second_slender);
}

INSTANTIATE_TEST_SUITE_P(
    Cones, ConeTest,
    ::testing::Values(TruncatedCone{0.51, 0.095, 0.055, 1062.0},  // paper 1's thigh
                      TruncatedCone{0.372, 0.055, 0.040, 1088.0}, // paper 1's shank
                      TruncatedCone{0.4, 0.03, 0.08, 1000.0},     // widening
                      TruncatedCone{0.3, 0.05, 0.05, 1100.0},     // cylinder
                      TruncatedCone{0.25, 0.06, 0.0, 900.0}),     // full cone
    [](const auto& info) { return "cone" + std::to_string(info.index); });

// Paper 1 eq. (33): I1 = pi L^3 rho (R1^2 + 3 R1 R2 + 6 R2^2) / 30 for its thigh.
TEST(Limb, ConeMatchesPaperOneEquation33) {
  const TruncatedCone thigh{0.51, 0.095, 0.055, 1062.0};
  const double pi = std::numbers::pi;
  const double eq33 = pi * std::pow(0.51, 3) * 1062.0 *
                      (0.095 * 0.095 + 3 * 0.095 * 0.055 + 6 * 0.055 * 0.055) / 30.0;
  EXPECT_NEAR(moments(truncated_cone(thigh, ConeInertia::slender)).second, eq33, 1e-15);
  // Table 1's I1 = 6321.42 kg cm^2 is this value to its printed digits.
  EXPECT_NEAR(eq33, 0.632142, 5e-5);
}

}  // namespace
}  // namespace limbmatch
