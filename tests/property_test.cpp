// Property tests over seeded random limbs and states: laws of physics the
// hybrid swing must obey for any physical leg, and the equivalences the
// project rests on. Every limb mixes point masses and rigid segments (masses
// 0.1-20 kg, anywhere on links 0.2-0.6 m long); the invariants are computed
// here from the limb's own bodies, never through the functions that integrate.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "limbmatch/core/threads.hpp"
#include "limbmatch/dynamics/body_dynamics.hpp"
#include "limbmatch/dynamics/dynamics.hpp"
#include "limbmatch/search/count.hpp"
#include "limbmatch/search/search.hpp"
#include "limbmatch/sim/simulate.hpp"
#include "search/link_algebra.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int between(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

// A link of length 0.2-0.6 m holding 1-3 point masses and 0-2 segments, each
// 0.1-20 kg, anywhere on the link. The first point mass lies in the outer
// four fifths, so that no link is a mass concentrated at its joint (a shank
// pendulum of vanishing length is physical but needs steps far below the
// others'). A segment's inertia about its centre is at most a uniform rod's
// over the whole link.
Link random_link(Rng& rng) {
  Link link;
  link.length = uniform(rng, 0.2, 0.6);
  const double L = link.length;
  const int points = between(rng, 1, 3), segments = between(rng, 0, 2);
  for (int i = 0; i < points; ++i)
    link.masses.push_back({uniform(rng, 0.1, 20.0), uniform(rng, i == 0 ? 0.2 * L : 0.0, L)});
  for (int i = 0; i < segments; ++i) {
    const double m = uniform(rng, 0.1, 20.0);
    link.segments.push_back({m, uniform(rng, 0.0, L), uniform(rng, 0.0, m * L * L / 12.0)});
  }
  return link;
}

Limb random_limb(Rng& rng) {
  Limb limb;
  limb.thigh = random_link(rng);
  limb.shank = random_link(rng);
  return limb;
}

// Clinical start: hip flexion, knee flexion >= 0 (the stop allows no less),
// and their rates.
InitialState random_start(Rng& rng) {
  return {uniform(rng, -1.0, 1.0), uniform(rng, 0.0, 1.2), uniform(rng, -3.0, 3.0),
          uniform(rng, -3.0, 3.0)};
}

Vec2 q_of(const SwingState& s) { return {s.theta1, s.phi}; }
Vec2 qd_of(const SwingState& s) { return {s.theta1_rate, s.phi_rate}; }

// ---------------------------------------------------------------------------
// The leg's mechanics from its bodies, written out here: every point mass and
// segment at its place on its link, x forward, y up, u(theta) = (sin, -cos).
// A body at distance r on the thigh sits at r u(theta1) and moves at
// r theta1' t(theta1); on the shank at l1 u(theta1) + r u(phi), moving at
// l1 theta1' t(theta1) + r phi' t(phi); each segment also spins at its link's
// rate.
struct Mechanics {
  double kinetic = 0.0;    // sum 1/2 m v^2 + 1/2 I_c w^2 [J]
  double potential = 0.0;  // sum m g y [J], zero at hip level
  double momentum = 0.0;   // sum m (p x v) + I_c w about the hip [kg m^2/s]
  double energy() const { return kinetic + potential; }
};

Mechanics mechanics(const Limb& limb, const SwingState& s, double g) {
  Mechanics out;
  const double l1 = limb.thigh.length;
  auto add = [&](bool shank, double m, double r, double inertia) {
    const double th = s.theta1, ph = s.phi, w1 = s.theta1_rate, w2 = s.phi_rate;
    double px = r * std::sin(th), py = -r * std::cos(th);
    double vx = r * w1 * std::cos(th), vy = r * w1 * std::sin(th);
    double w = w1;
    if (shank) {
      px = l1 * std::sin(th) + r * std::sin(ph);
      py = -l1 * std::cos(th) - r * std::cos(ph);
      vx = l1 * w1 * std::cos(th) + r * w2 * std::cos(ph);
      vy = l1 * w1 * std::sin(th) + r * w2 * std::sin(ph);
      w = w2;
    }
    out.kinetic += 0.5 * m * (vx * vx + vy * vy) + 0.5 * inertia * w * w;
    out.potential += m * g * py;
    out.momentum += m * (px * vy - py * vx) + inertia * w;
  };
  for (const bool shank : {false, true}) {
    const Link& link = shank ? limb.shank : limb.thigh;
    for (const PointMass& p : link.masses) add(shank, p.mass, p.position, 0.0);
    for (const Segment& sg : link.segments) add(shank, sg.mass, sg.com, sg.inertia_com);
  }
  return out;
}

// The depth of the leg's potential well, g times the largest |sum m y|: the
// scale against which an energy error is small or large.
double well_depth(const Limb& limb, double g) {
  double first = 0.0;
  for (const bool shank : {false, true}) {
    const Link& link = shank ? limb.shank : limb.thigh;
    const double base = shank ? limb.thigh.length : 0.0;
    for (const PointMass& p : link.masses) first += p.mass * (base + p.position);
    for (const Segment& sg : link.segments) first += sg.mass * (base + sg.com);
  }
  return g * first;
}

// Largest differences between two runs of the same scenario.
struct RunDifference {
  bool same_events = true;  // same status, event count, kinds and surfaces, and sample count
  double event_time = 0.0;  // [s]
  double angle = 0.0;       // theta1, phi [rad]
  double rate = 0.0;        // theta1', phi' [rad/s]
};

RunDifference run_difference(const SimResult& a, const SimResult& b) {
  RunDifference d;
  d.same_events = a.status == b.status && a.events.size() == b.events.size() &&
                  a.samples.size() == b.samples.size();
  if (!d.same_events) return d;
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    d.same_events &=
        a.events[i].kind == b.events[i].kind && a.events[i].surface == b.events[i].surface;
    d.event_time = std::max(d.event_time, std::abs(a.events[i].t - b.events[i].t));
  }
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const SwingState &x = a.samples[i].state, &y = b.samples[i].state;
    d.angle = std::max({d.angle, std::abs(x.theta1 - y.theta1), std::abs(x.phi - y.phi)});
    d.rate = std::max(
        {d.rate, std::abs(x.theta1_rate - y.theta1_rate), std::abs(x.phi_rate - y.phi_rate)});
  }
  return d;
}

// A hybrid swing with every kind of event: the knee stop and a wall in front
// of the hip (a random restitution, a rigid or an impulse knee), 1 s.
Scenario eventful_scenario(Rng& rng, const Limb& limb) {
  Scenario sc;
  sc.initial = random_start(rng);
  sc.duration = 1.0;
  sc.sample_interval = 0.01;
  const double reach = limb.thigh.length + limb.shank.length;
  sc.surfaces = {make_wall(uniform(rng, 0.3, 0.9) * reach, uniform(rng, 0.3, 1.0),
                           between(rng, 0, 1) ? KneeImpact::rigid : KneeImpact::impulse)};
  // The first six events only: a foot that bounces ever closer to rest
  // against the wall (a Zeno sequence) ends in resting_contact after a
  // number of bounces that round-off decides (14 on one build, 15 on
  // another for the same limb), which is no property of the two paths.
  sc.stop.after_events = 6;
  // A start with the foot in the wall is refused: move the hip back until
  // the foot is free.
  const SwingModel m = swing_model(limb, sc.gravity);
  while (surface_gap(sc.surfaces[0], foot_position(m, q_of(initial_state(sc.initial)))) <= 0.0)
    sc.initial.hip -= 0.1;
  return sc;
}

void report(const char* property, int cases, const std::string& figures) {
  std::printf("[ property ] %s: %d cases; %s\n", property, cases, figures.c_str());
  ::testing::Test::RecordProperty(property, std::to_string(cases) + " cases; " + figures);
}

std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2e", x);
  return buf;
}

// ---------------------------------------------------------------------------
// 1. Between events the passive leg is a conservative system: its energy,
// summed here over the bodies at every sample, stays at its initial value.
// The error is the integrator's: DOP853 keeps each step's local error below
// the tolerance tol (relative to the state, RMS), so over a 1 s swing of some
// tens of steps the energy wanders by a few tol times the energy scale
// (measured: at most 2.8 tol). 25 tol bounds it, at a loose and a tight
// tolerance alike, on both paths; a model error (a wrong term in the
// equations) does not shrink with the tolerance and fails at the tight one.
TEST(Property, EnergyIsConservedBetweenEvents) {
  Rng rng(0x5eed0001);
  const int cases = 200;
  const double tolerances[2] = {1e-8, 1e-11};
  double worst_ratio[2] = {0.0, 0.0}, worst_record = 0.0;
  for (int i = 0; i < cases; ++i) {
    const Limb limb = random_limb(rng);
    Scenario sc;
    sc.initial = random_start(rng);
    sc.duration = 1.0;
    sc.knee_lock = false;  // a free knee and no surface: no event at all
    const double tol = tolerances[i % 2];
    sc.tolerance = {tol, tol};
    const double g = sc.gravity;
    const double scale =
        mechanics(limb, initial_state(sc.initial), g).kinetic + well_depth(limb, g);
    for (const auto path : {DynamicsPath::coefficients, DynamicsPath::bodies}) {
      SCOPED_TRACE("case " + std::to_string(i) + ", path " + std::string(to_string(path)));
      const SimResult r = simulate(limb, sc, path);
      ASSERT_EQ(r.status, SimStatus::completed) << r.message;
      ASSERT_TRUE(r.events.empty());
      ASSERT_EQ(r.samples.size(), 101u);
      const double e0 = mechanics(limb, r.samples.front().state, g).energy();
      double drift = 0.0;
      for (const Sample& s : r.samples) {
        const double e = mechanics(limb, s.state, g).energy();
        drift = std::max(drift, std::abs(e - e0));
        // The energy the simulator records is the same quantity.
        const double rec = std::abs(s.energy - e) / scale;
        worst_record = std::max(worst_record, rec);
        EXPECT_LE(rec, 1e-13);
      }
      const double ratio = drift / scale / tol;
      worst_ratio[i % 2] = std::max(worst_ratio[i % 2], ratio);
      EXPECT_LE(ratio, 25.0) << "relative energy drift " << drift / scale << " at tolerance "
                             << tol;
    }
  }
  report("energy", cases,
         "worst drift relative to kinetic + well depth " + sci(worst_ratio[0]) + " x tol at tol " +
             sci(tolerances[0]) + ", " + sci(worst_ratio[1]) + " x tol at tol " +
             sci(tolerances[1]) + "; recorded energy off by " + sci(worst_record));
}

// ---------------------------------------------------------------------------
// 2. The knee-lock impact. During the instant of the impact the only
// impulsive forces on the leg are the stop's, equal and opposite on thigh
// and shank (internal to the leg, their moments cancel), and the hip's
// reaction, which acts at the hip and so has no moment about it; gravity
// and joint torques are bounded and give no impulse. The leg's angular
// momentum about the hip is therefore conserved (MODEL.md "Events"; neither
// its linear momentum nor the shank's momentum about the knee is: the hip and
// the stop take impulses). The impact is plastic: kinetic energy can only be
// lost, and the configuration does not jump, so potential energy stays.
TEST(Property, KneeLockConservesHipAngularMomentumAndNeverGainsEnergy) {
  Rng rng(0x5eed0002);
  const int cases = 200;
  int locks = 0;
  double worst_momentum = 0.0, worst_gain = -1.0;
  for (int i = 0; i < cases; ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    const Limb limb = random_limb(rng);
    Scenario sc;
    // A flexed knee extending fast: it reaches the stop within the second.
    sc.initial = {uniform(rng, -0.8, 0.8), uniform(rng, 0.02, 0.6), uniform(rng, -3.0, 3.0),
                  uniform(rng, -10.0, -2.0)};
    sc.duration = 1.0;
    sc.stop.after_events = 1;
    const auto path = i % 2 == 0 ? DynamicsPath::bodies : DynamicsPath::coefficients;
    const SimResult r = simulate(limb, sc, path);
    ASSERT_FALSE(r.events.empty()) << "the knee never reached the stop: " << r.message;
    const Event& e = r.events.front();
    ASSERT_EQ(e.kind, EventKind::knee_lock);
    ++locks;
    EXPECT_EQ(e.after.knee(), 0.0);
    EXPECT_EQ(e.after.knee_rate(), 0.0);
    const Mechanics before = mechanics(limb, e.before, sc.gravity);
    const Mechanics after = mechanics(limb, e.after, sc.gravity);
    // Momentum scale: 2T / (|theta1'| + |phi'|), the size of a momentum at
    // these rates (H itself can nearly cancel), plus |H|.
    const double rates = std::abs(e.before.theta1_rate) + std::abs(e.before.phi_rate);
    const double mscale =
        2.0 * before.kinetic / std::max(rates, 1e-300) + std::abs(before.momentum);
    const double dm = std::abs(after.momentum - before.momentum) / mscale;
    worst_momentum = std::max(worst_momentum, dm);
    EXPECT_LE(dm, 1e-13) << "H before " << before.momentum << ", after " << after.momentum;
    const double gain = (after.kinetic - before.kinetic) / before.kinetic;
    worst_gain = std::max(worst_gain, gain);
    EXPECT_LE(gain, 1e-14);
    // The event records the same energies.
    EXPECT_NEAR(e.energy_before, before.energy(),
                1e-12 * (before.kinetic + well_depth(limb, sc.gravity)));
    EXPECT_NEAR(e.energy_after, after.energy(),
                1e-12 * (before.kinetic + well_depth(limb, sc.gravity)));
  }
  EXPECT_EQ(locks, cases);
  report("knee lock", cases,
         "worst relative hip angular momentum change " + sci(worst_momentum) +
             ", largest relative kinetic energy change " + sci(worst_gain) +
             " (negative: every lock loses energy)");
}

// ---------------------------------------------------------------------------
// 3. The coefficient path (a..f) and the body path (every body summed) are
// two assemblies of the same equations: their right-hand sides agree to
// round-off in any state, with any joint torques (1e-13 of the forces'
// share of the accelerations bounds it), and the hybrid swings they drive
// (knee stop, wall) agree to within the integrator's tolerance (1e-10): the
// right-hand sides differ by round-off in each evaluation, and the step
// control and the events' root finding carry that along (measured: 2e-13 rad
// over 1 s), where a model difference would show at the size of the
// difference.
TEST(Property, CoefficientAndBodyPathsAgree) {
  Rng rng(0x5eed0003);
  const int cases = 200, swings = 100;
  double worst_rhs = 0.0, worst_locked = 0.0, worst_unlock = 0.0;
  for (int i = 0; i < cases; ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    const Limb limb = random_limb(rng);
    const double g = uniform(rng, 0.0, 15.0);
    const SwingModel cm = swing_model(limb, g);
    const BodyModel bm = body_model(limb, g);
    const SwingState s = initial_state(random_start(rng));
    const Vec2 q = q_of(s), qd = qd_of(s);
    const JointTorques tau{uniform(rng, -50.0, 50.0), uniform(rng, -50.0, 50.0)};
    // The equations' terms, in accelerations: each term of M q'' = Q - C - G
    // divided by the smallest eigenvalue of M bounds what round-off in it
    // can move q''.
    const Mat2 M = mass_matrix(cm.coeffs, s.knee());
    const double lmin = 0.5 * (M.trace() - std::hypot(M(0, 0) - M(1, 1), 2.0 * M(0, 1)));
    const double forces = std::abs(tau.hip) + std::abs(tau.knee) + g * (cm.coeffs.e + cm.coeffs.d) +
                          cm.coeffs.b * qd.squaredNorm();
    const double acc_scale = forces / lmin;
    const Vec2 a = free_accelerations(cm, q, qd, tau), b = body_free_accelerations(bm, q, qd, tau);
    const double rhs = (a - b).lpNorm<Eigen::Infinity>() / acc_scale;
    worst_rhs = std::max(worst_rhs, rhs);
    EXPECT_LE(rhs, 1e-13) << a.transpose() << " vs " << b.transpose();
    const double locked_scale = (std::abs(tau.hip) + g * (cm.coeffs.e + cm.coeffs.d)) /
                                (cm.coeffs.f + cm.coeffs.a + 2 * cm.coeffs.b);
    const double lk = std::abs(locked_acceleration(cm, s.theta1, tau) -
                               body_locked_acceleration(bm, s.theta1, s.theta1_rate, tau)) /
                      locked_scale;
    worst_locked = std::max(worst_locked, lk);
    EXPECT_LE(lk, 1e-13);
    // The unlock rule solves the free equations at kappa = 0, where M is
    // [[f, b], [b, a]]: the same scale with that matrix's smallest eigenvalue.
    const Mat2 M0 = mass_matrix(cm.coeffs, 0.0);
    const double lmin0 = 0.5 * (M0.trace() - std::hypot(M0(0, 0) - M0(1, 1), 2.0 * M0(0, 1)));
    const double un = std::abs(unlock_knee_acceleration(cm, s.theta1, s.theta1_rate, tau) -
                               body_unlock_knee_acceleration(bm, s.theta1, s.theta1_rate, tau)) /
                      (forces / lmin0);
    worst_unlock = std::max(worst_unlock, un);
    EXPECT_LE(un, 1e-13);
  }
  RunDifference worst;
  int events = 0;
  for (int i = 0; i < swings; ++i) {
    SCOPED_TRACE("swing " + std::to_string(i));
    const Limb limb = random_limb(rng);
    const Scenario sc = eventful_scenario(rng, limb);
    const SimResult a = simulate(limb, sc, DynamicsPath::coefficients);
    const SimResult b = simulate(limb, sc, DynamicsPath::bodies);
    const RunDifference d = run_difference(a, b);
    EXPECT_TRUE(d.same_events) << to_string(a.status) << " " << a.events.size() << " events vs "
                               << to_string(b.status) << " " << b.events.size();
    if (!d.same_events) continue;
    events += static_cast<int>(a.events.size());
    EXPECT_LE(d.angle, 1e-10);
    EXPECT_LE(d.event_time, 1e-10);
    worst.angle = std::max(worst.angle, d.angle);
    worst.rate = std::max(worst.rate, d.rate);
    worst.event_time = std::max(worst.event_time, d.event_time);
  }
  EXPECT_GE(events, swings);  // the swings do go through events
  report("two paths", cases + swings,
         std::to_string(cases) + " states: free q'' off by " + sci(worst_rhs) + ", locked " +
             sci(worst_locked) + ", unlock kappa'' " + sci(worst_unlock) +
             " (relative to forces / smallest eigenvalue of M); " + std::to_string(swings) +
             " swings with " + std::to_string(events) + " events: angles " + sci(worst.angle) +
             " rad, rates " + sci(worst.rate) + " rad/s, event times " + sci(worst.event_time) +
             " s");
}

// ---------------------------------------------------------------------------
// 4. Moves within the exact family of a limb: other physical limbs with the
// same a, b, d, e, f, h swing exactly like it. Two moves:
//  - full: each link becomes two point masses with the link's own M, S, J
//    (random mass split; positions from the search's closed-form solve,
//    link_algebra's solve_positions), so every coefficient a..s is kept;
//  - kinematic: test::kinematic_twin's two masses per link at random
//    positions, which changes the shank mass and with it k and s.
// Both are simulated on the body path from their own bodies against the
// original, through knee-stop and wall events: the coefficients agree to
// round-off, so the swings agree within the integrator's tolerance (1e-10),
// as the two paths of one limb do.
struct Move {
  Limb limb;
  bool ok = false;
};

// Two point masses on a link of length L with moments (M, S, J), the first
// taking fraction `share` of M; ok only if both lie on the link.
bool two_points_like(const LinkMoments& m, double L, double share, Rng& rng, Link& out) {
  DesignLink link;
  link.length = link.fixed.length = L;
  link.free = {{"p0", {0, m.mass}, {0, L}, PositionAnchor::joint},
               {"p1", {0, m.mass}, {0, L}, PositionAnchor::joint}};
  LinkVars x{};
  x[0] = share * m.mass;
  x[2] = m.mass - x[0];
  std::array<LinkVars, 2> roots;
  bool degenerate = false;
  const int n = detail::solve_positions(link, m.first, m.second, x, roots, degenerate);
  if (n == 0) return false;
  const LinkVars& y = roots[static_cast<std::size_t>(between(rng, 0, n - 1))];
  double r[2];
  if (!detail::positions_ok(link, y.data(), r)) return false;
  out = {L, {{y[0], r[0]}, {y[2], r[1]}}, {}};
  return true;
}

Move full_move(const Limb& limb, Rng& rng) {
  Move mv;
  for (int attempt = 0; attempt < 50 && !mv.ok; ++attempt) {
    mv.ok = two_points_like(moments(limb.thigh), limb.thigh.length, uniform(rng, 0.05, 0.95), rng,
                            mv.limb.thigh) &&
            two_points_like(moments(limb.shank), limb.shank.length, uniform(rng, 0.05, 0.95), rng,
                            mv.limb.shank);
  }
  return mv;
}

Move kinematic_move(const Limb& limb, Rng& rng) {
  Move mv;
  const Coefficients c = coefficients(limb);
  const double l1 = limb.thigh.length, l2 = limb.shank.length;
  for (int attempt = 0; attempt < 200 && !mv.ok; ++attempt) {
    const double t1 = uniform(rng, 0.05, 0.5) * l1, t2 = uniform(rng, 0.55, 1.0) * l1;
    const double s1 = uniform(rng, 0.05, 0.5) * l2, s2 = uniform(rng, 0.55, 1.0) * l2;
    mv.limb = test::kinematic_twin(c, l1, l2, t1, t2, s1, s2);
    mv.ok = true;
    for (const Link* link : {&mv.limb.thigh, &mv.limb.shank})
      for (const PointMass& p : link->masses) mv.ok &= p.mass > 0.0;
    // A move that changes the shank mass: a kinematic, not a full, twin.
    mv.ok &= std::abs(coefficients(mv.limb).s - c.s) > 0.01 * c.s;
  }
  return mv;
}

TEST(Property, ExactFamilyMovesLeaveTheSwingUnchanged) {
  Rng rng(0x5eed0004);
  const int cases = 100;
  int full_cases = 0, kinematic_cases = 0, events = 0;
  RunDifference worst;
  double worst_coeff = 0.0;
  for (int i = 0; i < cases; ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    const Limb limb = random_limb(rng);
    const Scenario sc = eventful_scenario(rng, limb);
    const Coefficients c = coefficients(limb);
    const SimResult ref = simulate(limb, sc, DynamicsPath::bodies);
    events += static_cast<int>(ref.events.size());
    for (const bool full : {true, false}) {
      const Move mv = full ? full_move(limb, rng) : kinematic_move(limb, rng);
      if (!mv.ok) continue;  // no move of that kind found on this limb's links
      (full ? full_cases : kinematic_cases) += 1;
      const Coefficients cm = coefficients(mv.limb);
      const double res =
          max_relative_residual(cm, c, full ? MatchLevel::full : MatchLevel::kinematic);
      worst_coeff = std::max(worst_coeff, res);
      ASSERT_LE(res, 1e-12) << (full ? "full" : "kinematic") << " move";
      const SimResult r = simulate(mv.limb, sc, DynamicsPath::bodies);
      const RunDifference d = run_difference(ref, r);
      EXPECT_TRUE(d.same_events) << (full ? "full" : "kinematic")
                                 << " move: " << to_string(ref.status) << " " << ref.events.size()
                                 << " events vs " << to_string(r.status) << " " << r.events.size();
      if (!d.same_events) continue;
      EXPECT_LE(d.angle, 1e-10) << (full ? "full" : "kinematic") << " move";
      EXPECT_LE(d.event_time, 1e-10) << (full ? "full" : "kinematic") << " move";
      worst.angle = std::max(worst.angle, d.angle);
      worst.rate = std::max(worst.rate, d.rate);
      worst.event_time = std::max(worst.event_time, d.event_time);
    }
  }
  EXPECT_GE(full_cases, cases / 2);
  EXPECT_GE(kinematic_cases, cases / 2);
  EXPECT_GE(events, cases);
  report("exact family", full_cases + kinematic_cases,
         std::to_string(full_cases) + " full and " + std::to_string(kinematic_cases) +
             " kinematic moves on " + std::to_string(cases) + " limbs (" + std::to_string(events) +
             " reference events): coefficients off by " + sci(worst_coeff) + ", angles " +
             sci(worst.angle) + " rad, rates " + sci(worst.rate) + " rad/s, event times " +
             sci(worst.event_time) + " s");
}

// ---------------------------------------------------------------------------
// 5. A search's results do not depend on its thread count: random small
// design spaces (two free masses per link, ranges around a random reference
// whose own masses lie on the grid, so there is at least one solution), each
// searched on 1 and 2 threads with every objective.
struct RandomJob {
  DesignSpace space;
  Coefficients target;
  MatchSpec match;
  SearchOptions options;
  std::vector<Objective> objectives;
};

RandomJob random_job(Rng& rng, int which) {
  RandomJob job;
  // Position grids of 5, 4, 2.5 and 2 cm, each with every match kind.
  const double steps[4] = {0.05, 0.04, 0.025, 0.02};
  const double step = steps[(which + which / 4) % 4];
  DesignVector reference;
  for (const bool shank : {false, true}) {
    DesignLink& link = shank ? job.space.shank : job.space.thigh;
    const int cells = between(rng, static_cast<int>(0.3 / step), static_cast<int>(0.6 / step));
    link.length = link.fixed.length = cells * step;
    // The reference's masses: the first at p0 cells, the second p1 cells further.
    const int p0 = between(rng, 1, cells / 2), p1 = between(rng, 1, cells - p0);
    // Masses on the 0.25 kg grid (the grid of solve: positions).
    const double m0 = 0.25 * between(rng, 2, 24), m1 = 0.25 * between(rng, 2, 24);
    reference.insert(reference.end(), {m0, p0 * step, m1, p1 * step});
    const std::string n = shank ? "m2" : "m1";
    link.free = {{n + "a", {0, 2 * m0}, {0, (cells / 2) * step}, PositionAnchor::joint},
                 {n + "b", {0, 2 * m1}, {0, (cells - 1) * step}, PositionAnchor::previous}};
    if (which % 3 == 2) link.fixed.segments.push_back({0.6, 0.3 * link.length, 0.004});
  }
  job.target = coefficients(realize(job.space, reference));
  job.options.position_step = step;
  job.options.sample = 25;
  switch (which % 4) {
    case 0: job.match = {MatchLevel::kinematic, {1, 1}}; break;
    case 1: job.match = {MatchLevel::full, {1, 1}}; break;
    case 2: job.match = {MatchLevel::similar, {0.5, 1.0}}; break;
    case 3:
      job.match = {MatchLevel::kinematic, {1, 1}};
      job.options.solve = SolveFor::positions;
      job.options.mass_step = 0.25;
      break;
  }
  job.objectives = {{ObjectiveKind::min_mass, {}},
                    {ObjectiveKind::max_mass, {}},
                    {ObjectiveKind::min_ratio, {}},
                    {ObjectiveKind::max_ratio, {}},
                    {ObjectiveKind::closest, reference}};
  return job;
}

void expect_same_designs(const std::vector<KeptDesign>& a, const std::vector<KeptDesign>& b,
                         const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].index, b[i].index) << what << " " << i;
    EXPECT_EQ(a[i].x, b[i].x) << what << " " << i;
    EXPECT_EQ(a[i].lambda, b[i].lambda) << what << " " << i;
    EXPECT_EQ(a[i].total_mass, b[i].total_mass) << what << " " << i;
  }
}

TEST(Property, SearchResultsDoNotDependOnTheThreadCount) {
  if (available_threads() < 2) GTEST_SKIP() << "one core: nothing to compare";
  Rng rng(0x5eed0005);
  const int cases = 16;
  std::uint64_t least = ~0ull, most = 0;
  int shared = 0;
  for (int i = 0; i < cases; ++i) {
    SCOPED_TRACE("design space " + std::to_string(i));
    RandomJob job = random_job(rng, i);
    SearchOptions one = job.options, two = job.options;
    one.threads = 1;
    two.threads = 2;
    const SearchSummary a = search(job.space, job.target, job.match, one, job.objectives);
    // The progress callback runs on the thread that finished a chunk of the
    // work: it tells whether both threads took a share. On a busy machine
    // the first thread can finish a small search before the second is
    // scheduled at all; while only one has reported, it pauses in the
    // callback (at most 40 times 0.5 ms) to leave the other the chunks.
    std::set<std::thread::id> workers;
    int pauses = 0;
    ProgressCallback progress = [&](double) {
      workers.insert(std::this_thread::get_id());
      if (workers.size() < 2 && pauses++ < 40)
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    };
    const SearchSummary b =
        search(job.space, job.target, job.match, two, job.objectives, &progress);
    shared += workers.size() >= 2;
    ASSERT_EQ(a.threads, 1);
    ASSERT_EQ(b.threads, 2);
    EXPECT_GT(a.solutions, 0u) << "the reference's own design is on the grid";
    least = std::min(least, a.solutions);
    most = std::max(most, a.solutions);
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.solutions, b.solutions);
    EXPECT_EQ(a.degenerate, b.degenerate);
    ASSERT_EQ(a.best.size(), b.best.size());
    for (std::size_t k = 0; k < a.best.size(); ++k) {
      EXPECT_EQ(a.best[k].found, b.best[k].found) << k;
      EXPECT_EQ(a.best[k].value, b.best[k].value) << k;
      expect_same_designs({a.best[k].design}, {b.best[k].design}, "best");
    }
    expect_same_designs(a.pareto, b.pareto, "pareto");
    expect_same_designs(a.sample, b.sample, "sample");
    EXPECT_EQ(count_solutions(job.space, job.target, job.match, one).solutions, a.solutions);
    EXPECT_EQ(count_solutions(job.space, job.target, job.match, two).solutions, a.solutions);
  }
  // The comparison means something only where the two threads shared the work.
  EXPECT_GE(shared, 1);
  report("threads", cases,
         "solutions per space " + std::to_string(least) + " to " + std::to_string(most) +
             ", identical on 1 and 2 threads; both threads worked in " + std::to_string(shared) +
             " of the 2-thread searches");
}

}  // namespace
}  // namespace limbmatch
