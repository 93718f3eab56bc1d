// Elimination solving the positions: masses gridded, each link's two
// positions solved in closed form from its target first and second moments.
#include <algorithm>
#include <atomic>

#include <tbb/parallel_for.h>

#include "enumerate_methods.hpp"
#include "link_algebra.hpp"

namespace limbmatch::detail {

void plan_positions(EnumerationPlan& plan, const std::vector<std::size_t>& thigh_vars,
                    const std::vector<GridAxis>& thigh_axes,
                    const std::vector<std::size_t>& shank_vars,
                    const std::vector<GridAxis>& shank_axes, Poller& poller) {
  const DesignSpace& sp = plan.space;
  const Coefficients& t = plan.target;
  const bool full = plan.match.level == MatchLevel::full;
  const double l1 = sp.thigh.length;
  const LinkMoments f1 = moments(sp.thigh.fixed), f2 = moments(sp.shank.fixed);
  std::atomic<std::uint64_t> degenerate{0};
  plan.shank_grid *= 2;  // two roots per mass tuple
  const double M2 = t.s - f2.mass, M1 = t.k - t.s - f1.mass;
  auto solved = [&](const DesignLink& link, std::uint64_t idx, LinkVars x, double S, double J,
                    auto&& emit) {
    std::array<LinkVars, 2> roots;
    bool deg = false;
    const int n = solve_positions(link, S, J, x, roots, deg);
    if (deg) ++degenerate;
    double r[kMaxFreePerLink];
    for (int k = 0; k < n; ++k)
      if (masses_ok(link, roots[k]) && positions_ok(link, roots[k].data(), r))
        emit(2 * idx + static_cast<std::uint64_t>(k), roots[k]);
  };
  build_rows(
      shank_vars, shank_axes,
      [&](std::uint64_t idx, LinkVars x, auto& out) {
        if (full) x[2] = M2 - x[0];
        solved(sp.shank, idx, x, t.d - f2.first, t.a - f2.second,
               [&](std::uint64_t i, const LinkVars& y) {
                 LinkCandidate c;
                 c.index = i;
                 c.x0 = y;
                 c.mass0 = link_moments(sp.shank, y.data()).mass;
                 out(c);
               });
      },
      plan.shank, poller);
  build_rows(
      thigh_vars, thigh_axes,
      [&](std::uint64_t idx, LinkVars x, auto& out) {
        if (full) {
          x[2] = M1 - x[0];
          solved(sp.thigh, idx, x, t.e - t.s * l1 - f1.first, t.f - t.s * l1 * l1 - f1.second,
                 [&](std::uint64_t i, const LinkVars& y) {
                   ThighRow row;
                   row.link.index = i;
                   row.link.x0 = y;
                   out(row);
                 });
          return;
        }
        if (!masses_ok(sp.thigh, x)) return;
        if (x[0] == 0.0 || x[2] == 0.0) {
          ++degenerate;
          return;
        }
        ThighRow row;  // positions solved per pair
        row.link.index = idx;
        row.link.x0 = x;
        out(row);
      },
      plan.thigh, poller);
  plan.degenerate = degenerate.load();
}

}  // namespace limbmatch::detail
