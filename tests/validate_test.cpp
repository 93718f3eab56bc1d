// The library's own checks of limbs, scenarios and verification options,
// called from C++ without JSON: one case per rule, each naming the field path
// and a fragment of the reason; and simulate(), simulate_reference() and
// verify_designs() refusing invalid arguments at entry.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "limbmatch/model/validate.hpp"
#include "limbmatch/sim/simulate.hpp"
#include "limbmatch/sim/validate.hpp"
#include "limbmatch/verify/validate.hpp"
#include "limbmatch/verify/verify.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

using test::one_problem;
using test::refused;
using test::text;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();


// ---- Limbs (model/validate.hpp)

TEST(ValidateLimb, ThePapersLimbsAreValid) {
  EXPECT_TRUE(validate(test::sys_h()).empty()) << text(validate(test::sys_h()));
  EXPECT_TRUE(validate(test::dantchev_table1()).empty());
}

TEST(ValidateLimb, OneCasePerRule) {
  const auto with = [](auto edit) {
    Limb l = test::sys_h();
    l.thigh.segments = {{2.0, 0.3, 0.01}};
    edit(l);
    return validate(l);
  };
  EXPECT_TRUE(one_problem(with([](Limb& l) { l.thigh.length = 0.0; }), "thigh.length",
                          "must be > 0 m; got 0"));
  EXPECT_TRUE(one_problem(with([](Limb& l) { l.shank.length = kInf; }), "shank.length",
                          "must be finite; got inf"));
  EXPECT_TRUE(one_problem(with([](Limb& l) { l.thigh.masses[1].mass = -1.0; }),
                          "thigh.masses[1].mass", "must be >= 0 kg; got -1"));
  EXPECT_TRUE(one_problem(with([](Limb& l) { l.shank.masses[0].mass = kNaN; }),
                          "shank.masses[0].mass", "must be finite"));
  EXPECT_TRUE(one_problem(with([](Limb& l) { l.thigh.masses[1].position = 0.7; }),
                          "thigh.masses[1].position",
                          "must lie on the link, in [0, 0.6] m; got 0.7"));
  EXPECT_TRUE(one_problem(with([](Limb& l) { l.shank.masses[1].position = -0.1; }),
                          "shank.masses[1].position", "must lie on the link"));
  EXPECT_TRUE(one_problem(with([](Limb& l) { l.thigh.segments[0].mass = -2.0; }),
                          "thigh.segments[0].mass", "must be >= 0 kg"));
  EXPECT_TRUE(one_problem(with([](Limb& l) { l.thigh.segments[0].com = 0.61; }),
                          "thigh.segments[0].com", "must lie on the link, in [0, 0.6] m"));
  EXPECT_TRUE(one_problem(with([](Limb& l) { l.thigh.segments[0].inertia_com = -0.01; }),
                          "thigh.segments[0].inertia_com", "must be >= 0 kg m^2; got -0.01"));
}

TEST(ValidateLimb, TheSwingMustBeDefined) {
  Limb massless = test::sys_h();
  massless.shank.masses.clear();
  EXPECT_TRUE(one_problem(validate(massless), "shank", "carries no mass away from the knee"));
  // No thigh inertia and the whole shank at one point: singular at full extension.
  Limb degenerate = test::sys_h();
  degenerate.thigh.masses = {{4.0, 0.0}};
  degenerate.shank.masses = {{2.0, 0.3}};
  EXPECT_TRUE(one_problem(validate(degenerate), "", "degenerate limb"));
  // Judged only on links that are themselves valid.
  massless.thigh.length = -1.0;
  EXPECT_TRUE(one_problem(validate(massless), "thigh.length", "> 0"));
}

TEST(ValidateLimb, ALinkAloneAndItsPartsOnAnotherLength) {
  const Link thigh = test::sys_h().thigh;
  EXPECT_TRUE(validate(thigh).empty());
  EXPECT_TRUE(one_problem(validate_parts(thigh, 0.3), "masses[1].position", "[0, 0.3] m"));
}

TEST(ValidateLimb, NumbersOnlyForTheSimulation) {
  Limb l = test::sys_h();
  l.thigh.masses[0].mass = -1e-9;          // a design on its bound, up to round-off
  l.shank.masses[1].position = 0.5 + 1e-16;
  EXPECT_TRUE(validate_numbers(l).empty()) << text(validate_numbers(l));
  l.shank.masses[1].position = kNaN;
  EXPECT_TRUE(one_problem(validate_numbers(l), "shank.masses[1].position", "finite"));
  l = test::sys_h();
  l.thigh.length = 0.0;
  EXPECT_TRUE(one_problem(validate_numbers(l), "thigh.length", "> 0"));
}

TEST(ValidateLimb, ConesAndAnthropometry) {
  const TruncatedCone cone{0.4, 0.06, 0.04, 1062};
  EXPECT_TRUE(validate(cone).empty());
  TruncatedCone c = cone;
  c.length = 0.0;
  EXPECT_TRUE(one_problem(validate(c), "length", "must be > 0 m"));
  c = cone;
  c.radius_proximal = -0.01;
  EXPECT_TRUE(one_problem(validate(c), "radius_proximal", "must be >= 0 m"));
  c = cone;
  c.radius_distal = -0.01;
  EXPECT_TRUE(one_problem(validate(c), "radius_distal", "must be >= 0 m"));
  c = cone;
  c.density = 0.0;
  EXPECT_TRUE(one_problem(validate(c), "density", "must be > 0 kg/m^3"));

  const AnthropometrySpec spec{"winter2009", 75.0, 0.44, 0.43, true};
  EXPECT_TRUE(validate(spec).empty());
  AnthropometrySpec s = spec;
  s.body_mass = 600.0;
  EXPECT_TRUE(one_problem(validate(s), "body_mass", "must be a body mass in (0, 500) kg; got 600"));
  s = spec;
  s.thigh_length = 0.0;
  EXPECT_TRUE(one_problem(validate(s), "thigh_length", "a segment length in (0, 1.5) m"));
  s = spec;
  s.shank_length = 2.0;
  EXPECT_TRUE(one_problem(validate(s), "shank_length", "got 2"));
}

// ---- Scenarios (sim/validate.hpp)

Scenario scenario_with_every_part() {
  Scenario sc;
  sc.initial = {-0.349066, 0.698132, 0.5, 0.0};
  sc.duration = 1.5;
  sc.surfaces = {make_wall(0.3), make_ground(-1.2, 0.5), make_wall(-0.8, 1.0, KneeImpact::impulse)};
  sc.torques = {{0.0, 1.0, 0.0}, {0.5, 0.0, 0.2}};
  return sc;
}

TEST(ValidateScenario, DefaultsAndTheVerificationScenariosAreValid) {
  EXPECT_TRUE(validate(Scenario{}).empty());
  EXPECT_TRUE(validate(scenario_with_every_part()).empty()) << text(validate(scenario_with_every_part()));
  for (const Scenario& sc : default_verify_scenarios()) EXPECT_TRUE(validate(sc).empty());
}

TEST(ValidateScenario, OneCasePerRule) {
  const auto with = [](auto edit) {
    Scenario sc = scenario_with_every_part();
    edit(sc);
    return validate(sc);
  };
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.initial.hip = kNaN; }), "initial.hip", "finite"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.initial.hip_rate = kInf; }),
                          "initial.hip_rate", "finite"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.initial.knee_rate = kNaN; }),
                          "initial.knee_rate", "finite"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.initial.knee = -0.1; }), "initial.knee",
                          "must be >= 0 rad with knee_lock on"));
  EXPECT_TRUE(with([](Scenario& s) {
                s.initial.knee = -0.1;
                s.knee_lock = false;
              }).empty());
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.duration = -1.0; }), "duration",
                          "must be > 0 s; got -1"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.duration = kInf; }), "duration", "finite"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.sample_interval = 0.0; }), "sample_interval",
                          "must be > 0 s"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.sample_interval = 1e-8; }), "sample_interval",
                          "samples over the duration, more than the"));
  // The cap is a memory budget: just under it is accepted, just over refused.
  EXPECT_TRUE(with([](Scenario& s) {
                s.duration = 1.0;
                s.sample_interval = 1.0 / static_cast<double>(kMaxSamples - 2);
              }).empty());
  EXPECT_TRUE(one_problem(with([](Scenario& s) {
                            s.duration = 1.0;
                            s.sample_interval = 1.0 / static_cast<double>(kMaxSamples);
                          }),
                          "sample_interval", "MiB in all) a simulation holds"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.gravity = -9.81; }), "gravity",
                          "must be >= 0 m/s^2; got -9.81"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.tolerance.relative = 0.0; }),
                          "tolerance.relative", "must lie in [1e-15, 1); got 0"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.tolerance.absolute = 1.0; }),
                          "tolerance.absolute", "[1e-15, 1)"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.stop.after_events = -1; }),
                          "stop.after_events", "must be a count in [0, 10^6] (0 = never); got -1"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.max_events = 0; }), "max_events",
                          "must be a count in [1, 10^6]; got 0"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.max_step = 0.0; }), "max_step", "> 0 s"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.torques[1].t = 0.0; }), "torques[1].t",
                          "must be greater than the previous knot's 0 s; got 0"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.torques[0].hip = kNaN; }), "torques[0].hip",
                          "finite"));
  EXPECT_TRUE(one_problem(with([](Scenario& s) { s.torques[1].knee = kInf; }), "torques[1].knee",
                          "finite"));
}

TEST(ValidateScenario, SurfacesNamedAsTheirJsonKeys) {
  const auto with = [](Surface s) {
    Scenario sc = scenario_with_every_part();
    sc.surfaces[1] = s;
    return validate(sc);
  };
  Surface s = make_wall(0.3);
  s.restitution = 1.5;
  EXPECT_TRUE(one_problem(with(s), "surfaces[1].restitution", "must lie in [0, 1]; got 1.5"));
  EXPECT_TRUE(one_problem(with(make_wall(0.0)), "surfaces[1].x",
                          "must not be 0: the wall would pass through the hip"));
  EXPECT_TRUE(one_problem(with(make_ground(0.5)), "surfaces[1].y",
                          "must be < 0 m (below the hip); got 0.5"));
  s = make_wall(kNaN);
  EXPECT_TRUE(one_problem(with(s), "surfaces[1].x", "finite"));
  Surface h;
  h.kind = SurfaceKind::half_plane;
  h.point = Vec2(0.0, -1.0);
  h.normal = Vec2(0.0, -1.0);  // out of the obstacle away from the hip
  EXPECT_TRUE(one_problem(with(h), "surfaces[1].point",
                          "the hip must lie on the free side of the boundary"));
  h.normal = Vec2(0.0, 2.0);
  EXPECT_TRUE(one_problem(with(h), "surfaces[1].normal", "must be a unit vector; got (0, 2)"));
  s = make_wall(0.3);
  s.normal = Vec2(1.0, 0.0);  // pointing into the obstacle, away from the hip
  EXPECT_TRUE(one_problem(with(s), "surfaces[1].normal", "must point out of the obstacle"));
  s.normal = Vec2(-0.6, 0.8);
  EXPECT_TRUE(one_problem(with(s), "surfaces[1].normal", "a wall's must be horizontal"));
  s = make_ground(-1.0);
  s.normal = Vec2(0.6, 0.8);
  EXPECT_TRUE(one_problem(with(s), "surfaces[1].normal", "a ground's must be (0, 1)"));
}

// ---- Verification options (verify/validate.hpp)

TEST(ValidateVerifyOptions, OneCasePerRule) {
  VerifyOptions o;
  o.scenarios = default_verify_scenarios();
  EXPECT_TRUE(validate(o).empty());
  VerifyOptions v = o;
  v.scenarios.clear();
  EXPECT_TRUE(one_problem(validate(v), "scenarios", "at least one scenario"));
  v = o;
  v.scenarios[1].duration = 0.0;
  EXPECT_TRUE(one_problem(validate(v), "scenarios[1].duration", "must be > 0 s"));
  v = o;
  v.thresholds.angle = 0.0;
  EXPECT_TRUE(one_problem(validate(v), "thresholds.angle", "must be > 0; got 0"));
  v = o;
  v.thresholds.force = -1.0;
  EXPECT_TRUE(one_problem(validate(v), "thresholds.force", "> 0"));
  v = o;
  v.thresholds.event_time = kNaN;
  EXPECT_TRUE(one_problem(validate(v), "thresholds.event_time", "finite"));
  v = o;
  v.threads = -2;
  EXPECT_TRUE(one_problem(validate(v), "threads", "must be >= 0 (0 = all cores); got -2"));
}

// ---- Entry checks

TEST(EntryChecks, SimulateRefusesAnInvalidScenarioOrLimb) {
  Scenario sc = scenario_with_every_part();
  sc.duration = -1.0;
  EXPECT_TRUE(one_problem(refused([&] { simulate(test::sys_h(), sc, DynamicsPath::bodies); },
                                  "simulate"),
                          "scenario.duration", "must be > 0 s; got -1"));
  const SwingSystem sys = swing_system(test::sys_h(), sc.gravity, DynamicsPath::coefficients);
  SimWorkspace ws;
  SimResult r;
  EXPECT_TRUE(one_problem(refused([&] { simulate(sys, sc, ws, r); }, "simulate"),
                          "scenario.duration", "> 0 s"));
  Limb bad = test::sys_h();
  bad.shank.length = 0.0;
  EXPECT_TRUE(one_problem(refused([&] { simulate(bad, scenario_with_every_part(), DynamicsPath::bodies); },
                                  "simulate"),
                          "limb.shank.length", "> 0 m"));
  // A start hyperextended with the lock on is bad input, not a status.
  sc = scenario_with_every_part();
  sc.initial.knee = -0.2;
  EXPECT_TRUE(one_problem(refused([&] { simulate(sys, sc, ws, r); }, "simulate"),
                          "scenario.initial.knee", ">= 0 rad"));
}

TEST(EntryChecks, SimulateRefusesASystemWhoseModelsDisagreeOnGravity) {
  SwingSystem sys = swing_system(test::sys_h(), 9.81, DynamicsPath::bodies);
  sys.body_model.gravity = 1.62;
  SimWorkspace ws;
  SimResult r;
  const auto ps = refused([&] { simulate(sys, scenario_with_every_part(), ws, r); }, "simulate");
  EXPECT_TRUE(one_problem(ps, "system", "9.81 m/s^2 (coefficients) and 1.62 m/s^2 (bodies)"));
}

TEST(EntryChecks, VerificationRefusesInvalidArguments) {
  VerifyOptions o;
  o.scenarios = default_verify_scenarios();
  const auto runs = simulate_reference(test::sys_h(), o);
  ASSERT_EQ(runs.size(), 2u);
  const std::vector<Limb> designs{test::sys_h()};
  EXPECT_TRUE(one_problem(
      refused([&] { verify_designs(designs, {runs[0]}, MatchLevel::kinematic, o); },
              "verify_designs"),
      "reference_runs", "one run per scenario (2); got 1"));
  std::vector<Limb> bad = {test::sys_h(), test::sys_h()};
  bad[1].thigh.masses[0].mass = kNaN;
  EXPECT_TRUE(one_problem(
      refused([&] { verify_designs(bad, runs, MatchLevel::kinematic, o); }, "verify_designs"),
      "designs[1].thigh.masses[0].mass", "finite"));
  VerifyOptions v = o;
  v.thresholds.angle = 0.0;
  EXPECT_TRUE(one_problem(
      refused([&] { verify_designs(designs, runs, MatchLevel::kinematic, v); }, "verify_designs"),
      "verify.thresholds.angle", "> 0"));
  v = o;
  v.scenarios[0].max_step = 0.0;
  EXPECT_TRUE(one_problem(refused([&] { simulate_reference(test::sys_h(), v); },
                                  "simulate_reference"),
                          "verify.scenarios[0].max_step", "> 0 s"));
  Limb ref = test::sys_h();
  ref.thigh.length = kNaN;
  EXPECT_TRUE(one_problem(refused([&] { simulate_reference(ref, o); }, "simulate_reference"),
                          "reference.thigh.length", "finite"));
}

}  // namespace
}  // namespace limbmatch
