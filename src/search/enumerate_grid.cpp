// The grid method: every variable gridded, links pruned by reachable moments
// as each free mass is completed, pairs kept within the relative tolerance.
// The thigh rows can be built a range of slabs at a time (grid_thigh_rows),
// so that a search holds one chunk of them, not all.
#include <algorithm>
#include <cmath>
#include <functional>

#include <tbb/parallel_for.h>

#include "enumerate_methods.hpp"
#include "link_algebra.hpp"

namespace limbmatch {

namespace detail {

namespace {

// Grid enumeration of one link's slabs [first, last) with pruning after each
// completed free mass. A slab is one value of the link's first free mass
// (mass and position variable: axes 0 and 1); its leaves go to
// accept(slab - first, index, x).
template <class Accept>
void grid_link(const DesignLink& link, const std::vector<GridAxis>& axes, const MomentBox& box,
               std::size_t first, std::size_t last, Accept accept, Poller& poller) {
  // Variables are (m0, p0, m1, p1, ...); recurse over free masses.
  const std::size_t n = link.free.size();
  std::vector<std::uint64_t> stride(2 * n, 1);
  for (std::size_t v = 2 * n; v-- > 1;) stride[v - 1] = stride[v] * axes[v].count;
  tbb::parallel_for(first, last, [&](std::size_t slab) {
    if (poller.stopped()) return;
    LinkVars x{};
    const std::size_t i0 = slab / axes[1].count, i1 = slab % axes[1].count;
    x[0] = axes[0].value(i0);
    x[1] = axes[1].value(i1);
    const std::uint64_t base = i0 * stride[0] + i1 * stride[1];
    if (n > 1 && !reachable(link, x, 1, box)) {
      poller.finished_one(stride[1]);
      return;
    }
    // Ticks count visited nodes, not leaves: a pruned subtree can be long.
    std::uint64_t nodes = 0;
    bool stop = false;
    std::function<void(std::size_t, std::uint64_t)> rec = [&](std::size_t v, std::uint64_t idx) {
      stop = stop || poller.tick(nodes++);
      if (stop) return;
      if (v == 2 * n) {
        accept(slab - first, idx, x);
        return;
      }
      for (std::size_t i = 0; i < axes[v].count && !stop; ++i) {
        x[v] = axes[v].value(i);
        if (v % 2 == 1 && v + 1 < 2 * n && !reachable(link, x, (v + 1) / 2, box)) continue;
        rec(v + 1, idx + i * stride[v]);
      }
    };
    rec(2, base);
    if (!stop) poller.finished_one(stride[1]);
  });
}

Range tolerance_range(double t, double tol) {
  const double w = tol * std::abs(t) * (1.0 + 1e-9) + 1e-300;
  return {t - w, t + w};
}

std::size_t slab_count(const std::vector<GridAxis>& axes) { return axes[0].count * axes[1].count; }

// The thigh rows of slabs [first, last) in increasing index.
void thigh_rows(const EnumerationPlan& plan, std::size_t first, std::size_t last,
                std::vector<ThighRow>& out, Poller& poller) {
  const DesignSpace& sp = plan.space;
  const Coefficients& t = plan.target;
  const double tol = plan.options.tolerance;
  const bool full = plan.match.level == MatchLevel::full;
  const double l1 = sp.thigh.length;
  const double m2lo = plan.grid_shank_mass.lo, m2hi = plan.grid_shank_mass.hi;
  const Range E = tolerance_range(t.e, tol), F = tolerance_range(t.f, tol),
              K = tolerance_range(t.k, tol);
  MomentBox tbox;
  tbox.S = {E.lo - m2hi * l1, E.hi - m2lo * l1};
  tbox.J = {F.lo - m2hi * l1 * l1, F.hi - m2lo * l1 * l1};
  if (full) tbox.M = {K.lo - m2hi, K.hi - m2lo};
  std::vector<std::vector<ThighRow>> parts(last - first);
  grid_link(sp.thigh, plan.grid_thigh_axes, tbox, first, last,
            [&](std::size_t part, std::uint64_t idx, const LinkVars& x) {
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
    parts[part].push_back(row);
  }, poller);
  concatenate(parts, out);
}

}  // namespace

void plan_grid(EnumerationPlan& plan, const std::vector<GridAxis>& thigh_axes,
               const std::vector<GridAxis>& shank_axes, bool keep_thigh_rows, Poller& poller) {
  const DesignSpace& sp = plan.space;
  const Coefficients& t = plan.target;
  const double tol = plan.options.tolerance;
  const bool full = plan.match.level == MatchLevel::full;

  MomentBox sbox;
  sbox.S = tolerance_range(t.d, tol);
  sbox.J = tolerance_range(t.a, tol);
  if (full) sbox.M = tolerance_range(t.s, tol);
  std::vector<std::vector<LinkCandidate>> sparts(slab_count(shank_axes));
  grid_link(sp.shank, shank_axes, sbox, 0, sparts.size(),
            [&](std::size_t slab, std::uint64_t idx, const LinkVars& x) {
    if (!reachable(sp.shank, x, sp.shank.free.size(), sbox)) return;
    double r[kMaxFreePerLink];
    if (!positions_ok(sp.shank, x.data(), r)) return;
    LinkCandidate c;
    c.index = idx;
    c.x0 = x;
    c.moments = link_moments(sp.shank, x.data());
    c.mass0 = c.moments.mass;
    sparts[slab].push_back(c);
  }, poller);
  concatenate(sparts, plan.shank);
  plan.grid_thigh_axes = thigh_axes;
  if (plan.shank.empty()) return;
  Range m2{kInf, -kInf};
  for (const auto& c : plan.shank) {
    m2.lo = std::min(m2.lo, c.mass0);
    m2.hi = std::max(m2.hi, c.mass0);
  }
  plan.grid_shank_mass = m2;
  plan.grid_thigh_slabs = slab_count(thigh_axes);
  if (keep_thigh_rows) thigh_rows(plan, 0, plan.grid_thigh_slabs, plan.thigh, poller);
}

}  // namespace detail

std::vector<ThighRow> grid_thigh_rows(const EnumerationPlan& plan, std::size_t first,
                                      std::size_t last, const Cancellation* cancel,
                                      bool* stopped) {
  std::vector<ThighRow> rows;
  detail::Poller poller;
  poller.cancel = cancel;
  last = std::min(last, plan.grid_thigh_slabs);
  if (first < last) detail::thigh_rows(plan, first, last, rows, poller);
  if (stopped) *stopped = poller.cut;
  return rows;
}

}  // namespace limbmatch
