#include "limbmatch/model/validate.hpp"

#include <cmath>
#include <utility>

#include "limbmatch/core/checks.hpp"
#include "limbmatch/core/format.hpp"
#include "limbmatch/model/coefficients.hpp"

namespace limbmatch {

namespace {

// "" if x lies on a link of the given length.
std::string check_on_link(double x, double length) {
  if (std::isfinite(x) && x >= 0.0 && x <= length) return {};
  return "must lie on the link, in [0, " + format_number(length) + "] m; got " + format_number(x);
}

// Whether a length is one that positions can be checked against.
bool usable_length(double length) { return std::isfinite(length) && length > 0.0; }

// An open interval (lo, hi) with the field's meaning ("a body mass").
std::string check_open(double x, double lo, double hi, const char* what, const char* unit) {
  if (std::isfinite(x) && x > lo && x < hi) return {};
  return std::string("must be ") + what + " in (" + format_number(lo) + ", " + format_number(hi) +
         ") " + unit + "; got " + format_number(x);
}

}  // namespace

std::vector<InputProblem> validate_parts(const Link& link, double length) {
  std::vector<InputProblem> out;
  const bool on_link = usable_length(length);
  for (std::size_t i = 0; i < link.masses.size(); ++i) {
    const PointMass& p = link.masses[i];
    add_problem(out, check_at_least(p.mass, 0.0, "kg"), "masses", i, "mass");
    if (on_link) add_problem(out, check_on_link(p.position, length), "masses", i, "position");
  }
  for (std::size_t i = 0; i < link.segments.size(); ++i) {
    const Segment& s = link.segments[i];
    add_problem(out, check_at_least(s.mass, 0.0, "kg"), "segments", i, "mass");
    if (on_link) add_problem(out, check_on_link(s.com, length), "segments", i, "com");
    add_problem(out, check_at_least(s.inertia_com, 0.0, "kg m^2"), "segments", i, "inertia_com");
  }
  return out;
}

std::vector<InputProblem> validate(const Link& link) {
  std::vector<InputProblem> out;
  add_problem(out, check_positive(link.length, "m"), "length");
  append_problems(out, "", validate_parts(link, link.length));
  return out;
}

std::vector<InputProblem> validate(const Limb& limb) {
  std::vector<InputProblem> out;
  append_problems(out, "thigh", validate(limb.thigh));
  append_problems(out, "shank", validate(limb.shank));
  if (!out.empty()) return out;
  // The swing is defined only with a positive definite mass matrix at every
  // knee angle: det = J1 J2 + l1^2 (M2 J2 - S2^2) > 0.
  const LinkMoments m1 = moments(limb.thigh), m2 = moments(limb.shank);
  const double l1 = limb.thigh.length;
  // Finite parts can still sum past a double (two masses of 1e308 kg): the
  // coefficients would be infinite.
  for (const auto& [name, m] : {std::pair{"thigh", m1}, std::pair{"shank", m2}})
    if (!std::isfinite(m.mass) || !std::isfinite(m.first) || !std::isfinite(m.second))
      out.push_back({name, "its masses and moments add up beyond a double's range"});
  if (!out.empty()) return out;
  const Coefficients c = coefficients(limb);
  for (double v : to_array(c))
    if (!std::isfinite(v)) {
      out.push_back({"", "its coefficients overflow a double (k = " + format_number(c.k) +
                             " kg, f = " + format_number(c.f) + " kg m^2)"});
      return out;
    }
  if (m2.second <= 0.0) {
    out.push_back({"shank", "carries no mass away from the knee: the swing is undefined"});
  } else {
    const double det = m1.second * m2.second + l1 * l1 * (m2.mass * m2.second - m2.first * m2.first);
    if (!(det > 1e-12 * (m1.second + m2.mass * l1 * l1) * m2.second))
      out.push_back({"", "degenerate limb: a thigh without inertia and a shank with all its mass "
                         "at one point make the mass matrix singular at full extension"});
  }
  return out;
}

std::vector<InputProblem> validate_numbers(const Limb& limb) {
  std::vector<InputProblem> out;
  for (const auto& [link, name] :
       {std::pair{&limb.thigh, "thigh"}, std::pair{&limb.shank, "shank"}}) {
    std::vector<InputProblem> own;
    add_problem(own, check_positive(link->length, "m"), "length");
    for (std::size_t i = 0; i < link->masses.size(); ++i) {
      add_problem(own, check_finite(link->masses[i].mass), "masses", i, "mass");
      add_problem(own, check_finite(link->masses[i].position), "masses", i, "position");
    }
    for (std::size_t i = 0; i < link->segments.size(); ++i) {
      const Segment& s = link->segments[i];
      add_problem(own, check_finite(s.mass), "segments", i, "mass");
      add_problem(own, check_finite(s.com), "segments", i, "com");
      add_problem(own, check_finite(s.inertia_com), "segments", i, "inertia_com");
    }
    append_problems(out, name, own);
  }
  return out;
}

std::vector<InputProblem> validate(const TruncatedCone& cone) {
  std::vector<InputProblem> out;
  add_problem(out, check_positive(cone.length, "m"), "length");
  add_problem(out, check_at_least(cone.radius_proximal, 0.0, "m"), "radius_proximal");
  add_problem(out, check_at_least(cone.radius_distal, 0.0, "m"), "radius_distal");
  add_problem(out, check_positive(cone.density, "kg/m^3"), "density");
  return out;
}

std::vector<InputProblem> validate(const AnthropometrySpec& spec) {
  std::vector<InputProblem> out;
  add_problem(out, check_open(spec.body_mass, 0.0, 500.0, "a body mass", "kg"), "body_mass");
  add_problem(out, check_open(spec.thigh_length, 0.0, 1.5, "a segment length", "m"), "thigh_length");
  add_problem(out, check_open(spec.shank_length, 0.0, 1.5, "a segment length", "m"), "shank_length");
  return out;
}

}  // namespace limbmatch
