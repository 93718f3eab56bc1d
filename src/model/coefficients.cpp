#include "limbmatch/model/coefficients.hpp"

#include <algorithm>
#include <cmath>

namespace limbmatch {

CoefficientArray to_array(const Coefficients& c) {
  return {c.a, c.b, c.d, c.e, c.f, c.h, c.k, c.s};
}

Coefficients from_array(const CoefficientArray& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
}

Coefficients coefficients(const LinkMoments& thigh, double l1, const LinkMoments& shank,
                          double l2) {
  Coefficients c;
  c.a = shank.second;
  c.d = shank.first;
  c.b = c.d * l1;
  c.e = thigh.first + shank.mass * l1;
  c.f = thigh.second + shank.mass * l1 * l1;
  c.h = l1 + l2;
  c.k = thigh.mass + shank.mass;
  c.s = shank.mass;
  return c;
}

Coefficients coefficients(const Limb& limb) {
  return coefficients(moments(limb.thigh), limb.thigh.length, moments(limb.shank),
                      limb.shank.length);
}

std::string_view to_string(MatchLevel level) {
  switch (level) {
    case MatchLevel::kinematic: return "kinematic";
    case MatchLevel::full: return "full";
    case MatchLevel::similar: return "similar";
  }
  return "unknown";
}

bool constrains(MatchLevel level, std::size_t i) {
  return level == MatchLevel::full ? i < kCoefficientCount : i < 6;
}

CoefficientArray relative_residuals(const Coefficients& design, const Coefficients& target) {
  const auto x = to_array(design), t = to_array(target);
  CoefficientArray r{};
  for (std::size_t i = 0; i < kCoefficientCount; ++i)
    r[i] = t[i] != 0.0 ? (x[i] - t[i]) / std::abs(t[i]) : x[i] - t[i];
  return r;
}

double max_relative_residual(const Coefficients& design, const Coefficients& target,
                             MatchLevel level, double lambda) {
  auto scaled = to_array(target);
  if (level == MatchLevel::similar)
    for (std::size_t i = 0; i < 5; ++i) scaled[i] *= lambda;
  const auto r = relative_residuals(design, from_array(scaled));
  double worst = 0.0;
  for (std::size_t i = 0; i < kCoefficientCount; ++i)
    if (constrains(level, i)) worst = std::max(worst, std::abs(r[i]));
  return worst;
}

double similarity_factor(const Coefficients& design, const Coefficients& target) {
  // Minimise sum ((x_i - lambda t_i) / t_i)^2 = sum (x_i / t_i - lambda)^2:
  // lambda is the mean of the ratios over the coefficients with t_i != 0.
  const auto x = to_array(design), t = to_array(target);
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < 5; ++i) {
    if (t[i] == 0.0) continue;
    sum += x[i] / t[i];
    ++n;
  }
  return n ? sum / n : 1.0;
}

}  // namespace limbmatch
