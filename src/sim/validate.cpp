#include "limbmatch/sim/validate.hpp"

#include <cmath>
#include <string>

#include "limbmatch/core/checks.hpp"
#include "limbmatch/core/format.hpp"
#include "limbmatch/sim/simulate.hpp"

namespace limbmatch {

namespace {

std::string vector_text(const Vec2& v) {
  std::string s = "(";  // (appended, not "(" + ...: GCC 12 warns falsely on that)
  s += format_number(v.x());
  s += ", ";
  s += format_number(v.y());
  return s += ')';
}

std::string check_tolerance(double x) {
  if (std::isfinite(x) && x >= 1e-15 && x < 1.0) return {};
  return "must lie in [1e-15, 1); got " + format_number(x);
}

std::string check_count(int n, int lo, const char* extra) {
  if (n >= lo && n <= 1000000) return {};
  return "must be a count in [" + std::to_string(lo) + ", 10^6]" + extra + "; got " +
         std::to_string(n);
}

}  // namespace

std::vector<InputProblem> validate(const Surface& s) {
  std::vector<InputProblem> out;
  add_problem(out, check_within(s.restitution, 0.0, 1.0, ""), "restitution");
  // The JSON names a wall by its x, a ground by its y.
  const char* where = s.kind == SurfaceKind::wall     ? "x"
                      : s.kind == SurfaceKind::ground ? "y"
                                                      : "point";
  if (!s.point.allFinite()) {
    out.push_back({where, "must be finite; got " + vector_text(s.point)});
    return out;
  }
  if (!s.normal.allFinite() || std::abs(s.normal.norm() - 1.0) > 1e-12) {
    out.push_back({"normal", "must be a unit vector; got " + vector_text(s.normal)});
    return out;
  }
  if (s.kind == SurfaceKind::wall && s.normal.y() != 0.0)
    out.push_back({"normal", "a wall's must be horizontal, (-1, 0) or (1, 0); got " +
                                 vector_text(s.normal)});
  if (s.kind == SurfaceKind::ground && s.normal != Vec2(0.0, 1.0))
    out.push_back({"normal", "a ground's must be (0, 1), pointing up; got " + vector_text(s.normal)});
  if (!out.empty()) return out;
  const double hip_gap = surface_gap(s, Vec2::Zero());
  if (hip_gap > 0.0) return out;
  if (s.kind == SurfaceKind::wall && s.point.x() == 0.0)
    out.push_back({"x", "must not be 0: the wall would pass through the hip"});
  else if (s.kind == SurfaceKind::ground && s.point.y() >= 0.0)
    out.push_back({"y", "must be < 0 m (below the hip); got " + format_number(s.point.y())});
  else if (s.kind == SurfaceKind::half_plane)
    out.push_back({"point", "the hip must lie on the free side of the boundary (the normal "
                            "points out of the obstacle); got a hip gap of " +
                                format_number(hip_gap) + " m"});
  else
    out.push_back({"normal", "must point out of the obstacle, to the hip's side; got " +
                                 vector_text(s.normal)});
  return out;
}

std::vector<InputProblem> validate(const Scenario& sc) {
  std::vector<InputProblem> out;
  const InitialState& init = sc.initial;
  add_problem(out, check_finite(init.hip), "initial.hip");
  add_problem(out, check_finite(init.hip_rate), "initial.hip_rate");
  add_problem(out, check_finite(init.knee_rate), "initial.knee_rate");
  if (sc.knee_lock && !(init.knee >= 0.0))
    out.push_back({"initial.knee",
                   "must be >= 0 rad with knee_lock on (the stop forbids hyperextension); got " +
                       format_number(init.knee)});
  else
    add_problem(out, check_finite(init.knee), "initial.knee");
  add_problem(out, check_positive(sc.duration, "s"), "duration");
  add_problem(out, check_positive(sc.sample_interval, "s"), "sample_interval");
  if (std::isfinite(sc.duration) && sc.duration > 0.0 && std::isfinite(sc.sample_interval) &&
      sc.sample_interval > 0.0 &&
      !(sc.duration / sc.sample_interval < static_cast<double>(kMaxSamples)))
    out.push_back({"sample_interval",
                   "gives " + format_number(std::floor(sc.duration / sc.sample_interval) + 1) +
                       " samples over the duration, more than the " +
                       std::to_string(kMaxSamples) + " (" + std::to_string(sizeof(Sample)) +
                       " bytes each, " + std::to_string(kMaxSampleBytes >> 20) +
                       " MiB in all) a simulation holds; choose a larger interval"});
  add_problem(out, check_at_least(sc.gravity, 0.0, "m/s^2"), "gravity");
  for (std::size_t i = 0; i < sc.surfaces.size(); ++i)
    if (const auto problems = validate(sc.surfaces[i]); !problems.empty())
      append_problems(out, index_path("surfaces", i), problems);
  add_problem(out, check_tolerance(sc.tolerance.relative), "tolerance.relative");
  add_problem(out, check_tolerance(sc.tolerance.absolute), "tolerance.absolute");
  add_problem(out, check_count(sc.stop.after_events, 0, " (0 = never)"), "stop.after_events");
  add_problem(out, check_count(sc.max_events, 1, ""), "max_events");
  add_problem(out, check_positive(sc.max_step, "s"), "max_step");
  add_problem(out, check_count(sc.max_steps, 1, ""), "max_steps");
  for (std::size_t i = 0; i < sc.torques.size(); ++i) {
    const TorqueKnot& k = sc.torques[i];
    add_problem(out, check_finite(k.t), "torques", i, "t");
    add_problem(out, check_finite(k.hip), "torques", i, "hip");
    add_problem(out, check_finite(k.knee), "torques", i, "knee");
    if (i > 0 && !(k.t > sc.torques[i - 1].t) && std::isfinite(k.t))
      add_problem(out,
                  "must be greater than the previous knot's " + format_number(sc.torques[i - 1].t) +
                      " s; got " + format_number(k.t),
                  "torques", i, "t");
  }
  return out;
}

}  // namespace limbmatch
