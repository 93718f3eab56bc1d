// Event location on an integrator's dense output (internal to the simulation
// layer): where inside one accepted step a guard function first strikes.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include <boost/math/tools/toms748_solve.hpp>

namespace limbmatch::detail {

// Guard thresholds for "at the boundary now": a guard within kAtZero of zero
// whose rate is below -kApproach is struck at once (coincident events); a
// rate within kApproach of zero is a resting contact. Both are far above the
// 1e-12 s location accuracy times any swing rate, far below anything physical.
inline constexpr double kAtZero = 1e-9;    // [m] or [rad]
inline constexpr double kApproach = 1e-9;  // [m/s] or [rad/s]
inline constexpr double kTimeTol = 1e-12;  // event location [s]

struct GuardValue {
  double g = 0.0;   // > 0 clear of the event
  double gd = 0.0;  // its rate (unused for a holding margin)
};

// A holding margin (the locked knee's -kappa''_free): the event is the first
// time in (t0, t1] it turns negative, taking the bracket end where the knee
// already flexes. g(t) evaluates the margin on the dense output.
template <class G>
std::optional<double> margin_crossing(double t0, double t1, const GuardValue& v0,
                                      const GuardValue& v1, G g) {
  if (!(v0.g >= 0.0 && v1.g < 0.0)) return std::nullopt;
  if (v0.g == 0.0) return t0;
  auto tol = [](double a, double b) { return std::abs(b - a) <= kTimeTol; };
  std::uintmax_t iters = 200;
  return boost::math::tools::toms748_solve(g, t0, t1, v0.g, v1.g, tol, iters).second;
}

// A gap (knee flexion, a foot's distance to a surface) with its rate: the
// earliest time in (t0, t1] at which it strikes zero from above, or nothing.
// A step that starts on the boundary (just after an event) is an event only
// if the gap first rises and then falls through zero; a gap that dips below
// zero and back within the step (grazing) is found from its rate's root.
// Returns the bracket side still clear of the event.
template <class G, class Gd>
std::optional<double> gap_crossing(double t0, double t1, const GuardValue& v0,
                                   const GuardValue& v1, G g, Gd gd) {
  auto tol = [](double a, double b) { return std::abs(b - a) <= kTimeTol; };
  std::uintmax_t iters = 200;
  double lo = t0, hi = t1, glo = v0.g, ghi = v1.g;
  if (v1.g < 0.0) {
    if (!(v0.g > 0.0)) {
      if (!(v0.gd > 0.0) || !(v1.gd < 0.0)) return t0;
      const auto m = boost::math::tools::toms748_solve(gd, t0, t1, v0.gd, v1.gd, tol, iters);
      lo = m.first;
      glo = g(lo);
      if (!(glo > 0.0)) return t0;
    }
  } else if (v0.g > 0.0 && v0.gd < 0.0 && v1.gd > 0.0) {
    const auto m = boost::math::tools::toms748_solve(gd, t0, t1, v0.gd, v1.gd, tol, iters);
    hi = m.second;
    ghi = g(hi);
    if (!(ghi < 0.0)) return std::nullopt;
  } else {
    return std::nullopt;
  }
  iters = 200;
  return boost::math::tools::toms748_solve(g, lo, hi, glo, ghi, tol, iters).first;
}

}  // namespace limbmatch::detail
