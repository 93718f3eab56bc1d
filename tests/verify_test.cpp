// Verification by simulation: equivalent designs pass, a perturbed one fails,
// the verdicts do not depend on the thread count, and a similar design
// (a..f scaled by lambda, fixed parts on the thigh) swings exactly like the
// reference through knee-lock and wall events.
#include "limbmatch/verify/verify.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace limbmatch {
namespace {

// A two-mass-per-link design whose a..f are lambda x target's, with fixed
// parts on the thigh (a residual-limb segment and a socket point mass).
Limb similar_design(const Coefficients& t, double lambda) {
  Limb limb;
  limb.shank = {0.5, test::two_masses(lambda * t.d, lambda * t.a, 0.15, 0.4), {}};
  const double M2 = limb.shank.masses[0].mass + limb.shank.masses[1].mass, l1 = 0.6;
  const Segment residual{1.2, 0.08, 0.003};
  const PointMass socket{0.8, 0.15};
  const LinkMoments fixed = [&] {
    LinkMoments m = moments(residual);
    m += moments(socket);
    return m;
  }();
  limb.thigh = {l1,
                test::two_masses(lambda * t.e - M2 * l1 - fixed.first,
                                 lambda * t.f - M2 * l1 * l1 - fixed.second, 0.25, 0.5),
                {residual}};
  limb.thigh.masses.push_back(socket);
  return limb;
}

// The library's default scenarios are the shipped toe-off swing
// (problems/sys_h_swing.json): the same state, lock and wall.
TEST(Verify, DefaultScenariosAreTheShippedToeOffSwing) {
  const Scenario shipped = test::toe_off_scenario();
  const std::vector<Scenario> defaults = default_verify_scenarios();
  ASSERT_EQ(defaults.size(), 2u);
  for (const Scenario& sc : defaults) {
    EXPECT_EQ(sc.initial.hip, shipped.initial.hip);
    EXPECT_EQ(sc.initial.knee, shipped.initial.knee);
    EXPECT_EQ(sc.initial.hip_rate, shipped.initial.hip_rate);
    EXPECT_EQ(sc.initial.knee_rate, shipped.initial.knee_rate);
    EXPECT_EQ(sc.knee_lock, shipped.knee_lock);
    EXPECT_EQ(sc.gravity, shipped.gravity);
  }
  EXPECT_TRUE(defaults[0].surfaces.empty());
  ASSERT_EQ(defaults[1].surfaces.size(), 1u);
  EXPECT_EQ(defaults[1].surfaces[0].point, shipped.surfaces[0].point);
  EXPECT_EQ(defaults[1].surfaces[0].normal, shipped.surfaces[0].normal);
  EXPECT_EQ(defaults[1].surfaces[0].restitution, shipped.surfaces[0].restitution);
}

TEST(Verify, KinematicTwinPassesKinematicButNotFull) {
  const Limb ref = test::sys_h();
  const Limb twin = test::kinematic_twin(coefficients(ref), 0.6, 0.5, 0.3, 0.5, 0.2, 0.45);
  VerifyOptions options;
  options.scenarios = default_verify_scenarios();
  const auto runs = simulate_reference(ref, options);
  ASSERT_FALSE(runs[0].events.empty());  // the swing locks the knee
  const auto kin = verify_designs({twin}, runs, MatchLevel::kinematic, options);
  EXPECT_TRUE(kin[0].verified) << kin[0].reason;
  for (const auto& sc : kin[0].scenarios) {
    EXPECT_TRUE(sc.same_events);
    EXPECT_LT(std::max(sc.hip_angle, sc.knee_angle), 1e-8);
    EXPECT_GT(sc.hip_force, 1.0);  // different masses, different joint loads
  }
  const auto full = verify_designs({twin}, runs, MatchLevel::full, options);
  EXPECT_FALSE(full[0].verified);
  EXPECT_NE(full[0].reason.find("joint forces"), std::string::npos) << full[0].reason;
}

TEST(Verify, ReferenceItselfPassesFull) {
  const Limb ref = test::sys_h();
  VerifyOptions options;
  options.scenarios = default_verify_scenarios();
  const auto runs = simulate_reference(ref, options);
  const auto v = verify_designs({ref}, runs, MatchLevel::full, options);
  EXPECT_TRUE(v[0].verified) << v[0].reason;
}

TEST(Verify, CatchesAPerturbedDesign) {
  const Limb ref = test::sys_h();
  Limb wrong = test::kinematic_twin(coefficients(ref), 0.6, 0.5, 0.3, 0.5, 0.2, 0.45);
  wrong.shank.masses[1].mass *= 1.001;  // 0.1 % off on one mass
  VerifyOptions options;
  options.scenarios = default_verify_scenarios();
  const auto runs = simulate_reference(ref, options);
  const auto v = verify_designs({wrong}, runs, MatchLevel::kinematic, options);
  EXPECT_FALSE(v[0].verified);
  EXPECT_FALSE(v[0].reason.empty());
}

TEST(Verify, VerdictsDoNotDependOnTheThreadCount) {
  const Limb ref = test::sys_h();
  const Coefficients t = coefficients(ref);
  std::vector<Limb> designs;
  for (double s1 : {0.15, 0.2, 0.25})
    for (double t1 : {0.25, 0.3, 0.35}) designs.push_back(test::kinematic_twin(t, 0.6, 0.5, t1, 0.5, s1, 0.45));
  designs.push_back(ref);
  VerifyOptions options;
  options.scenarios = default_verify_scenarios();
  const auto runs = simulate_reference(ref, options);
  options.threads = 1;
  const auto one = verify_designs(designs, runs, MatchLevel::kinematic, options);
  options.threads = 2;
  const auto two = verify_designs(designs, runs, MatchLevel::kinematic, options);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].verified, two[i].verified);
    for (std::size_t s = 0; s < one[i].scenarios.size(); ++s) {
      EXPECT_EQ(one[i].scenarios[s].hip_angle, two[i].scenarios[s].hip_angle);
      EXPECT_EQ(one[i].scenarios[s].knee_force, two[i].scenarios[s].knee_force);
    }
  }
}

// docs/model.md "Equivalence and scale": every term of the passive hybrid
// swing is homogeneous of degree one in a, b, d, e, f, so a similar design
// moves like the reference; its joint forces do not (they carry k and s).
TEST(Verify, SimilarDesignWithFixedPartsSwingsLikeTheReference) {
  const Limb ref = test::sys_h();
  const Coefficients t = coefficients(ref);
  const double lambda = 0.6;
  const Limb design = similar_design(t, lambda);
  for (const Link* link : {&design.thigh, &design.shank})
    for (const auto& p : link->masses) ASSERT_GT(p.mass, 0.0);
  const Coefficients c = coefficients(design);
  EXPECT_LT(max_relative_residual(c, t, MatchLevel::similar, lambda), 1e-14);
  EXPECT_GT(max_relative_residual(c, t, MatchLevel::kinematic), 0.3);
  EXPECT_LT(total_mass(design), total_mass(ref));

  VerifyOptions options;
  options.scenarios = default_verify_scenarios();
  Scenario elastic = options.scenarios[1];
  elastic.surfaces[0].restitution = 0.5;  // a bouncing wall contact too
  options.scenarios.push_back(elastic);
  const auto runs = simulate_reference(ref, options);
  std::size_t events = 0;
  for (const auto& r : runs) events += r.events.size();
  ASSERT_GE(events, 3u);  // knee locks and wall contacts happen
  const auto v = verify_designs({design}, runs, MatchLevel::similar, options);
  EXPECT_TRUE(v[0].verified) << v[0].reason;
  for (const auto& sc : v[0].scenarios) {
    EXPECT_LT(std::max(sc.hip_angle, sc.knee_angle), 1e-8);
    EXPECT_LT(sc.event_time, 1e-9);
    // The forces differ; their peaks scale by roughly lambda.
    EXPECT_GT(sc.hip_force, 1.0);
    EXPECT_NEAR(sc.hip_force_ratio, lambda, 0.25);
  }
}

}  // namespace
}  // namespace limbmatch
