// The hybrid swing simulator against laws of physics and closed forms.
#include "limbmatch/sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>

#include <boost/math/special_functions/ellint_1.hpp>
#include <gtest/gtest.h>

#include "limbmatch/dynamics/modes.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

// Sys H from toe-off with an inelastic wall at lambda = 0.3 m (problems/sys_h_swing.json).
Scenario toe_off(double restitution = 0.0, KneeImpact knee = KneeImpact::rigid) {
  Scenario sc = test::toe_off_scenario();
  sc.surfaces = {make_wall(0.3, restitution, knee)};
  return sc;
}

const Event* first_event(const SimResult& r, EventKind kind) {
  for (const Event& e : r.events)
    if (e.kind == kind) return &e;
  return nullptr;
}

Vec2 q_of(const SwingState& s) { return {s.theta1, s.phi}; }
Vec2 qd_of(const SwingState& s) { return {s.theta1_rate, s.phi_rate}; }

// The straight leg's pendulum constants from the bodies, by the test itself:
// first and second moments about the hip of every mass on the straight leg.
struct StraightLeg {
  double first = 0.0, second = 0.0;
};
StraightLeg straight_leg(const Limb& limb) {
  StraightLeg s;
  for (const auto& p : limb.thigh.masses) {
    s.first += p.mass * p.position;
    s.second += p.mass * p.position * p.position;
  }
  for (const auto& p : limb.shank.masses) {
    const double r = limb.thigh.length + p.position;
    s.first += p.mass * r;
    s.second += p.mass * r * r;
  }
  return s;
}

double max_relative_energy_drift(const SimResult& r) {
  double drift = 0.0;
  const double e0 = r.samples.front().energy;
  for (const Sample& s : r.samples) drift = std::max(drift, std::abs(s.energy - e0) / std::abs(e0));
  return drift;
}

TEST(Simulate, FreeSwingConservesEnergyOver20Seconds) {
  for (const auto path : {DynamicsPath::coefficients, DynamicsPath::bodies}) {
    // Paper 1's Fig. 3 and Fig. 4 starts at the default tolerance; a large
    // chaotic swing (1.2 rad, whose |E0| is small against the well depth)
    // needs a tighter one for the same relative drift.
    for (const auto& [angle, tol] : {std::pair{5.0 * M_PI / 100.0, 1e-10},
                                     std::pair{5.0 * M_PI / 36.0, 1e-10}, std::pair{1.2, 1e-12}}) {
      Scenario sc;
      sc.initial = {angle, 0.0, 0.1, 0.0};
      sc.duration = 20.0;
      sc.gravity = 9.8;
      sc.knee_lock = false;
      sc.tolerance = {tol, tol};
      const SimResult r = simulate(test::dantchev_table1(), sc, path);
      ASSERT_EQ(r.status, SimStatus::completed) << r.message;
      EXPECT_EQ(r.samples.size(), 2001u);
      EXPECT_LT(max_relative_energy_drift(r), 1e-9) << "start " << angle;
    }
  }
}

TEST(Simulate, TheThreeSteppersAgree) {
  Scenario sc = toe_off(0.5);
  sc.stepper = StepperKind::dop853;
  const SimResult a = simulate(test::sys_h(), sc, DynamicsPath::coefficients);
  for (const auto other : {StepperKind::dopri5, StepperKind::bulirsch_stoer}) {
    sc.stepper = other;
    const SimResult b = simulate(test::sys_h(), sc, DynamicsPath::coefficients);
    ASSERT_EQ(a.events.size(), b.events.size()) << to_string(other);
    // All integrate to 1e-10 through the same events: 1e-8 rad allows for the
    // event times' ~1e-11 s errors multiplied by the impacts' rate jumps.
    for (std::size_t i = 0; i < a.events.size(); ++i) {
      EXPECT_EQ(a.events[i].kind, b.events[i].kind);
      EXPECT_NEAR(a.events[i].t, b.events[i].t, 1e-8);
    }
    ASSERT_EQ(a.samples.size(), b.samples.size());
    for (std::size_t i = 0; i < a.samples.size(); ++i)
      EXPECT_NEAR(a.samples[i].state.theta1, b.samples[i].state.theta1, 1e-8);
  }
}

// A kinematic twin of Sys H whose locked leg swings back through the
// vertical exactly where the unlock rule releases the knee (theta1 = 0 to
// the last bit): there the free kappa'' is exactly 0 while the unlock rule's
// is a round-off positive, and the knee must stay released instead of
// locking and unlocking until the event cap.
TEST(Simulate, AReleasedKneeIsNotRelockedAtTheSameInstant) {
  Limb twin;
  twin.thigh = {0.6, {{4.000000000000014, 0.05}, {6.125000000000001, 0.4}}, {}};
  twin.shank = {0.5, {{0.7500000000000008, 0.2}, {1.999999999999998, 0.25}}, {}};
  Scenario sc = test::toe_off_scenario();
  sc.duration = 1.5;
  sc.sample_interval = 0.005;
  for (const auto stepper : {StepperKind::dop853, StepperKind::dopri5}) {
    sc.stepper = stepper;
    const SimResult r = simulate(twin, sc, DynamicsPath::bodies);
    ASSERT_EQ(r.status, SimStatus::completed) << to_string(stepper) << ": " << r.message;
    ASSERT_EQ(r.events.size(), 5u) << to_string(stepper);
    EXPECT_EQ(r.events[4].kind, EventKind::knee_unlock);
    EXPECT_NEAR(r.events[4].t, 0.88242111645, 1e-10);
  }
}

TEST(Simulate, KneeLockConservesHipAngularMomentumAndLosesEnergy) {
  Scenario sc = toe_off();
  sc.surfaces.clear();
  for (const auto path : {DynamicsPath::coefficients, DynamicsPath::bodies}) {
    const SimResult r = simulate(test::sys_h(), sc, path);
    const BodyModel bm = body_model(test::sys_h(), sc.gravity);
    int locks = 0;
    for (const Event& e : r.events) {
      if (e.kind != EventKind::knee_lock) continue;
      ++locks;
      const double h0 = body_hip_angular_momentum(bm, q_of(e.before), qd_of(e.before));
      const double h1 = body_hip_angular_momentum(bm, q_of(e.after), qd_of(e.after));
      EXPECT_NEAR(h1, h0, 1e-12 * std::abs(h0));  // one division: round-off
      EXPECT_GT(e.energy_lost(), 0.0);
      EXPECT_NEAR(e.energy_before - e.energy_after,
                  body_energy(bm, q_of(e.before), qd_of(e.before)) -
                      body_energy(bm, q_of(e.after), qd_of(e.after)),
                  1e-10);
      EXPECT_NEAR(e.before.knee(), 0.0, 1e-10);  // located at full extension
      EXPECT_EQ(e.after.knee(), 0.0);
      EXPECT_EQ(e.after.knee_rate(), 0.0);
    }
    EXPECT_GE(locks, 2);
  }
}

// A knee reaching full extension while the stop cannot hold it records the
// lock impact and the release at the same instant (Sys H's first extension
// happens with the thigh behind the hip, where the free knee flexes).
TEST(Simulate, LockAndReleaseAtTheSameInstant) {
  const SimResult r = simulate(test::sys_h(), toe_off(), DynamicsPath::bodies);
  ASSERT_GE(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].kind, EventKind::knee_lock);
  EXPECT_EQ(r.events[1].kind, EventKind::knee_unlock);
  EXPECT_EQ(r.events[0].t, r.events[1].t);
  const SwingModel m = swing_model(test::sys_h());
  EXPECT_GT(unlock_knee_acceleration(m, r.events[1].after.theta1, r.events[1].after.theta1_rate),
            0.0);
}

TEST(Simulate, ElasticContactConservesEnergy) {
  for (const bool lock : {false, true}) {
    Scenario sc;
    sc.initial = {-0.4, lock ? 0.0 : 0.3, 2.0, 0.0};
    // The straight Sys H leg is held by its stop only in front of the hip.
    if (lock) sc.initial = {0.05, 0.0, 2.0, 0.0};
    sc.knee_lock = lock;
    sc.duration = 3.0;
    sc.surfaces = {make_wall(0.3, 1.0)};
    const SimResult r = simulate(test::sys_h(), sc, DynamicsPath::bodies);
    const Event* c = first_event(r, EventKind::contact);
    ASSERT_NE(c, nullptr) << "lock " << lock;
    EXPECT_EQ(c->locked_before, lock);
    EXPECT_NEAR(c->energy_lost(), 0.0, 1e-12 * std::abs(c->energy_before));
    // Foot normal velocity reverses: the wall's normal is -x.
    const SwingModel m = swing_model(test::sys_h());
    const double vb = (foot_jacobian(m, q_of(c->before)) * qd_of(c->before)).x();
    const double va = (foot_jacobian(m, q_of(c->after)) * qd_of(c->after)).x();
    EXPECT_GT(vb, 0.0);
    EXPECT_NEAR(va, -vb, 1e-12 * vb);
    if (!lock) {
      EXPECT_LT(max_relative_energy_drift(r), 1e-9);
    }
  }
}

TEST(Simulate, InelasticContactStopsALockedLeg) {
  const SimResult r = simulate(test::sys_h(), toe_off(0.0), DynamicsPath::bodies);
  const Event* c = first_event(r, EventKind::contact);
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->locked_before);
  EXPECT_TRUE(c->locked_after);
  EXPECT_EQ(c->after.theta1_rate, 0.0);
  EXPECT_EQ(c->after.phi_rate, 0.0);
  EXPECT_NEAR(c->energy_lost(), c->energy_before - energy(swing_model(test::sys_h()),
                                                          q_of(c->before), Vec2::Zero()),
              1e-12);
  // Foot at the wall: x = lambda to the event tolerance times the foot speed.
  EXPECT_NEAR(1.1 * std::sin(c->before.theta1), 0.3, 1e-11);
  // Gravity then swings it back from the wall.
  EXPECT_EQ(r.status, SimStatus::completed);
}

// docs/model.md "Foot contact": an impulse that stops a straight leg swinging
// forward into an obstacle flexes its knee; with "impulse" the stop lets go.
TEST(Simulate, ImpulseKneeUnlocksOnAFrontalImpact) {
  const SimResult r = simulate(test::sys_h(), toe_off(0.0, KneeImpact::impulse),
                               DynamicsPath::bodies);
  const Event* c = first_event(r, EventKind::contact);
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->locked_before);
  EXPECT_FALSE(c->locked_after);
  EXPECT_GT(c->after.knee_rate(), 0.0);
  const auto next = static_cast<std::size_t>(c - r.events.data()) + 1;
  ASSERT_LT(next, r.events.size());
  EXPECT_EQ(r.events[next].kind, EventKind::knee_unlock);
  EXPECT_EQ(r.events[next].t, c->t);
  // Perfectly inelastic: the foot's normal velocity is zero after the impact.
  const SwingModel m = swing_model(test::sys_h());
  EXPECT_NEAR((foot_jacobian(m, q_of(c->after)) * qd_of(c->after)).x(), 0.0, 1e-12);
}

// A straight leg released from rest at theta0 reaches the ground line through
// its foot at theta_c after t = (K(k) - F(psi_c, k)) / omega,
// k = sin(theta0 / 2), sin(theta_c / 2) = k sin(psi_c).
TEST(Simulate, ContactTimeMatchesTheEllipticIntegral) {
  const Limb limb = test::sys_h();
  const StraightLeg leg = straight_leg(limb);
  const double g = 9.81, omega = std::sqrt(g * leg.first / leg.second);
  const double theta0 = 0.6, theta_c = 0.25, h = 1.1;
  const double k = std::sin(theta0 / 2.0);
  const double psi_c = std::asin(std::sin(theta_c / 2.0) / k);
  const double t_exact = (boost::math::ellint_1(k) - boost::math::ellint_1(k, psi_c)) / omega;
  Scenario sc;
  sc.initial = {theta0, 0.0, 0.0, 0.0};
  sc.duration = 2.0;
  sc.surfaces = {make_ground(-h * std::cos(theta_c))};
  sc.stop.first_contact = true;
  for (const auto path : {DynamicsPath::coefficients, DynamicsPath::bodies}) {
    for (const auto stepper :
         {StepperKind::dop853, StepperKind::dopri5, StepperKind::bulirsch_stoer}) {
      sc.stepper = stepper;
      const SimResult r = simulate(limb, sc, path);
      ASSERT_EQ(r.status, SimStatus::first_contact) << r.message;
      // Locked from the start (a knee_lock at t = 0 with nothing to absorb).
      ASSERT_EQ(r.events.size(), 2u);
      EXPECT_EQ(r.events[0].kind, EventKind::knee_lock);
      EXPECT_NEAR(r.events[0].energy_lost(), 0.0, 1e-12);
      const Event& c = r.events[1];
      EXPECT_EQ(c.kind, EventKind::contact);
      // Location is 1e-12 s on the interpolant, whose own error at tolerance
      // 1e-10 is ~1e-11 s (DEPENDENCIES.md); measured: 3e-12 s (dopri5),
      // 5e-14 s (Bulirsch-Stoer).
      EXPECT_NEAR(c.t, t_exact, 2e-11) << to_string(stepper) << " " << c.t - t_exact;
      EXPECT_NEAR(r.end_time, c.t, 0.0);
    }
  }
}

// A locked leg rising to an exactly known amplitude: a wall 1e-8 m inside the
// top of the arc is found (a grazing contact inside one step), one 1e-8 m
// beyond it is not.
TEST(Simulate, GrazingContactIsFound) {
  const Limb limb = test::sys_h();
  const StraightLeg leg = straight_leg(limb);
  const double g = 9.81, w2 = g * leg.first / leg.second;
  const double theta0 = 0.05, rate0 = 1.0;
  const double theta_max = std::acos(std::cos(theta0) - rate0 * rate0 / (2.0 * w2));
  const double x_max = 1.1 * std::sin(theta_max);
  for (const double depth : {1e-8, -1e-8}) {
    Scenario sc;
    sc.initial = {theta0, 0.0, rate0, 0.0};
    sc.duration = 1.0;
    sc.max_step = 0.05;
    sc.surfaces = {make_wall(x_max - depth, 0.0)};
    const SimResult r = simulate(limb, sc, DynamicsPath::coefficients);
    EXPECT_EQ(first_event(r, EventKind::contact) != nullptr, depth > 0.0) << depth;
  }
}

// Two kinematically equivalent limbs (equal a, b, d, e, f, h, different masses)
// simulated on the body path move alike through lock and contact events; their
// joint forces differ. A fully equivalent limb (each link one segment with the
// same M, S, J) loads the joints alike too.
TEST(Simulate, EquivalentLimbsSwingAlikeOnTheBodyPath) {
  const Limb ref = test::sys_h();
  const Limb kin = test::kinematic_twin(coefficients(ref), 0.6, 0.5, 0.3, 0.5, 0.2, 0.45);
  for (const Link* l : {&kin.thigh, &kin.shank})
    for (const auto& p : l->masses) ASSERT_GT(p.mass, 0.0);
  Limb full;
  for (int i = 0; i < 2; ++i) {
    const Link& src = i == 0 ? ref.thigh : ref.shank;
    const LinkMoments m = moments(src);
    Link link{src.length, {}, {segment_from_proximal_inertia(m.mass, m.first / m.mass, m.second)}};
    (i == 0 ? full.thigh : full.shank) = link;
  }
  const Coefficients cr = coefficients(ref), ck = coefficients(kin);
  ASSERT_GT(std::abs(ck.k - cr.k), 0.5);  // physically different

  const Scenario sc = toe_off(0.5);
  const SimResult a = simulate(ref, sc, DynamicsPath::bodies);
  const SimResult b = simulate(kin, sc, DynamicsPath::bodies);
  const SimResult c = simulate(full, sc, DynamicsPath::bodies);
  ASSERT_GE(a.events.size(), 3u);
  ASSERT_NE(first_event(a, EventKind::contact), nullptr);
  for (const SimResult* o : {&b, &c}) {
    ASSERT_EQ(o->events.size(), a.events.size());
    for (std::size_t i = 0; i < a.events.size(); ++i) {
      EXPECT_EQ(o->events[i].kind, a.events[i].kind);
      EXPECT_NEAR(o->events[i].t, a.events[i].t, 1e-9);
    }
    ASSERT_EQ(o->samples.size(), a.samples.size());
  }
  double angle_kin = 0.0, angle_full = 0.0, force_kin = 0.0, force_full = 0.0, force_scale = 0.0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const Sample &sa = a.samples[i], &sb = b.samples[i], &sc2 = c.samples[i];
    angle_kin = std::max({angle_kin, std::abs(sa.state.theta1 - sb.state.theta1),
                          std::abs(sa.state.phi - sb.state.phi)});
    angle_full = std::max({angle_full, std::abs(sa.state.theta1 - sc2.state.theta1),
                           std::abs(sa.state.phi - sc2.state.phi)});
    force_kin = std::max({force_kin, (sa.forces.hip - sb.forces.hip).norm(),
                          (sa.forces.knee - sb.forces.knee).norm()});
    force_full = std::max({force_full, (sa.forces.hip - sc2.forces.hip).norm(),
                           (sa.forces.knee - sc2.forces.knee).norm()});
    force_scale = std::max(force_scale, sa.forces.hip.norm());
  }
  EXPECT_LE(angle_kin, 1e-8);
  EXPECT_LE(angle_full, 1e-8);
  EXPECT_GT(force_kin, 1.0);  // N: the masses differ by more than 0.5 kg
  // Angles agree to ~1e-10: forces, O(100 N) per rad/s^2, agree to ~1e-6 N.
  EXPECT_LE(force_full, 1e-7 * force_scale);
}

TEST(Simulate, BothPathsAgreeOnOneLimb) {
  const Scenario sc = toe_off(0.5);
  const SimResult a = simulate(test::sys_h(), sc, DynamicsPath::coefficients);
  const SimResult b = simulate(test::sys_h(), sc, DynamicsPath::bodies);
  ASSERT_EQ(a.events.size(), b.events.size());
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_NEAR(a.samples[i].state.theta1, b.samples[i].state.theta1, 1e-9);
    EXPECT_NEAR(a.samples[i].energy, b.samples[i].energy, 1e-8);
    EXPECT_NEAR((a.samples[i].forces.knee - b.samples[i].forces.knee).norm(), 0.0, 1e-6);
  }
}

// Small oscillations along each normal mode: the period from the zero
// crossings of theta1. Amplitude 1e-3 rad shifts the period by ~1e-7
// relative (the pendulum's A^2/16); crossings by linear interpolation of
// 1e-3 s samples where the motion is nearly linear: error ~1e-9 s.
TEST(Simulate, SmallOscillationsHaveTheNormalModePeriods) {
  const Limb limb = test::dantchev_table1();
  const auto modes = normal_modes(coefficients(limb), 9.81);
  for (const NormalMode& mode : modes) {
    Scenario sc;
    const double A = 1e-3;
    sc.initial = {A, A - A * mode.shape[1], 0.0, 0.0};
    sc.knee_lock = false;
    sc.duration = 6.0 * mode.period;
    sc.sample_interval = 1e-3;
    const SimResult r = simulate(limb, sc, DynamicsPath::bodies);
    ASSERT_EQ(r.status, SimStatus::completed);
    std::vector<double> crossings;
    for (std::size_t i = 1; i < r.samples.size(); ++i) {
      const double y0 = r.samples[i - 1].state.theta1, y1 = r.samples[i].state.theta1;
      if ((y0 < 0.0) != (y1 < 0.0))
        crossings.push_back(r.samples[i - 1].t + (r.samples[i].t - r.samples[i - 1].t) * y0 / (y0 - y1));
    }
    ASSERT_GE(crossings.size(), 10u);
    const double period = 2.0 * (crossings.back() - crossings.front()) /
                          static_cast<double>(crossings.size() - 1);
    EXPECT_NEAR(period, mode.period, 1e-4 * mode.period) << "omega " << mode.omega;
  }
}

TEST(Simulate, HipTorqueDoesWorkOnTheLeg) {
  Scenario sc;
  sc.initial = {0.2, 0.3, 0.0, 0.0};
  sc.knee_lock = false;
  sc.duration = 2.0;
  sc.torques = {{0.0, 3.0, 0.0}};  // constant 3 N m at the hip
  const SimResult r = simulate(test::sys_h(), sc, DynamicsPath::bodies);
  ASSERT_EQ(r.status, SimStatus::completed);
  // E(t) - E(0) = tau (theta1(t) - theta1(0)); integration error ~1e-10 relative.
  for (const Sample& s : r.samples)
    EXPECT_NEAR(s.energy - r.samples[0].energy, 3.0 * (s.state.theta1 - 0.2), 1e-8);
  EXPECT_GT(std::abs(r.samples.back().energy - r.samples[0].energy), 0.1);
}

TEST(Simulate, TorqueTableInterpolatesLinearly) {
  const std::vector<TorqueKnot> table = {{0.0, 1.0, -2.0}, {1.0, 3.0, 0.0}, {3.0, 3.0, 4.0}};
  EXPECT_DOUBLE_EQ(torques_at(table, -1.0).hip, 1.0);
  EXPECT_DOUBLE_EQ(torques_at(table, 0.5).hip, 2.0);
  EXPECT_DOUBLE_EQ(torques_at(table, 0.5).knee, -1.0);
  EXPECT_DOUBLE_EQ(torques_at(table, 2.0).knee, 2.0);
  EXPECT_DOUBLE_EQ(torques_at(table, 9.0).knee, 4.0);
  EXPECT_DOUBLE_EQ(torques_at({}, 1.0).hip, 0.0);
}

// A straight leg bouncing on a ground line below its rest: with restitution
// the bounces accumulate (Zeno) and the cap ends the run, reported; without,
// the foot stays pressed and the run ends with that reason.
TEST(Simulate, ChatteringHitsTheEventCapAndRestingContactIsReported) {
  Scenario sc;
  sc.initial = {0.3, 0.0, 0.0, 0.0};
  sc.duration = 10.0;
  sc.surfaces = {make_ground(-1.1 * std::cos(0.1), 0.8)};
  sc.max_events = 40;
  SimResult r = simulate(test::sys_h(), sc, DynamicsPath::coefficients);
  EXPECT_EQ(r.status, SimStatus::event_cap) << r.message;
  EXPECT_EQ(r.events.size(), 40u);
  EXPECT_LT(r.end_time, 10.0);
  sc.surfaces[0].restitution = 0.0;
  r = simulate(test::sys_h(), sc, DynamicsPath::coefficients);
  EXPECT_EQ(r.status, SimStatus::resting_contact) << r.message;
  EXPECT_EQ(r.events.back().kind, EventKind::contact);
}

TEST(Simulate, StopsAfterTheRequestedEvents) {
  Scenario sc = toe_off(0.5);
  sc.stop.after_events = 3;
  const SimResult r = simulate(test::sys_h(), sc, DynamicsPath::bodies);
  EXPECT_EQ(r.status, SimStatus::event_count);
  EXPECT_GE(r.events.size(), 3u);
  EXPECT_EQ(r.end_time, r.events.back().t);
  EXPECT_LE(r.samples.back().t, r.end_time);
}

TEST(Simulate, FootStartingInsideASurfaceIsReported) {
  Scenario sc = toe_off();
  sc.surfaces = {make_wall(-0.1)};  // the toe-off foot is at x = -0.55 m
  const SimResult r = simulate(test::sys_h(), sc, DynamicsPath::bodies);
  EXPECT_EQ(r.status, SimStatus::invalid_initial_state);
}

TEST(Simulate, AReusedWorkspaceGivesIdenticalResults) {
  const SwingSystem sys = swing_system(test::sys_h(), 9.81, DynamicsPath::bodies);
  SimWorkspace ws;
  SimResult first, other, again;
  simulate(sys, toe_off(0.5), ws, first);
  Scenario sc2 = toe_off(1.0);
  sc2.stepper = StepperKind::bulirsch_stoer;
  simulate(sys, sc2, ws, other);
  simulate(sys, toe_off(0.5), ws, again);
  ASSERT_EQ(first.samples.size(), again.samples.size());
  ASSERT_EQ(first.events.size(), again.events.size());
  EXPECT_EQ(first.rhs_evaluations, again.rhs_evaluations);
  for (std::size_t i = 0; i < first.samples.size(); ++i) {
    EXPECT_EQ(first.samples[i].state.theta1, again.samples[i].state.theta1);
    EXPECT_EQ(first.samples[i].forces.hip, again.samples[i].forces.hip);
  }
  for (std::size_t i = 0; i < first.events.size(); ++i)
    EXPECT_EQ(first.events[i].t, again.events[i].t);
}

}  // namespace
}  // namespace limbmatch

// Every heap allocation of this test program is counted, so that a repeated
// simulation on a warm workspace can be shown to allocate nothing.
namespace {
std::size_t g_allocations = 0;
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// Not inlined, so that GCC does not pair the replaced new with free().
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace limbmatch {
namespace {

// DOP853 and Odeint's Dormand-Prince. (Odeint 1.74's Bulirsch-Stoer
// allocates two small vectors inside every step attempt: outside limbmatch's
// control.)
TEST(Simulate, AWarmWorkspaceDoesNotAllocate) {
  for (const auto& [path, stepper] : {std::pair{DynamicsPath::coefficients, StepperKind::dop853},
                                     std::pair{DynamicsPath::bodies, StepperKind::dop853},
                                     std::pair{DynamicsPath::bodies, StepperKind::dopri5}}) {
    Scenario sc = toe_off(0.5);
    sc.stepper = stepper;
    const SwingSystem sys = swing_system(test::sys_h(), sc.gravity, path);
    SimWorkspace ws;
    SimResult r;
    simulate(sys, sc, ws, r);
    const std::size_t before = g_allocations;
    simulate(sys, sc, ws, r);
    EXPECT_EQ(g_allocations - before, 0u);
    EXPECT_EQ(r.status, SimStatus::completed);
    EXPECT_GE(r.events.size(), 3u);
  }
}

// The scenario's gravity is the one that counts: a system built for another
// is refused at entry, naming both values.
TEST(Simulate, GravityOfSystemAndScenarioMustAgree) {
  const SwingSystem sys = swing_system(test::sys_h(), 9.8, DynamicsPath::bodies);
  SimWorkspace ws;
  SimResult r;
  try {
    simulate(sys, toe_off(), ws, r);  // the scenario says 9.81
    FAIL() << "a system built for 9.8 m/s^2 ran a 9.81 m/s^2 scenario";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u) << e.what();
    EXPECT_EQ(e.source(), "simulate");
    EXPECT_EQ(e.problems()[0].path, "scenario.gravity");
    EXPECT_NE(e.problems()[0].reason.find("9.81"), std::string::npos) << e.what();
    EXPECT_NE(e.problems()[0].reason.find("9.8 m/s^2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace limbmatch

namespace limbmatch {
namespace {

// Once a hang: `max_step: 1e-300` stepped for ever. The step budget ends it.
TEST(SimulateBounds, MaxStepOf1e300EndsWithTheStepBudget) {
  Scenario sc = test::toe_off_scenario();
  sc.max_step = 1e-300;
  sc.max_steps = 10000;
  const SimResult r = simulate(test::sys_h(), sc, DynamicsPath::bodies);
  EXPECT_EQ(r.status, SimStatus::step_budget) << r.message;
  EXPECT_EQ(r.steps, 10000);
  EXPECT_NE(r.message.find("max_steps"), std::string::npos) << r.message;
  EXPECT_EQ(std::string(to_string(r.status)), "step_budget");
}

// Once hangs: a gravity of 1e308 and a knee rate of 1e308 gave a NaN starting
// step, which DOP853's underflow test let through, looping for ever.
TEST(SimulateBounds, NonFiniteStartingStepEndsAsAStepFailure) {
  Scenario heavy = test::toe_off_scenario();
  heavy.gravity = 1e308;
  Scenario fast = test::toe_off_scenario();
  fast.initial.knee_rate = 1e308;
  for (const Scenario& sc : {heavy, fast}) {
    const SimResult r = simulate(test::sys_h(), sc, DynamicsPath::bodies);
    EXPECT_EQ(r.status, SimStatus::step_failure) << r.message;
  }
}

// Found by fuzzing (fuzz/simulate.cpp): a torque table read past its end.
// A 7.7 mm shank and a tolerance of 0.5 gave DOP853 a NaN starting step, its
// probe asked the table for the torques at t = NaN, and torques_at's search
// found no knot above NaN (a heap-buffer-overflow under AddressSanitizer).
TEST(SimulateBounds, TorqueTableAtANanTimeReadsNoKnotPastItsEnd) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const std::vector<TorqueKnot>& table :
       {std::vector<TorqueKnot>{{0.0, 1.0, -2.0}},
        std::vector<TorqueKnot>{{0.0, 1.0, -2.0}, {1.0, 3.0, 0.0}}}) {
    const JointTorques tau = torques_at(table, nan);
    EXPECT_EQ(tau.hip, 1.0);
    EXPECT_EQ(tau.knee, -2.0);
  }

  Limb limb;
  limb.thigh = {0.6000091576489263, {{4.000747874662312, 0.10024069718962844},
                                     {0.9731680886460414, 0.09604001951424325}}, {}};
  limb.shank = {0.0076924250980631576, {{1.9998321097696854, 0.0008772868053006399},
                                        {1.500373937331156, 0.004615484410724745}}, {}};
  Scenario sc;
  sc.initial = {-3.1160836059591857, 0.6981534033400261, 0.49985500389200155,
                0.0007631374105230293};
  sc.duration = 2.0000076313741055;
  sc.sample_interval = 0.010002243623986936;
  sc.gravity = 9.809948259283567;
  sc.surfaces = {make_wall(0.299958790579832, 1.526274821042617e-06)};
  sc.tolerance = {0.49999796668904944, 0.49999796668904944};
  sc.max_step = 1.0;
  sc.max_steps = 1784;
  sc.torques = {{0.0, 0.0, 0.0}};
  const SimResult r = simulate(limb, sc, DynamicsPath::bodies);
  EXPECT_LE(r.steps, sc.max_steps);
  EXPECT_LE(r.end_time, sc.duration);
}

}  // namespace
}  // namespace limbmatch
