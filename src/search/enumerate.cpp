#include "enumerate.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include <tbb/parallel_for.h>

#include "enumerate_methods.hpp"
#include "link_algebra.hpp"

#include "limbmatch/search/validate.hpp"

namespace limbmatch {

using namespace detail;  // the tuple loops, the per-link algebra and the methods

GridAxis grid_axis(Range r, double step) {
  GridAxis a;
  a.lo = r.lo;
  a.step = step;
  if (!(r.hi >= r.lo) || !(step > 0.0)) return a;
  // The 1e-9 keeps an upper end that lies on the grid (0.4 / 0.05 = 7.999...).
  // A count beyond size_t saturates instead of overflowing the conversion.
  const double n = std::floor(r.width() / step + 1e-9);
  a.count = n < 1e19 ? static_cast<std::size_t>(n) + 1 : SIZE_MAX;
  return a;
}

namespace {

// The first index of xs (partitioned by pred: true, then false) where pred
// is false, found by galloping from `from`: O(log distance) comparisons.
template <class Pred>
std::size_t gallop(const std::vector<double>& xs, std::size_t from, Pred pred) {
  const std::size_t n = xs.size();
  std::size_t lo = 0, hi = n;
  if (from < n && pred(xs[from])) {  // the answer lies right of `from`
    lo = from + 1;
    for (std::size_t step = 1; lo + step - 1 < n; step *= 2) {
      if (!pred(xs[lo + step - 1])) {
        hi = lo + step - 1;
        break;
      }
      lo += step;
    }
  } else {  // at or left of `from`
    hi = std::min(from, n);
    for (std::size_t step = 1; step <= hi; step *= 2) {
      if (pred(xs[hi - step])) {
        lo = hi - step + 1;
        break;
      }
      hi -= step;
    }
  }
  return static_cast<std::size_t>(
      std::partition_point(xs.begin() + static_cast<std::ptrdiff_t>(lo),
                           xs.begin() + static_cast<std::ptrdiff_t>(hi), pred) -
      xs.begin());
}

}  // namespace

std::uint64_t count_sorted_in(const std::vector<double>& sorted_xs, Range r, SortedHint& hint) {
  if (!(r.lo <= r.hi)) return 0;
  hint.lo = gallop(sorted_xs, hint.lo, [lo = r.lo](double x) { return x < lo; });
  hint.hi =
      gallop(sorted_xs, std::max(hint.hi, hint.lo), [hi = r.hi](double x) { return x <= hi; });
  return hint.hi - hint.lo;
}

std::uint64_t link_grid_size(const DesignLink& link, const MatchSpec& match,
                             const SearchOptions& options) {
  std::uint64_t n = 1;
  for (const auto& a : link_axes(link, gridded_vars(link, match, options), options)) {
    if (a.count != 0 && n > UINT64_MAX / a.count) return UINT64_MAX;
    n *= a.count;
  }
  return n;
}

EnumerationPlan plan_enumeration(const DesignSpace& space, const Coefficients& target,
                                 const MatchSpec& match, const SearchOptions& options,
                                 bool keep_rows, const ProgressCallback* progress,
                                 const Cancellation* cancel) {
  throw_if_any("plan_enumeration", validate_search(space, match, options));
  EnumerationPlan plan;
  plan.space = space;
  plan.target = target;
  plan.match = match;
  plan.options = options;
  const auto tv = gridded_vars(space.thigh, match, options);
  const auto sv = gridded_vars(space.shank, match, options);
  const auto ta = link_axes(space.thigh, tv, options);
  const auto sa = link_axes(space.shank, sv, options);
  plan.thigh_grid = axes_size(ta);
  plan.shank_grid = axes_size(sa);
  if (plan.thigh_grid == 0 || plan.shank_grid == 0) return plan;
  Poller poller;
  poller.callback = progress;
  poller.cancel = cancel;
  poller.total = std::max(1.0, static_cast<double>(plan.thigh_grid) + static_cast<double>(plan.shank_grid));
  if (options.method == SearchMethod::grid) {
    plan.rule = PairRule::residual;
  } else if (options.solve == SolveFor::positions) {
    plan.rule = match.level == MatchLevel::full ? PairRule::always : PairRule::positions;
  } else {
    plan.rule = match.level == MatchLevel::full      ? PairRule::always
                : match.level == MatchLevel::similar ? PairRule::lambda_interval
                                                     : PairRule::m2_interval;
  }
  if (options.method == SearchMethod::grid)
    plan_grid(plan, ta, sa, keep_rows, poller);
  else if (options.solve == SolveFor::positions)
    plan_positions(plan, tv, ta, sv, sa, poller);
  else
    plan_eliminate(plan, tv, ta, sv, sa, keep_rows, poller);
  plan.cancelled = poller.cut;
  plan.rows_kept = keep_rows || options.solve == SolveFor::positions;
  if (plan.rows_kept) {
    plan.shank_rows = plan.shank.size();
    plan.thigh_rows = plan.thigh.size();
  } else if (options.method == SearchMethod::grid) {
    plan.shank_rows = plan.shank.size();  // the thigh rows are counted as they are visited
  }
  return plan;
}

bool for_each_thigh_chunk(const EnumerationPlan& plan,
                          const std::function<void(const std::vector<ThighRow>&, double)>& chunk,
                          const Cancellation* cancel, std::size_t chunk_rows) {
  if (plan.rows_kept || plan.options.method != SearchMethod::grid) {
    chunk(plan.thigh, 1.0);
    return !cancelled(cancel);
  }
  // Whole slabs per chunk, as many as keep it near chunk_rows: the
  // count adapts to the rows the last chunk had (slabs differ widely, most
  // pruned away), so memory follows the chunk, not the grid.
  const std::size_t slabs = plan.grid_thigh_slabs;
  std::size_t per_chunk = 1;
  for (std::size_t first = 0; first < slabs;) {
    const std::size_t last = first + std::min(per_chunk, slabs - first);
    bool stopped = false;
    const std::vector<ThighRow> rows = grid_thigh_rows(plan, first, last, cancel, &stopped);
    if (stopped || cancelled(cancel)) return false;
    chunk(rows, static_cast<double>(last) / static_cast<double>(slabs));
    if (rows.size() < chunk_rows / 4 && per_chunk < slabs) per_chunk *= 2;
    else if (rows.size() > chunk_rows && per_chunk > 1) per_chunk /= 2;
    first = last;
  }
  return !cancelled(cancel);
}

std::uint64_t visit_solutions(const EnumerationPlan& plan, std::size_t begin, std::size_t end,
                              const std::function<void(const SolutionView&)>& visit,
                              const Cancellation* cancel) {
  return visit_solutions(plan, plan.thigh, begin, end, visit, cancel);
}

std::uint64_t visit_solutions(const EnumerationPlan& plan, const std::vector<ThighRow>& thigh,
                              std::size_t begin, std::size_t end,
                              const std::function<void(const SolutionView&)>& visit,
                              const Cancellation* cancel) {
  const DesignSpace& sp = plan.space;
  const std::size_t n1 = sp.thigh.free.size(), n2 = sp.shank.free.size();
  DesignVector x0(2 * (n1 + n2), 0.0), x1(2 * (n1 + n2), 0.0);
  SolutionView view;
  view.x0 = &x0;
  view.x1 = &x1;
  std::uint64_t found = 0;
  const double l1 = sp.thigh.length, l2 = sp.shank.length;
  const double tol = plan.options.tolerance;
  std::uint64_t rows = 0;
  for (std::size_t si = begin; si < end; ++si) {
    if (cancelled(cancel)) break;
    const LinkCandidate& s = plan.shank[si];
    for (std::size_t v = 0; v < 2 * n2; ++v) {
      x0[2 * n1 + v] = s.x0[v];
      x1[2 * n1 + v] = s.x1[v];
    }
    for (const ThighRow& t : thigh) {
      // A shank candidate meets every thigh row: poll within the row loop too.
      if ((++rows & 0xfff) == 0 && cancelled(cancel)) return found;
      if (plan.rule == PairRule::positions) {
        const LinkMoments f1 = moments(sp.thigh.fixed);
        LinkVars x = t.link.x0;
        std::array<LinkVars, 2> roots;
        bool deg = false;
        const double S = plan.target.e - s.mass0 * l1 - f1.first;
        const double J = plan.target.f - s.mass0 * l1 * l1 - f1.second;
        const int n = solve_positions(sp.thigh, S, J, x, roots, deg);
        double r[kMaxFreePerLink];
        for (int k = 0; k < n; ++k) {
          if (!positions_ok(sp.thigh, roots[k].data(), r)) continue;
          for (std::size_t v = 0; v < 2 * n1; ++v) x0[v] = roots[k][v];
          view.index = (2 * t.link.index + static_cast<std::uint64_t>(k)) * plan.shank_grid + s.index;
          view.lambda = s.lambda;
          ++found;
          visit(view);
        }
        continue;
      }
      Range lam = s.lambda;
      switch (plan.rule) {
        case PairRule::m2_interval: {
          const double M2 = s.mass0;
          if (!(t.m2.lo <= M2 && M2 <= t.m2.hi)) continue;
          for (std::size_t i = 0; i < n1; ++i) {
            x0[2 * i] = t.u[2 * i] - M2 * t.w[2 * i];
            x0[2 * i + 1] = t.link.x0[2 * i + 1];
          }
          break;
        }
        case PairRule::positions:  // handled above
        case PairRule::always:
          for (std::size_t v = 0; v < 2 * n1; ++v) x0[v] = t.link.x0[v];
          break;
        case PairRule::lambda_interval: {
          bool ok = true;
          for (std::size_t i = 0; i < n1 && ok; ++i) {
            const double a = t.c[2 * i] - s.mass0 * t.w[2 * i];
            const double b = t.g[2 * i] - s.mass1 * t.w[2 * i];
            ok = narrow(lam, a, b, sp.thigh.free[i].mass, mass_tie(sp.thigh.free[i]));
            x0[2 * i] = a;
            x1[2 * i] = b;
            x0[2 * i + 1] = t.link.x0[2 * i + 1];
          }
          if (!ok) continue;
          break;
        }
        case PairRule::residual: {
          if (!(t.m2.lo <= s.mass0 && s.mass0 <= t.m2.hi)) continue;
          const Coefficients c = coefficients(t.link.moments, l1, s.moments, l2);
          if (!(max_relative_residual(c, plan.target, plan.match.level) <= tol)) continue;
          for (std::size_t v = 0; v < 2 * n1; ++v) x0[v] = t.link.x0[v];
          break;
        }
      }
      view.index = t.link.index * plan.shank_grid + s.index;
      view.lambda = lam;
      ++found;
      visit(view);
    }
  }
  return found;
}

}  // namespace limbmatch
