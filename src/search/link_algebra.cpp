#include "link_algebra.hpp"

namespace limbmatch::detail {

LinkMoments link_moments(const DesignLink& link, const double* vars) {
  LinkMoments m;
  for (const auto& p : link.fixed.masses) m += moments(p);
  double previous = 0.0;
  for (std::size_t i = 0; i < link.free.size(); ++i) {
    const double p = vars[2 * i + 1];
    const double r = link.free[i].anchor == PositionAnchor::previous ? previous + p : p;
    previous = r;
    m += moments(PointMass{vars[2 * i], r});
  }
  for (const auto& s : link.fixed.segments) m += moments(s);
  return m;
}

bool narrow(Range& t, double a, double b, Range bounds, double tie) {
  if (b == 0.0) return within(a, bounds, tie);
  double lo = (bounds.lo - tie - a) / b, hi = (bounds.hi + tie - a) / b;
  if (b < 0.0) std::swap(lo, hi);
  t.lo = std::max(t.lo, lo);
  t.hi = std::min(t.hi, hi);
  return t.lo <= t.hi;
}

bool positions_ok(const DesignLink& link, const double* vars, double* r) {
  const double ptie = position_tie(link);
  double previous = 0.0;
  for (std::size_t i = 0; i < link.free.size(); ++i) {
    const double p = vars[2 * i + 1];
    if (!within(p, link.free[i].position, ptie)) return false;
    r[i] = link.free[i].anchor == PositionAnchor::previous ? previous + p : p;
    previous = r[i];
    if (!within(r[i], Range{0.0, link.length}, ptie)) return false;
  }
  return true;
}

bool two_mass(const DesignLink& link, const double* r, TwoMass& t) {
  t.r0 = r[0];
  t.r1 = r[1];
  t.det = r[0] * r[1] * (r[1] - r[0]);
  const double L = link.length;
  return std::abs(t.det) > 1e-12 * L * L * L;
}

bool solve_last_position(const DesignLink& link, const LinkTarget& tg, LinkVars& x,
                         bool& degenerate) {
  const double r0 = x[1];  // the first mass is measured from the joint either way
  const double Sp = tg.S - tg.M * r0;
  const double Jp = tg.J - 2.0 * r0 * tg.S + r0 * r0 * tg.M;
  const double scale = std::max(1e-300, std::abs(tg.J) + std::abs(tg.S) * link.length);
  if (std::abs(Sp) <= 1e-12 * scale && std::abs(Jp) <= 1e-12 * scale) {
    degenerate = true;
    return false;
  }
  if (!(Jp > 0.0) || Sp == 0.0) return false;
  const double u = Jp / Sp;
  const double m1 = Sp * Sp / Jp;
  x[0] = tg.M - m1;
  x[2] = m1;
  x[3] = link.free[1].anchor == PositionAnchor::previous ? u : r0 + u;
  return true;
}

bool masses_ok(const DesignLink& link, const LinkVars& x) {
  for (std::size_t i = 0; i < link.free.size(); ++i)
    if (!within(x[2 * i], link.free[i].mass, mass_tie(link.free[i]))) return false;
  return true;
}

bool reachable(const DesignLink& link, const LinkVars& x, std::size_t done, const MomentBox& box) {
  LinkMoments part = moments(link.fixed);
  double previous = 0.0;
  for (std::size_t i = 0; i < done; ++i) {
    const double p = x[2 * i + 1];
    const double r = link.free[i].anchor == PositionAnchor::previous ? previous + p : p;
    previous = r;
    part += moments(PointMass{x[2 * i], r});
  }
  double Mlo = part.mass, Mhi = part.mass, Slo = part.first, Shi = part.first, Jlo = part.second,
         Jhi = part.second;
  for (std::size_t i = done; i < link.free.size(); ++i) {
    const FreeMass& fm = link.free[i];
    const double rlo = fm.anchor == PositionAnchor::joint ? fm.position.lo : fm.position.lo;
    const double rhi = link.length;
    Mlo += fm.mass.lo;
    Mhi += fm.mass.hi;
    Slo += fm.mass.lo * rlo;
    Shi += fm.mass.hi * rhi;
    Jlo += fm.mass.lo * rlo * rlo;
    Jhi += fm.mass.hi * rhi * rhi;
  }
  const double eps = 1e-9;  // pruning must never reject what round-off could accept
  auto meets = [eps](double lo, double hi, Range want) {
    const double slack = eps * (std::abs(want.lo) + std::abs(want.hi) + 1.0);
    return hi >= want.lo - slack && lo <= want.hi + slack;
  };
  return meets(Mlo, Mhi, box.M) && meets(Slo, Shi, box.S) && meets(Jlo, Jhi, box.J);
}

int solve_positions(const DesignLink& link, double S, double J, LinkVars& x,
                    std::array<LinkVars, 2>& out, bool& degenerate) {
  const double m0 = x[0], m1 = x[2], M = m0 + m1;
  if (m0 == 0.0 || m1 == 0.0) {
    degenerate = true;
    return 0;
  }
  const double L = link.length;
  double d2 = (J - S * S / M) * M / (m0 * m1);
  // A separation that is zero up to round-off is zero (one root).
  if (d2 < 0.0 && d2 > -kTieTolerance * L * L) d2 = 0.0;
  if (d2 < 0.0) return 0;
  const double delta = std::sqrt(d2), centre = S / M;
  int n = 0;
  for (double dl : {delta, -delta}) {
    if (n == 1 && delta == 0.0) break;
    LinkVars y = x;
    const double r0 = centre - (m1 / M) * dl, r1 = centre + (m0 / M) * dl;
    y[1] = r0;
    y[3] = link.free[1].anchor == PositionAnchor::previous ? r1 - r0 : r1;
    out[n++] = y;
  }
  return n;
}

}  // namespace limbmatch::detail
