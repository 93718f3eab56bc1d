// The grid method: every variable gridded, links pruned by reachable moments
// as each free mass is completed, pairs kept within the relative tolerance.
#include <algorithm>
#include <cmath>
#include <functional>

#include <tbb/parallel_for.h>

#include "enumerate_methods.hpp"
#include "link_algebra.hpp"

namespace limbmatch::detail {

// Grid enumeration of one link with pruning after each completed free mass.
template <class Accept>
void grid_link(const DesignLink& link, const std::vector<GridAxis>& axes, const MomentBox& box,
               Accept accept, Poller& poller) {
  // Variables are (m0, p0, m1, p1, ...); recurse over free masses.
  const std::size_t n = link.free.size();
  std::vector<std::uint64_t> stride(2 * n, 1);
  for (std::size_t v = 2 * n; v-- > 1;) stride[v - 1] = stride[v] * axes[v].count;
  const std::size_t outer = axes[0].count;
  tbb::parallel_for(std::size_t{0}, outer, [&](std::size_t i0) {
    if (poller.stopped()) return;
    LinkVars x{};
    x[0] = axes[0].value(i0);
    // Ticks count visited nodes, not leaves: a pruned subtree can be long.
    std::uint64_t nodes = 0;
    bool stop = false;
    std::function<void(std::size_t, std::uint64_t)> rec = [&](std::size_t v, std::uint64_t idx) {
      stop = stop || poller.tick(nodes++);
      if (stop) return;
      if (v == 2 * n) {
        accept(i0, idx, x);
        return;
      }
      for (std::size_t i = 0; i < axes[v].count && !stop; ++i) {
        x[v] = axes[v].value(i);
        if (v % 2 == 1 && v + 1 < 2 * n && !reachable(link, x, (v + 1) / 2, box)) continue;
        rec(v + 1, idx + i * stride[v]);
      }
    };
    rec(1, static_cast<std::uint64_t>(i0) * stride[0]);
    if (!stop) poller.finished_one(stride[0]);
  });
}

Range tolerance_range(double t, double tol) {
  const double w = tol * std::abs(t) * (1.0 + 1e-9) + 1e-300;
  return {t - w, t + w};
}

void plan_grid(EnumerationPlan& plan, const std::vector<GridAxis>& thigh_axes,
               const std::vector<GridAxis>& shank_axes, Poller& poller) {
  const DesignSpace& sp = plan.space;
  const Coefficients& t = plan.target;
  const double tol = plan.options.tolerance;
  const bool full = plan.match.level == MatchLevel::full;
  const double l1 = sp.thigh.length;

  MomentBox sbox;
  sbox.S = tolerance_range(t.d, tol);
  sbox.J = tolerance_range(t.a, tol);
  if (full) sbox.M = tolerance_range(t.s, tol);
  std::vector<std::vector<LinkCandidate>> sparts(shank_axes[0].count);
  grid_link(sp.shank, shank_axes, sbox, [&](std::size_t i0, std::uint64_t idx, const LinkVars& x) {
    if (!reachable(sp.shank, x, sp.shank.free.size(), sbox)) return;
    double r[kMaxFreePerLink];
    if (!positions_ok(sp.shank, x.data(), r)) return;
    LinkCandidate c;
    c.index = idx;
    c.x0 = x;
    c.moments = link_moments(sp.shank, x.data());
    c.mass0 = c.moments.mass;
    sparts[i0].push_back(c);
  }, poller);
  concatenate(sparts, plan.shank);
  if (plan.shank.empty()) return;

  double m2lo = kInf, m2hi = -kInf;
  for (const auto& c : plan.shank) {
    m2lo = std::min(m2lo, c.mass0);
    m2hi = std::max(m2hi, c.mass0);
  }
  const Range E = tolerance_range(t.e, tol), F = tolerance_range(t.f, tol),
              K = tolerance_range(t.k, tol);
  MomentBox tbox;
  tbox.S = {E.lo - m2hi * l1, E.hi - m2lo * l1};
  tbox.J = {F.lo - m2hi * l1 * l1, F.hi - m2lo * l1 * l1};
  if (full) tbox.M = {K.lo - m2hi, K.hi - m2lo};
  std::vector<std::vector<ThighRow>> tparts(thigh_axes[0].count);
  grid_link(sp.thigh, thigh_axes, tbox, [&](std::size_t i0, std::uint64_t idx, const LinkVars& x) {
    double r[kMaxFreePerLink];
    if (!positions_ok(sp.thigh, x.data(), r)) return;
    ThighRow row;
    row.link.index = idx;
    row.link.x0 = x;
    row.link.moments = link_moments(sp.thigh, x.data());
    row.link.mass0 = row.link.moments.mass;
    // M2 for which e, f (and k) are within the (slackened) tolerance.
    const LinkMoments& m = row.link.moments;
    Range m2{m2lo - 1e-9 * (1.0 + m2hi), m2hi + 1e-9 * (1.0 + m2hi)};
    if (!narrow(m2, m.first, l1, E, 0.0) || !narrow(m2, m.second, l1 * l1, F, 0.0)) return;
    if (full && !narrow(m2, m.mass, 1.0, K, 0.0)) return;
    row.m2 = m2;
    tparts[i0].push_back(row);
  }, poller);
  concatenate(tparts, plan.thigh);
}

}  // namespace limbmatch::detail
