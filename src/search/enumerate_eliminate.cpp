// Elimination solving the masses: positions gridded, each link's masses
// solved exactly from its target moments (affine in M2 and lambda).
#include <algorithm>
#include <atomic>
#include <cmath>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "enumerate_methods.hpp"
#include "link_algebra.hpp"

namespace limbmatch::detail {

void plan_eliminate(EnumerationPlan& plan, const std::vector<std::size_t>& thigh_vars,
                    const std::vector<GridAxis>& thigh_axes,
                    const std::vector<std::size_t>& shank_vars,
                    const std::vector<GridAxis>& shank_axes, bool keep, Poller& poller) {
  const DesignSpace& sp = plan.space;
  const Coefficients& t = plan.target;
  const MatchLevel level = plan.match.level;
  const double l1 = sp.thigh.length;
  const LinkMoments f1 = moments(sp.thigh.fixed), f2 = moments(sp.shank.fixed);
  const Range lambda = plan.match.lambda;
  const double lambda_tie = kTieTolerance * std::max(1.0, std::abs(lambda.hi));
  std::atomic<std::uint64_t> degenerate{0};

  LinkTarget st;  // shank
  st.M = t.s - f2.mass;
  st.S = t.d - f2.first;
  st.J = t.a - f2.second;
  st.S0 = -f2.first;
  st.J0 = -f2.second;
  st.Sl = t.d;
  st.Jl = t.a;
  LinkTarget tt;  // thigh
  tt.M = t.k - t.s - f1.mass;
  tt.S = t.e - t.s * l1 - f1.first;
  tt.J = t.f - t.s * l1 * l1 - f1.second;
  tt.S0 = -f1.first;
  tt.J0 = -f1.second;
  tt.Sl = t.e;
  tt.Jl = t.f;
  tt.Sc = l1;
  tt.Jc = l1 * l1;

  const auto make_shank = [&](std::uint64_t idx, LinkVars x, auto& out) {
    double r[kMaxFreePerLink];
    if (!positions_ok(sp.shank, x.data(), r) && level != MatchLevel::full) return;
    LinkCandidate c;
    c.index = idx;
    if (level == MatchLevel::full) {
      bool deg = false;
      if (!solve_last_position(sp.shank, st, x, deg)) {
        if (deg) ++degenerate;
        return;
      }
      if (!positions_ok(sp.shank, x.data(), r) || !masses_ok(sp.shank, x)) return;
      c.x0 = x;
      c.mass0 = link_moments(sp.shank, x.data()).mass;
      out(c);
      return;
    }
    TwoMass tm;
    if (!two_mass(sp.shank, r, tm)) {
      ++degenerate;
      return;
    }
    if (level == MatchLevel::kinematic) {
      tm.solve(st.S, st.J, x[0], x[2]);
      if (!masses_ok(sp.shank, x)) return;
      c.x0 = x;
      c.mass0 = link_moments(sp.shank, x.data()).mass;
    } else {  // similar: masses c + lambda g
      double c0, c1, g0, g1;
      tm.solve(st.S0, st.J0, c0, c1);
      tm.solve(st.Sl, st.Jl, g0, g1);
      Range lam{lambda.lo - lambda_tie, lambda.hi + lambda_tie};
      if (!narrow(lam, c0, g0, sp.shank.free[0].mass, mass_tie(sp.shank.free[0])) ||
          !narrow(lam, c1, g1, sp.shank.free[1].mass, mass_tie(sp.shank.free[1])))
        return;
      c.x0 = x;
      c.x0[0] = c0;
      c.x0[2] = c1;
      c.x1[0] = g0;
      c.x1[2] = g1;
      c.lambda = lam;
      c.mass0 = f2.mass + c0 + c1;
      c.mass1 = g0 + g1;
    }
    out(c);
  };
  const auto make_thigh = [&](std::uint64_t idx, LinkVars x, auto& out) {
    double r[kMaxFreePerLink];
    if (!positions_ok(sp.thigh, x.data(), r) && level != MatchLevel::full) return;
    ThighRow row;
    row.link.index = idx;
    if (level == MatchLevel::full) {
      bool deg = false;
      if (!solve_last_position(sp.thigh, tt, x, deg)) {
        if (deg) ++degenerate;
        return;
      }
      if (!positions_ok(sp.thigh, x.data(), r) || !masses_ok(sp.thigh, x)) return;
      row.link.x0 = x;
      row.m2 = {-kInf, kInf};
      out(row);
      return;
    }
    TwoMass tm;
    if (!two_mass(sp.thigh, r, tm)) {
      ++degenerate;
      return;
    }
    row.link.x0 = x;
    tm.solve(tt.Sc, tt.Jc, row.w[0], row.w[2]);
    if (level == MatchLevel::kinematic) {
      tm.solve(t.e - f1.first, t.f - f1.second, row.u[0], row.u[2]);
      Range m2{-kInf, kInf};
      for (std::size_t i = 0; i < 2; ++i)
        if (!narrow(m2, row.u[2 * i], -row.w[2 * i], sp.thigh.free[i].mass,
                    mass_tie(sp.thigh.free[i])))
          return;
      row.m2 = m2;
    } else {
      tm.solve(tt.S0, tt.J0, row.c[0], row.c[2]);
      tm.solve(tt.Sl, tt.Jl, row.g[0], row.g[2]);
    }
    out(row);
  };

  if (keep) {
    build_rows(shank_vars, shank_axes, make_shank, plan.shank, poller);
    build_rows(thigh_vars, thigh_axes, make_thigh, plan.thigh, poller);
  } else {
    // Counting only: the shank candidates' M2 sorted, then every thigh row
    // counted (with its M2 interval's hits among them) as it is built, so
    // nothing per thigh row is kept.
    std::vector<std::vector<double>> parts(shank_axes.empty() ? 1 : shank_axes[0].count);
    for_each_tuple(
        shank_vars, shank_axes, make_shank,
        [&](std::size_t i0) {
          return [&part = parts[i0]](const LinkCandidate& c) { part.push_back(c.mass0); };
        },
        poller);
    std::vector<double> m2;
    concatenate(parts, m2);
    tbb::parallel_sort(m2.begin(), m2.end());
    struct Tally {
      std::uint64_t rows = 0, pairs = 0;
    };
    std::vector<Tally> tally(thigh_axes.empty() ? 1 : thigh_axes[0].count);
    const bool kinematic = level == MatchLevel::kinematic;
    for_each_tuple(
        thigh_vars, thigh_axes, make_thigh,
        [&](std::size_t i0) {
          // Successive rows of one outer value have close intervals.
          return [&t = tally[i0], &m2, kinematic,
                  hint = SortedHint{}](const ThighRow& row) mutable {
            ++t.rows;
            if (kinematic) t.pairs += count_sorted_in(m2, row.m2, hint);
          };
        },
        poller);
    plan.shank_rows = m2.size();
    for (const Tally& t : tally) {
      plan.thigh_rows += t.rows;
      plan.m2_pairs += t.pairs;
    }
  }
  plan.degenerate = degenerate.load();
}

}  // namespace limbmatch::detail
