#include "limbmatch/model/limb.hpp"

#include <numbers>

namespace limbmatch {

LinkMoments moments(const PointMass& p) {
  return {p.mass, p.mass * p.position, p.mass * p.position * p.position};
}

LinkMoments moments(const Segment& s) {
  return {s.mass, s.mass * s.com, s.inertia_com + s.mass * s.com * s.com};
}

LinkMoments moments(const Link& link) {
  LinkMoments m;
  for (const auto& p : link.masses) m += moments(p);
  for (const auto& s : link.segments) m += moments(s);
  return m;
}

Segment segment_from_proximal_inertia(double mass, double com, double inertia_proximal) {
  return {mass, com, inertia_proximal - mass * com * com};
}

Segment truncated_cone(const TruncatedCone& cone, ConeInertia model) {
  // Radius r(x) = R1 + (R2 - R1) x on x = s / L in [0, 1]; area pi r^2.
  // The integrals of r^2 x^n and r^4 over [0, 1] in closed form.
  const double L = cone.length, R1 = cone.radius_proximal, R2 = cone.radius_distal;
  const double rho = cone.density, pi = std::numbers::pi;
  const double i0 = (R1 * R1 + R1 * R2 + R2 * R2) / 3.0;               // int r^2
  const double i1 = (R1 * R1 + 2.0 * R1 * R2 + 3.0 * R2 * R2) / 12.0;  // int r^2 x
  const double i2 = (R1 * R1 + 3.0 * R1 * R2 + 6.0 * R2 * R2) / 30.0;  // int r^2 x^2
  const double i4 = (R1 * R1 * R1 * R1 + R1 * R1 * R1 * R2 + R1 * R1 * R2 * R2 +
                     R1 * R2 * R2 * R2 + R2 * R2 * R2 * R2) /
                    5.0;  // int r^4
  const double mass = rho * pi * L * i0;
  const double first = rho * pi * L * L * i1;
  double second = rho * pi * L * L * L * i2;
  if (model == ConeInertia::solid) second += rho * pi * L * i4 / 4.0;
  if (mass <= 0.0) return {0.0, 0.0, 0.0};
  const double com = first / mass;
  return {mass, com, second - mass * com * com};
}

double total_mass(const Limb& limb) {
  return moments(limb.thigh).mass + moments(limb.shank).mass;
}

}  // namespace limbmatch
