// Event location and stop rules of the simulator (internal to the simulation
// layer) on guard functions with known roots.
#include "sim/event_location.hpp"

#include <gtest/gtest.h>

#include "sim/stop_rules.hpp"

namespace limbmatch::detail {
namespace {

struct Guard {
  double (*g)(double);
  double (*gd)(double);
  GuardValue at(double t) const { return {g(t), gd(t)}; }
};

std::optional<double> gap(const Guard& f, double t0, double t1) {
  return gap_crossing(t0, t1, f.at(t0), f.at(t1), f.g, f.gd);
}

TEST(GapCrossing, FindsTheRootOfAClosingGap) {
  const Guard f{[](double t) { return 1.0 - t * t; }, [](double t) { return -2.0 * t; }};
  const auto t = gap(f, 0.0, 2.0);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 1.0, 1e-12);
  EXPECT_LE(*t, 1.0);  // the side still clear of the event
  EXPECT_FALSE(gap(f, 0.0, 0.9));
}

TEST(GapCrossing, FindsAGrazingDipInsideOneStep) {
  // (t - 1)^2 - 0.01 dips below zero on (0.9, 1.1) and comes back.
  const Guard dip{[](double t) { return (t - 1.0) * (t - 1.0) - 0.01; },
                  [](double t) { return 2.0 * (t - 1.0); }};
  const auto t = gap(dip, 0.0, 2.0);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 0.9, 1e-12);
  // Without the dip there is no event.
  const Guard clear{[](double t) { return (t - 1.0) * (t - 1.0) + 0.01; },
                    [](double t) { return 2.0 * (t - 1.0); }};
  EXPECT_FALSE(gap(clear, 0.0, 2.0));
}

TEST(GapCrossing, AStepThatLeavesTheBoundaryStrikesOnlyAfterRisingAgain) {
  // t (1 - t): leaves zero at t = 0, rises, falls back through zero at t = 1.
  const Guard f{[](double t) { return t * (1.0 - t); }, [](double t) { return 1.0 - 2.0 * t; }};
  const auto t = gap(f, 0.0, 2.0);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 1.0, 1e-12);
  // Starting on the boundary and moving into it: struck at once.
  const Guard into{[](double t) { return -t; }, [](double) { return -1.0; }};
  const auto now = gap(into, 0.0, 1.0);
  ASSERT_TRUE(now);
  EXPECT_EQ(*now, 0.0);
}

TEST(MarginCrossing, TakesTheSideWhereTheMarginIsLost) {
  auto g = [](double t) { return 0.5 - t; };
  const auto t = margin_crossing(0.0, 1.0, {g(0.0), 0.0}, {g(1.0), 0.0}, g);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 0.5, 1e-12);
  EXPECT_LE(g(*t), 0.0);
  EXPECT_FALSE(margin_crossing(0.0, 0.4, {g(0.0), 0.0}, {g(0.4), 0.0}, g));
  EXPECT_EQ(*margin_crossing(0.5, 1.0, {0.0, 0.0}, {g(1.0), 0.0}, g), 0.5);
}

TEST(StopRules, FirstContactThenEventCountThenCap) {
  Scenario sc;
  sc.max_events = 5;
  EXPECT_FALSE(stop_after_events(sc, 1, true, 0.1));
  sc.stop.first_contact = true;
  EXPECT_EQ(stop_after_events(sc, 1, true, 0.1)->status, SimStatus::first_contact);
  EXPECT_FALSE(stop_after_events(sc, 1, false, 0.1));
  sc.stop.after_events = 3;
  EXPECT_EQ(stop_after_events(sc, 3, false, 0.1)->status, SimStatus::event_count);
  EXPECT_EQ(stop_after_events(sc, 3, true, 0.1)->status, SimStatus::first_contact);
  sc.stop = {};
  const auto cap = stop_after_events(sc, 5, false, 0.25);
  ASSERT_TRUE(cap);
  EXPECT_EQ(cap->status, SimStatus::event_cap);
  EXPECT_NE(cap->message.find("event cap of 5"), std::string::npos);
}

}  // namespace
}  // namespace limbmatch::detail
