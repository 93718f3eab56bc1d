#include "limbmatch/io/coefficients_json.hpp"

#include <cmath>

#include "limbmatch/dynamics/modes.hpp"

namespace limbmatch {

namespace {

Json mode_json(const NormalMode& m) {
  return {{"omega", m.omega},
          {"period", m.period},
          {"shape", {{"thigh", m.shape[0]}, {"shank", m.shape[1]}}}};
}

}  // namespace

Json coefficients_json(const Coefficients& c) {
  const auto v = to_array(c);
  Json j = Json::object();
  for (std::size_t i = 0; i < kCoefficientCount; ++i) j[std::string(kCoefficientNames[i])] = v[i];
  return j;
}

Json modes_json(const Coefficients& c, double gravity) {
  Json out;
  out["gravity"] = gravity;
  out["modes"] = Json::array();
  for (const auto& m : normal_modes(c, gravity)) out["modes"].push_back(mode_json(m));
  out["locked"] = mode_json(locked_mode(c, gravity));
  return out;
}

std::string gravity_problem(double gravity) {
  if (std::isfinite(gravity) && gravity > 0.0) return {};
  return "must be a finite number > 0 m/s^2; got " + format_number(gravity);
}

}  // namespace limbmatch
