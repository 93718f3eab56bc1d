#include "enumerate.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <exception>
#include <mutex>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "limbmatch/search/validate.hpp"

namespace limbmatch {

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

constexpr double kInf = std::numeric_limits<double>::infinity();

// Progress of the planning phase, reported per finished outer grid value and,
// inside long inner loops, every 2^16 tuples. The callback may throw to
// cancel (the exception cancels the parallel loops and leaves
// plan_enumeration).
struct Cancelled {};  // thrown by every worker once cancelled


struct Poller {
  const ProgressCallback* callback = nullptr;
  std::size_t total = 1;  // outer grid values of both links
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  std::mutex mutex;

  void poll() {
    if (!callback || !*callback) return;
    std::lock_guard<std::mutex> lock(mutex);
    if (cancelled) throw Cancelled{};
    try {
      (*callback)(std::min(1.0, static_cast<double>(done.load()) / static_cast<double>(total)));
    } catch (...) {
      error = std::current_exception();
      cancelled = true;  // the other workers stop at their next tick
      throw Cancelled{};
    }
  }
  void finished_one() {
    ++done;
    poll();
  }
  // Called once per tuple: polls every 2^16, and stops a worker within 2^10
  // tuples once another one has been cancelled (TBB only stops new tasks).
  void tick(std::uint64_t k) {
    if ((k & 0x3ff) == 0x3ff && cancelled) throw Cancelled{};
    if ((k & 0xffff) == 0xffff) poll();
  }
  std::exception_ptr error;  // what the callback threw
};


// The link's moments accumulated in the order realize() + moments() use
// (fixed point masses, free masses, segments), so that the sums agree bit for
// bit with coefficients(realize(space, x)).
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

double mass_tie(const FreeMass& fm) { return kTieTolerance * std::max(1.0, std::abs(fm.mass.hi)); }
double position_tie(const DesignLink& link) { return kTieTolerance * std::max(1.0, link.length); }

bool within(double x, Range r, double tie) { return x >= r.lo - tie && x <= r.hi + tie; }

// Narrows `t` to where bounds.lo - tie <= a + t * b <= bounds.hi + tie.
bool narrow(Range& t, double a, double b, Range bounds, double tie) {
  if (b == 0.0) return within(a, bounds, tie);
  double lo = (bounds.lo - tie - a) / b, hi = (bounds.hi + tie - a) / b;
  if (b < 0.0) std::swap(lo, hi);
  t.lo = std::max(t.lo, lo);
  t.hi = std::min(t.hi, hi);
  return t.lo <= t.hi;
}

// The absolute positions of a link's free masses from its variables, and
// whether every position variable is in range and every mass on the link.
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

// Which variables of a link are gridded: for eliminate the position variables
// (for full with two free masses all but the last); for grid all of them.
std::vector<std::size_t> gridded_vars(const DesignLink& link, const MatchSpec& match,
                                      const SearchOptions& o) {
  std::vector<std::size_t> out;
  const std::size_t n = link.free.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (o.method == SearchMethod::grid) {
      out.push_back(2 * i);
      out.push_back(2 * i + 1);
    } else if (!(match.level == MatchLevel::full && i + 1 == n)) {
      out.push_back(o.solve == SolveFor::positions ? 2 * i : 2 * i + 1);
    }
  }
  return out;
}

std::vector<GridAxis> link_axes(const DesignLink& link, const std::vector<std::size_t>& vars,
                                const SearchOptions& o) {
  std::vector<GridAxis> axes;
  for (std::size_t v : vars) {
    const FreeMass& fm = link.free[v / 2];
    axes.push_back(v % 2 == 0 ? grid_axis(fm.mass, o.mass_step)
                              : grid_axis(fm.position, o.position_step));
  }
  return axes;
}

std::uint64_t axes_size(const std::vector<GridAxis>& axes) {
  std::uint64_t n = 1;
  for (const auto& a : axes) n *= a.count;
  return n;
}

// Target moments of a link: what its free masses must add to the fixed
// parts, as (M, S, J) = base + lambda * slope - M2 * coupling.
struct LinkTarget {
  double M = 0.0, S = 0.0, J = 0.0;   // at lambda = 1 (kinematic, full: the target)
  double S0 = 0.0, J0 = 0.0;          // similar: S = S0 + lambda * Sl - M2 * Sc
  double Sl = 0.0, Jl = 0.0;
  double Sc = 0.0, Jc = 0.0;          // thigh: M2's share (l1, l1^2); shank: 0
};

// Enumerates a link's grid, the outermost axis in parallel: for each of its
// values i0, make(index, vars, sink) is called for every tuple in increasing
// index with sink = sink_for(i0), and make hands the tuple's rows to sink.
template <class Make, class SinkFor>
void for_each_tuple(const std::vector<std::size_t>& vars, const std::vector<GridAxis>& axes,
                    Make make, SinkFor sink_for, Poller& poller) {
  const std::size_t outer = axes.empty() ? 1 : axes[0].count;
  const std::uint64_t inner = axes.empty() ? 1 : axes_size(axes) / std::max<std::size_t>(1, outer);
  tbb::parallel_for(std::size_t{0}, outer, [&](std::size_t i0) {
    auto sink = sink_for(i0);
    LinkVars x{};
    std::vector<std::size_t> digit(axes.size(), 0);
    if (!axes.empty()) digit[0] = i0;
    for (std::uint64_t k = 0; k < inner; ++k) {
      // Decode k into the inner digits (last axis fastest).
      std::uint64_t rest = k;
      for (std::size_t a = axes.size(); a-- > 1;) {
        digit[a] = rest % axes[a].count;
        rest /= axes[a].count;
      }
      for (std::size_t a = 0; a < axes.size(); ++a) x[vars[a]] = axes[a].value(digit[a]);
      make(static_cast<std::uint64_t>(i0) * inner + k, x, sink);
      poller.tick(k);
    }
    poller.finished_one();
  });
}

// Appends the parts to `out` in order, releasing each part once it is
// copied (the rows exist twice while this runs).
template <class T>
void concatenate(std::vector<std::vector<T>>& parts, std::vector<T>& out) {
  std::size_t n = out.size();
  for (const auto& p : parts) n += p.size();
  out.reserve(n);
  for (auto& p : parts) {
    out.insert(out.end(), p.begin(), p.end());
    std::vector<T>().swap(p);
  }
}

// The rows of a link in increasing index: each outer value's rows are
// collected apart and then concatenated in order, so the result is
// thread-independent.
template <class Row, class Make>
void build_rows(const std::vector<std::size_t>& vars, const std::vector<GridAxis>& axes, Make make,
                std::vector<Row>& rows, Poller& poller) {
  std::vector<std::vector<Row>> parts(axes.empty() ? 1 : axes[0].count);
  for_each_tuple(
      vars, axes, make,
      [&](std::size_t i0) { return [&part = parts[i0]](const Row& r) { part.push_back(r); }; },
      poller);
  concatenate(parts, rows);
}

// 2x2 system of two free masses at r0, r1: m0 r0 + m1 r1 = S, m0 r0^2 + m1 r1^2 = J.
struct TwoMass {
  double det = 0.0, r0 = 0.0, r1 = 0.0;
  void solve(double S, double J, double& m0, double& m1) const {
    m0 = (r1 * r1 * S - r1 * J) / det;
    m1 = (r0 * J - r0 * r0 * S) / det;
  }
};

bool two_mass(const DesignLink& link, const double* r, TwoMass& t) {
  t.r0 = r[0];
  t.r1 = r[1];
  t.det = r[0] * r[1] * (r[1] - r[0]);
  const double L = link.length;
  return std::abs(t.det) > 1e-12 * L * L * L;
}

// Full level, two free masses: given the first position, the second position
// and both masses follow from (M, S, J). Returns false without a solution;
// sets `degenerate` when every mass sits at the first position.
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

// Grid method: can the link's partial assignment (free masses [0, done)) still
// reach moments within [lo, hi]? Remaining masses are bounded by their ranges
// and by the link.
struct MomentBox {
  Range M{-kInf, kInf}, S{-kInf, kInf}, J{-kInf, kInf};
};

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
    LinkVars x{};
    x[0] = axes[0].value(i0);
    std::uint64_t leaves = 0;
    std::function<void(std::size_t, std::uint64_t)> rec = [&](std::size_t v, std::uint64_t idx) {
      if (v == 2 * n) {
        accept(i0, idx, x);
        poller.tick(leaves++);
        return;
      }
      for (std::size_t i = 0; i < axes[v].count; ++i) {
        x[v] = axes[v].value(i);
        if (v % 2 == 1 && v + 1 < 2 * n && !reachable(link, x, (v + 1) / 2, box)) continue;
        rec(v + 1, idx + i * stride[v]);
      }
    };
    rec(1, static_cast<std::uint64_t>(i0) * stride[0]);
    poller.finished_one();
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


// Two masses m0, m1 with given S and J: their positions in closed form.
// With M = m0 + m1, the centre r = S / M and the separation delta,
// J = M r^2 + (m0 m1 / M) delta^2; root 0 puts the second mass distal
// (delta >= 0), root 1 proximal. Returns the number of roots written (0-2);
// sets `degenerate` when a mass is zero (its position is then free).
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

}  // namespace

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
                                 bool keep_rows, const ProgressCallback* progress) {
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
  poller.total = std::max<std::size_t>(1, (ta.empty() ? 1 : ta[0].count) + (sa.empty() ? 1 : sa[0].count));
  if (options.method == SearchMethod::grid) {
    plan.rule = PairRule::residual;
  } else if (options.solve == SolveFor::positions) {
    plan.rule = match.level == MatchLevel::full ? PairRule::always : PairRule::positions;
  } else {
    plan.rule = match.level == MatchLevel::full      ? PairRule::always
                : match.level == MatchLevel::similar ? PairRule::lambda_interval
                                                     : PairRule::m2_interval;
  }
  // Every worker throws Cancelled once the callback has thrown; what leaves
  // is the callback's own exception.
  try {
    if (options.method == SearchMethod::grid)
      plan_grid(plan, ta, sa, poller);
    else if (options.solve == SolveFor::positions)
      plan_positions(plan, tv, ta, sv, sa, poller);
    else
      plan_eliminate(plan, tv, ta, sv, sa, keep_rows, poller);
  } catch (const Cancelled&) {
    std::rethrow_exception(poller.error);
  }
  plan.rows_kept = keep_rows || options.method == SearchMethod::grid ||
                   options.solve == SolveFor::positions;
  if (plan.rows_kept) {
    plan.shank_rows = plan.shank.size();
    plan.thigh_rows = plan.thigh.size();
  }
  return plan;
}

std::uint64_t visit_solutions(const EnumerationPlan& plan, std::size_t begin, std::size_t end,
                              const std::function<void(const SolutionView&)>& visit) {
  const DesignSpace& sp = plan.space;
  const std::size_t n1 = sp.thigh.free.size(), n2 = sp.shank.free.size();
  DesignVector x0(2 * (n1 + n2), 0.0), x1(2 * (n1 + n2), 0.0);
  SolutionView view;
  view.x0 = &x0;
  view.x1 = &x1;
  std::uint64_t found = 0;
  const double l1 = sp.thigh.length, l2 = sp.shank.length;
  const double tol = plan.options.tolerance;
  for (std::size_t si = begin; si < end; ++si) {
    const LinkCandidate& s = plan.shank[si];
    for (std::size_t v = 0; v < 2 * n2; ++v) {
      x0[2 * n1 + v] = s.x0[v];
      x1[2 * n1 + v] = s.x1[v];
    }
    for (const ThighRow& t : plan.thigh) {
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
