// The biomechanical coefficients of a limb (docs/model.md "Link moments and
// the coefficients"): the only combinations of its physical parameters that
// the swing dynamics, the impacts and the joint forces depend on.
#pragma once

#include <array>
#include <string_view>

#include "limbmatch/model/limb.hpp"

namespace limbmatch {

struct Coefficients {
  double a = 0.0;  // J2: shank inertia about the knee               [kg m^2]
  double b = 0.0;  // d * l1                                         [kg m^2]
  double d = 0.0;  // S2: shank first moment about the knee          [kg m]
  double e = 0.0;  // S1 + M2 l1: leg first moment about the hip     [kg m]
  double f = 0.0;  // J1 + M2 l1^2                                   [kg m^2]
  double h = 0.0;  // l1 + l2: leg length                            [m]
  double k = 0.0;  // M1 + M2: total mass                            [kg]
  double s = 0.0;  // M2: shank mass                                 [kg]
};

inline constexpr std::size_t kCoefficientCount = 8;
using CoefficientArray = std::array<double, kCoefficientCount>;

// Order a, b, d, e, f, h, k, s throughout (arrays, residuals, output).
inline constexpr std::array<std::string_view, kCoefficientCount> kCoefficientNames = {
    "a", "b", "d", "e", "f", "h", "k", "s"};

CoefficientArray to_array(const Coefficients& c);
Coefficients from_array(const CoefficientArray& v);

// Coefficients from the two links' moments and lengths.
Coefficients coefficients(const LinkMoments& thigh, double l1, const LinkMoments& shank,
                          double l2);
Coefficients coefficients(const Limb& limb);

// Which coefficients two limbs share.
enum class MatchLevel {
  kinematic,  // a, b, d, e, f, h equal: same motion
  full,       // also k, s: same motion and same joint forces
  similar,    // a, b, d, e, f = lambda x reference, h equal: same passive motion
};

std::string_view to_string(MatchLevel level);

// Whether coefficient i (index into kCoefficientNames) takes part in the level.
bool constrains(MatchLevel level, std::size_t i);

// Relative residual of every coefficient, (design - target) / |target|; where
// the target is exactly 0 the absolute difference is taken instead.
CoefficientArray relative_residuals(const Coefficients& design, const Coefficients& target);

// Largest |relative residual| among the coefficients the level constrains. For
// `similar`, a..f are compared against lambda * target (h against target);
// lambda is ignored for the other levels.
double max_relative_residual(const Coefficients& design, const Coefficients& target,
                             MatchLevel level, double lambda = 1.0);

// The least-squares common factor lambda with (a, b, d, e, f) ~ lambda x the
// target's, weighting each coefficient relatively.
double similarity_factor(const Coefficients& design, const Coefficients& target);

}  // namespace limbmatch
