#include "limbmatch/sim/scenario.hpp"

#include <algorithm>

namespace limbmatch {

Surface make_wall(double x, double restitution, KneeImpact knee) {
  Surface s;
  s.kind = SurfaceKind::wall;
  s.point = Vec2(x, 0.0);
  s.normal = Vec2(x > 0.0 ? -1.0 : 1.0, 0.0);
  s.restitution = restitution;
  s.knee = knee;
  return s;
}

Surface make_ground(double y, double restitution, KneeImpact knee) {
  Surface s;
  s.kind = SurfaceKind::ground;
  s.point = Vec2(0.0, y);
  s.normal = Vec2(0.0, 1.0);
  s.restitution = restitution;
  s.knee = knee;
  return s;
}

JointTorques torques_at(const std::vector<TorqueKnot>& table, double t) {
  if (table.empty()) return {};
  // Written so that a NaN time (the starting-step probe of an integrator
  // whose derivatives overflowed) takes the first knot: the search below
  // would find no knot above it and read past the table's end.
  if (!(t > table.front().t)) return {table.front().hip, table.front().knee};
  if (t >= table.back().t) return {table.back().hip, table.back().knee};
  const auto hi = std::upper_bound(table.begin(), table.end(), t,
                                   [](double x, const TorqueKnot& k) { return x < k.t; });
  const auto lo = hi - 1;
  const double w = (t - lo->t) / (hi->t - lo->t);
  return {lo->hip + w * (hi->hip - lo->hip), lo->knee + w * (hi->knee - lo->knee)};
}

std::string_view to_string(StepperKind kind) {
  switch (kind) {
    case StepperKind::dop853: return "dop853";
    case StepperKind::dopri5: return "dopri5";
    case StepperKind::bulirsch_stoer: return "bulirsch_stoer";
  }
  return "?";
}

}  // namespace limbmatch
