#include "limbmatch/search/design_space.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace limbmatch {

std::string position_variable_name(const FreeMass& fm) {
  std::string out = fm.name;
  if (out.size() > 1 && out[0] == 'm') {
    out[0] = 'l';
    return out;
  }
  out.append(fm.anchor == PositionAnchor::previous ? "_offset" : "_position");
  return out;
}

std::vector<double> absolute_positions(const DesignLink& link, const double* vars) {
  std::vector<double> out(link.free.size());
  double previous = 0.0;
  for (std::size_t i = 0; i < link.free.size(); ++i) {
    const double p = vars[2 * i + 1];
    out[i] = link.free[i].anchor == PositionAnchor::previous ? previous + p : p;
    previous = out[i];
  }
  return out;
}

namespace {

Link realize_link(const DesignLink& link, const double* vars) {
  Link out = link.fixed;
  out.length = link.length;
  const auto pos = absolute_positions(link, vars);
  for (std::size_t i = 0; i < link.free.size(); ++i) out.masses.push_back({vars[2 * i], pos[i]});
  return out;
}

bool link_admissible(const DesignLink& link, const double* vars, double tie) {
  const auto pos = absolute_positions(link, vars);
  for (std::size_t i = 0; i < link.free.size(); ++i) {
    const FreeMass& fm = link.free[i];
    const double m = vars[2 * i], p = vars[2 * i + 1];
    const double mtol = tie * std::max(1.0, std::abs(fm.mass.hi));
    const double ptol = tie * std::max(1.0, link.length);
    if (m < fm.mass.lo - mtol || m > fm.mass.hi + mtol) return false;
    if (p < fm.position.lo - ptol || p > fm.position.hi + ptol) return false;
    if (pos[i] < -ptol || pos[i] > link.length + ptol) return false;
  }
  return true;
}

// A vector of another space's length would be read past its end: refused
// (a programming error of the caller's, not bad input).
void require_size(const DesignSpace& space, const DesignVector& x, const char* what) {
  if (x.size() != space.variable_count())
    throw std::invalid_argument(std::string(what) + ": a design vector of " +
                                std::to_string(x.size()) + " values for a space of " +
                                std::to_string(space.variable_count()) + " variables");
}

}  // namespace

Limb realize(const DesignSpace& space, const DesignVector& x) {
  require_size(space, x, "realize");
  const double* v = x.data();
  Limb limb;
  limb.thigh = realize_link(space.thigh, v);
  limb.shank = realize_link(space.shank, v + 2 * space.thigh.free.size());
  return limb;
}

namespace {

// Snaps one link's variables (a mass and a position variable per free mass)
// that lie past a bound by at most `tie` onto it; an absolute position within `tie` past
// the link's ends is moved onto the end.
void snap_link(const DesignLink& link, double* vars, double tie) {
  // Only values past a bound move: one inside its range is reported as found
  // (a refined design's residual of 1e-12 would not survive a 1e-9 move).
  auto snap = [](double v, double lo, double hi, double tol) {
    if (v < lo && lo - v <= tol) return lo;
    if (v > hi && v - hi <= tol) return hi;
    return v;
  };
  double previous = 0.0;
  for (std::size_t i = 0; i < link.free.size(); ++i) {
    const FreeMass& fm = link.free[i];
    const double mtol = tie * std::max(1.0, std::abs(fm.mass.hi));
    const double ptol = tie * std::max(1.0, link.length);
    double& m = vars[2 * i];
    double& p = vars[2 * i + 1];
    m = snap(m, fm.mass.lo, fm.mass.hi, mtol);
    p = snap(p, fm.position.lo, fm.position.hi, ptol);
    const double origin = fm.anchor == PositionAnchor::previous && i > 0 ? previous : 0.0;
    double absolute = origin + p;
    if (absolute > link.length && absolute - link.length <= ptol) {
      absolute = link.length;
      p = link.length - origin;
    } else if (absolute < 0.0 && -absolute <= ptol) {
      absolute = 0.0;
      p = -origin;
    }
    previous = absolute;
  }
}

}  // namespace

DesignVector snapped_to_bounds(const DesignSpace& space, DesignVector x, double tie) {
  require_size(space, x, "snapped_to_bounds");
  snap_link(space.thigh, x.data(), tie);
  snap_link(space.shank, x.data() + 2 * space.thigh.free.size(), tie);
  return x;
}

bool same_design(const DesignVector& a, const DesignVector& b, double tolerance) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(std::abs(a[i] - b[i]) <= tolerance * std::max(1.0, std::abs(a[i])))) return false;
  return true;
}

bool admissible(const DesignSpace& space, const DesignVector& x, double tie) {
  const double* v = x.data();
  return x.size() == space.variable_count() && link_admissible(space.thigh, v, tie) &&
         link_admissible(space.shank, v + 2 * space.thigh.free.size(), tie);
}

std::string Objective::name() const {
  switch (kind) {
    case ObjectiveKind::min_mass: return "min_mass";
    case ObjectiveKind::max_mass: return "max_mass";
    case ObjectiveKind::min_ratio: return "min_ratio";
    case ObjectiveKind::max_ratio: return "max_ratio";
    case ObjectiveKind::closest: return "closest";
  }
  return "unknown";
}

namespace {

double link_mass(const DesignLink& link, const double* vars) {
  double m = moments(link.fixed).mass;
  for (std::size_t i = 0; i < link.free.size(); ++i) m += vars[2 * i];
  return m;
}

}  // namespace

double design_total_mass(const DesignSpace& space, const DesignVector& x) {
  require_size(space, x, "design_total_mass");
  return link_mass(space.thigh, x.data()) +
         link_mass(space.shank, x.data() + 2 * space.thigh.free.size());
}

double residual_limb_mass(const DesignLink& link) {
  double m = 0.0;
  for (std::size_t i = 0; i < link.mass_roles.size() && i < link.fixed.masses.size(); ++i)
    if (link.mass_roles[i] == PartRole::residual_limb) m += link.fixed.masses[i].mass;
  for (std::size_t i = 0; i < link.segment_roles.size() && i < link.fixed.segments.size(); ++i)
    if (link.segment_roles[i] == PartRole::residual_limb) m += link.fixed.segments[i].mass;
  return m;
}

double design_prosthesis_mass(const DesignSpace& space, const DesignVector& x) {
  return design_total_mass(space, x) - residual_limb_mass(space.thigh) -
         residual_limb_mass(space.shank);
}

double design_mass_ratio(const DesignSpace& space, const DesignVector& x) {
  require_size(space, x, "design_mass_ratio");
  return link_mass(space.thigh, x.data()) /
         link_mass(space.shank, x.data() + 2 * space.thigh.free.size());
}

double objective_value(const DesignSpace& space, const Objective& obj, const DesignVector& x) {
  switch (obj.kind) {
    case ObjectiveKind::min_mass: return design_total_mass(space, x);
    case ObjectiveKind::max_mass: return -design_total_mass(space, x);
    case ObjectiveKind::min_ratio: return design_mass_ratio(space, x);
    case ObjectiveKind::max_ratio: return -design_mass_ratio(space, x);
    case ObjectiveKind::closest: {
      require_size(space, x, "objective_value");
      require_size(space, obj.target, "objective_value (the closest objective's target)");
      // Squared distance, each variable relative to its range's width.
      double d2 = 0.0;
      std::size_t i = 0;
      for (const DesignLink* link : {&space.thigh, &space.shank})
        for (const FreeMass& fm : link->free) {
          const double wm = fm.mass.width() > 0 ? fm.mass.width() : 1.0;
          const double wp = fm.position.width() > 0 ? fm.position.width() : 1.0;
          const double dm = (x[i] - obj.target[i]) / wm, dp = (x[i + 1] - obj.target[i + 1]) / wp;
          d2 += dm * dm + dp * dp;
          i += 2;
        }
      return d2;
    }
  }
  return 0.0;
}

}  // namespace limbmatch
