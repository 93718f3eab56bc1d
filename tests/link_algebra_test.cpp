// The enumeration's per-link algebra on its own: every closed-form solve
// reproduces the moments it was given, singular systems are refused, and the
// grid method's pruning never rejects an assignment that can still match.
#include "search/link_algebra.hpp"

#include <random>

#include <gtest/gtest.h>

#include "limbmatch/search/design_space.hpp"

namespace limbmatch::detail {
namespace {

// A link of length 0.6 m with two free masses, the second measured from the
// joint or from the first.
DesignLink two_mass_link(PositionAnchor second) {
  DesignLink link;
  link.length = link.fixed.length = 0.6;
  link.free = {{"m1a", {0.0, 10.0}, {0.0, 0.6}, PositionAnchor::joint},
               {"m1b", {0.0, 10.0}, {0.0, 0.6}, second}};
  return link;
}

struct TwoMasses {
  double m0, r0, m1, r1;
  double S() const { return m0 * r0 + m1 * r1; }
  double J() const { return m0 * r0 * r0 + m1 * r1 * r1; }
};

std::vector<TwoMasses> random_pairs() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> mass(0.1, 8.0), pos(0.02, 0.58);
  std::vector<TwoMasses> out;
  for (int i = 0; i < 500; ++i) {
    double a = pos(rng), b = pos(rng);
    if (std::abs(a - b) < 0.01) continue;
    if (a > b) std::swap(a, b);
    out.push_back({mass(rng), a, mass(rng), b});
  }
  return out;
}

TEST(LinkAlgebra, LinkMomentsAgreeBitForBitWithTheRealizedLimb) {
  DesignSpace space;
  space.thigh = two_mass_link(PositionAnchor::previous);
  space.thigh.fixed.masses = {{1.2, 0.05}};
  space.thigh.fixed.segments = {{0.8, 0.1, 0.004}};
  space.shank = two_mass_link(PositionAnchor::joint);
  space.shank.length = space.shank.fixed.length = 0.5;
  const DesignVector x{4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.3};
  const Limb limb = realize(space, x);
  const LinkMoments thigh = link_moments(space.thigh, x.data());
  const LinkMoments shank = link_moments(space.shank, x.data() + 4);
  const LinkMoments want_thigh = moments(limb.thigh), want_shank = moments(limb.shank);
  EXPECT_EQ(thigh.mass, want_thigh.mass);
  EXPECT_EQ(thigh.first, want_thigh.first);
  EXPECT_EQ(thigh.second, want_thigh.second);
  EXPECT_EQ(shank.mass, want_shank.mass);
  EXPECT_EQ(shank.first, want_shank.first);
  EXPECT_EQ(shank.second, want_shank.second);
}

TEST(LinkAlgebra, TwoMassSolveRecoversTheMasses) {
  const DesignLink link = two_mass_link(PositionAnchor::joint);
  for (const TwoMasses& p : random_pairs()) {
    const double r[2] = {p.r0, p.r1};
    TwoMass t;
    ASSERT_TRUE(two_mass(link, r, t));
    double m0 = 0.0, m1 = 0.0;
    t.solve(p.S(), p.J(), m0, m1);
    // Cramer's rule on a system conditioned by the separation (>= 0.01 m).
    EXPECT_NEAR(m0, p.m0, 1e-9 * (1.0 + p.m0 + p.m1));
    EXPECT_NEAR(m1, p.m1, 1e-9 * (1.0 + p.m0 + p.m1));
  }
  // A mass at the joint, or both at one point: no unique masses.
  TwoMass t;
  const double at_joint[2] = {0.0, 0.3}, together[2] = {0.3, 0.3};
  EXPECT_FALSE(two_mass(link, at_joint, t));
  EXPECT_FALSE(two_mass(link, together, t));
}

TEST(LinkAlgebra, SolvePositionsReproducesTheMomentsWithBothRoots) {
  for (PositionAnchor anchor : {PositionAnchor::joint, PositionAnchor::previous}) {
    const DesignLink link = two_mass_link(anchor);
    for (const TwoMasses& p : random_pairs()) {
      LinkVars x{};
      x[0] = p.m0;
      x[2] = p.m1;
      std::array<LinkVars, 2> roots{};
      bool degenerate = false;
      const int n = solve_positions(link, p.S(), p.J(), x, roots, degenerate);
      ASSERT_EQ(n, 2);
      EXPECT_FALSE(degenerate);
      bool found_given = false;
      for (int k = 0; k < n; ++k) {
        const double r0 = roots[k][1];
        const double r1 = anchor == PositionAnchor::previous ? r0 + roots[k][3] : roots[k][3];
        EXPECT_NEAR(p.m0 * r0 + p.m1 * r1, p.S(), 1e-12 * (1.0 + p.S()));
        EXPECT_NEAR(p.m0 * r0 * r0 + p.m1 * r1 * r1, p.J(), 1e-12 * (1.0 + p.J()));
        // Root 0 puts the second mass distal, root 1 proximal.
        EXPECT_EQ(k == 0, r1 >= r0);
        found_given |= std::abs(r0 - p.r0) < 1e-9 && std::abs(r1 - p.r1) < 1e-9;
      }
      EXPECT_TRUE(found_given);  // the positions the moments came from are a root
    }
    LinkVars x{};
    x[0] = 0.0;
    x[2] = 2.0;
    std::array<LinkVars, 2> roots{};
    bool degenerate = false;
    EXPECT_EQ(solve_positions(link, 0.6, 0.18, x, roots, degenerate), 0);
    EXPECT_TRUE(degenerate);  // a massless mass has no position to solve
  }
}

TEST(LinkAlgebra, SolveLastPositionRecoversTheSecondMass) {
  for (PositionAnchor anchor : {PositionAnchor::joint, PositionAnchor::previous}) {
    const DesignLink link = two_mass_link(anchor);
    for (const TwoMasses& p : random_pairs()) {
      LinkTarget tg;
      tg.M = p.m0 + p.m1;
      tg.S = p.S();
      tg.J = p.J();
      LinkVars x{};
      x[1] = p.r0;
      bool degenerate = false;
      ASSERT_TRUE(solve_last_position(link, tg, x, degenerate));
      EXPECT_FALSE(degenerate);
      const double scale = 1.0 + tg.M;
      EXPECT_NEAR(x[0], p.m0, 1e-9 * scale);
      EXPECT_NEAR(x[2], p.m1, 1e-9 * scale);
      EXPECT_NEAR(x[3], anchor == PositionAnchor::previous ? p.r1 - p.r0 : p.r1, 1e-9);
    }
  }
}

TEST(LinkAlgebra, NarrowKeepsExactlyWhereTheAffineValueIsInBounds) {
  Range t{-10.0, 10.0};
  ASSERT_TRUE(narrow(t, 1.0, -2.0, Range{0.0, 3.0}, 0.0));  // 0 <= 1 - 2 t <= 3
  EXPECT_DOUBLE_EQ(t.lo, -1.0);
  EXPECT_DOUBLE_EQ(t.hi, 0.5);
  Range u{2.0, 3.0};
  EXPECT_FALSE(narrow(u, 1.0, -2.0, Range{0.0, 3.0}, 0.0));
  Range w{0.0, 1.0};
  EXPECT_TRUE(narrow(w, 2.0, 0.0, Range{0.0, 3.0}, 0.0));   // constant inside
  EXPECT_FALSE(narrow(w, 4.0, 0.0, Range{0.0, 3.0}, 0.0));  // constant outside
}

TEST(LinkAlgebra, PositionsAccumulateOffsetsAndStayOnTheLink) {
  const DesignLink link = two_mass_link(PositionAnchor::previous);
  const double ok[4] = {1.0, 0.2, 1.0, 0.3};
  double r[2];
  ASSERT_TRUE(positions_ok(link, ok, r));
  EXPECT_DOUBLE_EQ(r[0], 0.2);
  EXPECT_DOUBLE_EQ(r[1], 0.5);
  const double off_the_end[4] = {1.0, 0.4, 1.0, 0.3};  // 0.7 m on a 0.6 m link
  EXPECT_FALSE(positions_ok(link, off_the_end, r));
  // A tie within kTieTolerance of the end is on the link.
  const double at_end[4] = {1.0, 0.3, 1.0, 0.3 + 1e-12};
  EXPECT_TRUE(positions_ok(link, at_end, r));
}

TEST(LinkAlgebra, PruningNeverRejectsAnAssignmentThatCanStillMatch) {
  const DesignLink link = two_mass_link(PositionAnchor::joint);
  for (const TwoMasses& p : random_pairs()) {
    // The box holds exactly the moments of one full assignment: its first
    // mass alone must still be reachable.
    MomentBox box;
    box.M = {p.m0 + p.m1, p.m0 + p.m1};
    box.S = {p.S(), p.S()};
    box.J = {p.J(), p.J()};
    LinkVars x{};
    x[0] = p.m0;
    x[1] = p.r0;
    EXPECT_TRUE(reachable(link, x, 1, box));
  }
  // A box beyond any completion's total mass is pruned.
  MomentBox heavy;
  heavy.M = {100.0, 200.0};
  LinkVars x{};
  x[0] = 1.0;
  x[1] = 0.1;
  EXPECT_FALSE(reachable(link, x, 1, heavy));
}

}  // namespace
}  // namespace limbmatch::detail
