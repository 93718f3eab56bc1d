#include "limbmatch/core/checks.hpp"

#include <cmath>

#include "limbmatch/core/format.hpp"

namespace limbmatch {

namespace {

std::string rule(std::string_view words, double bound, std::string_view unit, double x) {
  std::string s(words);
  s += format_number(bound);
  if (!unit.empty()) (s += ' ') += unit;
  return s + "; got " + format_number(x);
}

}  // namespace

std::string check_finite(double x) {
  return std::isfinite(x) ? std::string() : "must be finite; got " + format_number(x);
}

std::string check_positive(double x, std::string_view unit) {
  if (!std::isfinite(x)) return check_finite(x);
  return x > 0.0 ? std::string() : rule("must be > ", 0.0, unit, x);
}

std::string check_at_least(double x, double lo, std::string_view unit) {
  if (!std::isfinite(x)) return check_finite(x);
  return x >= lo ? std::string() : rule("must be >= ", lo, unit, x);
}

std::string check_within(double x, double lo, double hi, std::string_view unit) {
  if (!std::isfinite(x)) return check_finite(x);
  if (x >= lo && x <= hi) return {};
  std::string s = "must lie in [" + format_number(lo) + ", " + format_number(hi) + "]";
  if (!unit.empty()) (s += ' ') += unit;
  return s + "; got " + format_number(x);
}

}  // namespace limbmatch
