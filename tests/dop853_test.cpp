// The DOP853 stepper on problems with exact solutions, and its step-size rule
// against scipy's DOP853 (which shares its error norm and controller).
#include "sim/dop853.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace limbmatch {
namespace {

using State2 = std::array<double, 2>;

// x'' = -x: x = cos t.
struct Oscillator {
  long* evaluations;
  void operator()(const State2& x, State2& dx, double) const {
    ++*evaluations;
    dx[0] = x[1];
    dx[1] = -x[0];
  }
};

struct OscillatorRun {
  int steps = 0;
  long evaluations = 0;
  double end_error = 0.0;    // |x(t_end) - cos t_end|
  double dense_error = 0.0;  // largest over 9 interior points of every step
};

OscillatorRun oscillate(double tol, double until, bool dense) {
  OscillatorRun run;
  Dop853<2, Oscillator> st(tol, tol, std::numeric_limits<double>::infinity());
  st.initialize({1.0, 0.0}, 0.0, 1e-3);
  const Oscillator f{&run.evaluations};
  while (st.current_time() < until) {
    st.do_step(f);
    ++run.steps;
    if (!dense) continue;
    const double t0 = st.previous_time(), t1 = st.current_time();
    for (int j = 1; j < 10; ++j) {
      const double t = t0 + (t1 - t0) * j / 10.0;
      State2 x;
      st.calc_state(t, x);
      run.dense_error = std::max(run.dense_error, std::abs(x[0] - std::cos(t)));
    }
  }
  run.end_error = std::abs(st.current_state()[0] - std::cos(st.current_time()));
  return run;
}

TEST(Dop853, TakesScipysStepsOnTheOscillator) {
  // scipy 1.10 solve_ivp(method="DOP853", rtol = atol = tol, first_step=1e-3)
  // on x'' = -x over [0, 20] takes 21, 35, 59 and 103 steps (its last one is
  // cut to t = 20, which does not change the count here).
  const std::pair<double, int> expected[] = {{1e-6, 21}, {1e-8, 35}, {1e-10, 59}, {1e-12, 103}};
  for (const auto& [tol, steps] : expected) {
    const OscillatorRun r = oscillate(tol, 20.0, false);
    EXPECT_EQ(r.steps, steps) << tol;
    // 12 evaluations per step (first same as last) and one to start.
    EXPECT_EQ(r.evaluations, 12L * r.steps + 1) << tol;
    // The global error after ~3 periods stays within a few tolerances.
    EXPECT_LT(r.end_error, 5.0 * tol) << tol;
  }
}

TEST(Dop853, DenseOutputIsAsAccurateAsTheSteps) {
  for (const double tol : {1e-6, 1e-10, 1e-12}) {
    const OscillatorRun r = oscillate(tol, 20.0, true);
    EXPECT_LT(r.dense_error, 5.0 * tol) << tol;
    // Three more evaluations on each step that is interpolated.
    EXPECT_EQ(r.evaluations, 15L * r.steps + 1) << tol;
  }
}

TEST(Dop853, InterpolantMeetsTheStepEnds) {
  long n = 0;
  Dop853<2, Oscillator> st(1e-10, 1e-10, 0.5);
  st.initialize({1.0, 0.0}, 0.0, 1e-3);
  State2 start{1.0, 0.0};
  for (int k = 0; k < 20; ++k) {
    st.do_step(Oscillator{&n});
    EXPECT_LE(st.current_time() - st.previous_time(), 0.5);  // max_step holds
    State2 a, b;
    st.calc_state(st.previous_time(), a);
    st.calc_state(st.current_time(), b);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(a[i], start[i]);
      EXPECT_EQ(b[i], st.current_state()[i]);
    }
    start = st.current_state();
  }
}

// x' = polynomial of degree P - 1 in t, x = t^P - t^3 + t. Order 8: one
// step is exact for P = 8; the interpolant has order 7: exact for P = 7.
template <int P>
struct Polynomial {
  void operator()(const std::array<double, 1>&, std::array<double, 1>& dx, double t) const {
    dx[0] = P * std::pow(t, P - 1) - 3.0 * t * t + 1.0;
  }
};

template <int P>
Dop853<1, Polynomial<P>> one_unit_step() {
  // A loose tolerance, so that the step of 1 is accepted (the embedded
  // lower-order estimates are not exact at these degrees).
  Dop853<1, Polynomial<P>> st(100.0, 100.0, 1.0);
  st.initialize({0.0}, 0.0, 1.0);
  st.do_step(Polynomial<P>{});
  return st;
}

TEST(Dop853, IsExactOnPolynomialsOfItsOrder) {
  auto step8 = one_unit_step<8>();
  ASSERT_EQ(step8.current_time(), 1.0);
  EXPECT_NEAR(step8.current_state()[0], 1.0, 1e-14);
  auto step7 = one_unit_step<7>();
  ASSERT_EQ(step7.current_time(), 1.0);
  for (const double t : {0.1, 0.37, 0.5, 0.9}) {
    std::array<double, 1> x;
    step7.calc_state(t, x);
    EXPECT_NEAR(x[0], std::pow(t, 7) - t * t * t + t, 1e-14) << t;
  }
  // ... and not beyond: the degree-8 solution is off inside the step.
  std::array<double, 1> x;
  step8.calc_state(0.5, x);
  EXPECT_GT(std::abs(x[0] - (std::pow(0.5, 8) - 0.125 + 0.5)), 1e-6);
}

struct NotANumber {
  void operator()(const State2&, State2& dx, double t) const {
    dx[0] = t > 0.5 ? std::numeric_limits<double>::quiet_NaN() : 1.0;
    dx[1] = 0.0;
  }
};

TEST(Dop853, ANonFiniteRightHandSideEndsInAnError) {
  Dop853<2, NotANumber> st(1e-10, 1e-10, 1.0);
  st.initialize({0.0, 0.0}, 0.0, 0.1);
  EXPECT_THROW(
      {
        for (int k = 0; k < 1000; ++k) st.do_step(NotANumber{});
      },
      std::runtime_error);
  EXPECT_LT(st.current_time(), 0.5 + 1e-9);
}

}  // namespace
}  // namespace limbmatch
