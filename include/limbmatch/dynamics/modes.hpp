// Small oscillations about the hanging rest state: M0 q'' + K q = 0 with
// M0 = [[f, b], [b, a]], K = g diag(e, d); modes from K v = omega^2 M0 v.
#pragma once

#include <array>

#include "limbmatch/dynamics/dynamics.hpp"

namespace limbmatch {

struct NormalMode {
  double omega = 0.0;   // angular frequency [rad/s]
  double period = 0.0;  // 2 pi / omega [s]
  // Amplitude ratios of the absolute angles (theta1, phi), thigh = 1.
  Vec2 shape = Vec2::Zero();
};

// The two modes of the free knee, ascending in omega. Requires g > 0 and a
// positive definite M0 and K (e, d > 0).
std::array<NormalMode, 2> normal_modes(const Coefficients& c, double gravity);

// The one mode of the locked (straight) leg: omega^2 = g (e + d) / (f + a + 2b).
NormalMode locked_mode(const Coefficients& c, double gravity);

}  // namespace limbmatch
