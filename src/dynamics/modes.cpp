#include "limbmatch/dynamics/modes.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>

namespace limbmatch {

std::array<NormalMode, 2> normal_modes(const Coefficients& c, double gravity) {
  Mat2 M0;
  M0 << c.f, c.b, c.b, c.a;
  Mat2 K;
  K << gravity * c.e, 0.0, 0.0, gravity * c.d;
  // K v = w^2 M0 v with M0 symmetric positive definite: eigenvalues ascending.
  Eigen::GeneralizedSelfAdjointEigenSolver<Mat2> solver(K, M0);
  std::array<NormalMode, 2> modes;
  for (int i = 0; i < 2; ++i) {
    NormalMode& mode = modes[static_cast<std::size_t>(i)];
    mode.omega = std::sqrt(std::max(solver.eigenvalues()[i], 0.0));
    mode.period = mode.omega > 0.0 ? 2.0 * std::numbers::pi / mode.omega : INFINITY;
    const Vec2 v = solver.eigenvectors().col(i);
    mode.shape = v / v[0];
  }
  return modes;
}

NormalMode locked_mode(const Coefficients& c, double gravity) {
  NormalMode mode;
  mode.omega = std::sqrt(gravity * (c.e + c.d) / (c.f + c.a + 2.0 * c.b));
  mode.period = mode.omega > 0.0 ? 2.0 * std::numbers::pi / mode.omega : INFINITY;
  mode.shape = {1.0, 1.0};
  return mode;
}

}  // namespace limbmatch
