#include "limbmatch/search.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include "limbmatch/count.hpp"
#include "limbmatch/enumerate.hpp"

namespace limbmatch {

std::string to_string(SearchMethod m) { return m == SearchMethod::grid ? "grid" : "eliminate"; }
std::string to_string(SolveFor s) { return s == SolveFor::positions ? "positions" : "masses"; }

std::uint64_t grid_points(const DesignSpace& space, const MatchSpec& match,
                          const SearchOptions& options) {
  const std::uint64_t a = link_grid_size(space.thigh, match, options);
  const std::uint64_t b = link_grid_size(space.shank, match, options);
  if (a != 0 && b > UINT64_MAX / a) return UINT64_MAX;
  return a * b;
}

namespace {

// A well-mixed hash of the grid index: the sample is the solutions with the
// smallest hashes, whatever order they arrive in.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Strict order used for every tie: by index, then by lambda.
bool earlier(const KeptDesign& a, const KeptDesign& b) {
  return a.index != b.index ? a.index < b.index : a.lambda < b.lambda;
}

// a dominates b: no heavier, no lower ratio, and better in one or earlier.
bool dominates(const KeptDesign& a, const KeptDesign& b) {
  if (!(a.total_mass <= b.total_mass && a.mass_ratio >= b.mass_ratio)) return false;
  return a.total_mass < b.total_mass || a.mass_ratio > b.mass_ratio || earlier(a, b);
}

struct SampleEntry {
  std::uint64_t hash;
  KeptDesign design;
};
bool sample_less(const SampleEntry& a, const SampleEntry& b) {
  return a.hash != b.hash ? a.hash < b.hash : earlier(a.design, b.design);
}

// What one worker keeps; merged associatively, independent of order.
struct Keeper {
  std::uint64_t solutions = 0;
  std::vector<ObjectiveBest> best;
  std::vector<KeptDesign> pareto;
  std::vector<SampleEntry> sample;  // max-heap by sample_less

  void offer_best(std::size_t i, double value, const KeptDesign& d) {
    ObjectiveBest& b = best[i];
    if (!b.found || value < b.value || (value == b.value && earlier(d, b.design))) {
      b.found = true;
      b.value = value;
      b.design = d;
    }
  }
  void offer_pareto(const KeptDesign& d) {
    for (const auto& p : pareto)
      if (dominates(p, d)) return;
    pareto.erase(std::remove_if(pareto.begin(), pareto.end(),
                                [&](const KeptDesign& p) { return dominates(d, p); }),
                 pareto.end());
    pareto.push_back(d);
  }
  void offer_sample(std::size_t n, SampleEntry e) {
    if (n == 0) return;
    if (sample.size() < n) {
      sample.push_back(std::move(e));
      std::push_heap(sample.begin(), sample.end(), sample_less);
    } else if (sample_less(e, sample.front())) {
      std::pop_heap(sample.begin(), sample.end(), sample_less);
      sample.back() = std::move(e);
      std::push_heap(sample.begin(), sample.end(), sample_less);
    }
  }
  void merge(const Keeper& o, std::size_t n) {
    solutions += o.solutions;
    for (std::size_t i = 0; i < best.size(); ++i)
      if (o.best[i].found) offer_best(i, o.best[i].value, o.best[i].design);
    for (const auto& p : o.pareto) offer_pareto(p);
    for (const auto& s : o.sample) offer_sample(n, s);
  }
};

struct Context {
  const EnumerationPlan& plan;
  const std::vector<Objective>& objectives;
  std::size_t sample;
};

KeptDesign make_design(const DesignSpace& space, const SolutionView& v, double lambda,
                       DesignVector& x) {
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = (*v.x0)[i] + lambda * (*v.x1)[i];
  KeptDesign d;
  d.index = v.index;
  d.x = x;
  d.lambda = lambda;
  d.total_mass = design_total_mass(space, x);
  d.mass_ratio = design_mass_ratio(space, x);
  return d;
}

void keep(const Context& ctx, const SolutionView& v, Keeper& k, DesignVector& x) {
  const DesignSpace& space = ctx.plan.space;
  ++k.solutions;
  const bool similar = ctx.plan.match.level == MatchLevel::similar;
  auto set = [&](double lambda) {
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = (*v.x0)[i] + lambda * (*v.x1)[i];
  };
  if (!similar) {
    set(1.0);
    const KeptDesign d = make_design(space, v, 1.0, x);
    for (std::size_t i = 0; i < ctx.objectives.size(); ++i)
      k.offer_best(i, objective_value(space, ctx.objectives[i], d.x), d);
    k.offer_pareto(d);
    k.offer_sample(ctx.sample, {splitmix64(v.index), d});
    return;
  }
  // Similar: masses are affine in lambda over [lo, hi]. Total mass is linear
  // and the mass ratio a quotient of affine functions, so both are extreme at
  // an end; the closest-design distance is quadratic, minimised at its vertex.
  const Range m = ctx.plan.match.lambda;
  const double lo = std::clamp(v.lambda.lo, m.lo, m.hi), hi = std::clamp(v.lambda.hi, m.lo, m.hi);
  const double mid = 0.5 * (lo + hi);
  for (std::size_t i = 0; i < ctx.objectives.size(); ++i) {
    const Objective& obj = ctx.objectives[i];
    auto f = [&](double l) {
      set(l);
      return objective_value(space, obj, x);
    };
    double best_l = lo, best_v = f(lo);
    std::vector<double> tries{hi};
    if (obj.kind == ObjectiveKind::closest && hi > lo) {
      const double f0 = best_v, f1 = f(mid), f2 = f(hi);
      const double curv = f0 - 2.0 * f1 + f2;  // = 2 A (hi - lo)^2 / 4
      if (curv > 0.0) tries.push_back(std::clamp(mid - 0.25 * (f2 - f0) * (hi - lo) / curv, lo, hi));
    }
    for (double l : tries) {
      const double val = f(l);
      if (val < best_v) {
        best_v = val;
        best_l = l;
      }
    }
    k.offer_best(i, best_v, make_design(space, v, best_l, x));
  }
  k.offer_pareto(make_design(space, v, lo, x));
  if (hi > lo) k.offer_pareto(make_design(space, v, hi, x));
  k.offer_sample(ctx.sample, {splitmix64(v.index), make_design(space, v, mid, x)});
}

}  // namespace

SearchSummary search(const DesignSpace& space, const Coefficients& target, const MatchSpec& match,
                     const SearchOptions& options, const std::vector<Objective>& objectives,
                     ProgressCallback* progress) {
  const auto t0 = std::chrono::steady_clock::now();
  SearchSummary out;
  out.level = match.level;
  out.method = options.method;
  out.points = grid_points(space, match, options);
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  out.threads = arena.max_concurrency();
  arena.execute([&] {
    // Progress: planning is the first half, the pairs the second.
    const ProgressCallback plan_progress = [&](double f) {
      if (progress && *progress) (*progress)(0.5 * f);
    };
    const EnumerationPlan plan =
        plan_enumeration(space, target, match, options, true, &plan_progress);
    out.degenerate = plan.degenerate;
    const Context ctx{plan, objectives, options.sample};
    Keeper init;
    init.best.resize(objectives.size());
    for (std::size_t i = 0; i < objectives.size(); ++i) init.best[i].objective = objectives[i];
    std::atomic<std::size_t> done{0};
    std::mutex progress_mutex;
    const std::size_t total = plan.shank.size();
    const Keeper all = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, total, 16), init,
        [&](const tbb::blocked_range<std::size_t>& r, Keeper k) {
          DesignVector x(space.variable_count());
          visit_solutions(plan, r.begin(), r.end(),
                          [&](const SolutionView& v) { keep(ctx, v, k, x); });
          const std::size_t now = done += r.size();
          if (progress && *progress) {
            std::lock_guard<std::mutex> lock(progress_mutex);
            (*progress)(0.5 + 0.5 * static_cast<double>(now) / static_cast<double>(total));
          }
          return k;
        },
        [&](Keeper a, const Keeper& b) {
          a.merge(b, options.sample);
          return a;
        });
    out.solutions = all.solutions;
    out.best = all.best;
    out.pareto = all.pareto;
    std::sort(out.pareto.begin(), out.pareto.end(), [](const KeptDesign& a, const KeptDesign& b) {
      return a.total_mass != b.total_mass ? a.total_mass < b.total_mass : earlier(a, b);
    });
    for (const auto& s : all.sample) out.sample.push_back(s.design);
    std::sort(out.sample.begin(), out.sample.end(), earlier);
  });
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::vector<KeptDesign> refinement_starts(const DesignSpace& space, const SearchSummary& summary,
                                          std::size_t which, std::size_t n) {
  const ObjectiveBest& best = summary.best.at(which);
  std::vector<std::pair<double, KeptDesign>> all;
  auto add = [&](const KeptDesign& d) {
    all.push_back({objective_value(space, best.objective, d.x), d});
  };
  if (best.found) add(best.design);
  for (const auto& d : summary.pareto) add(d);
  for (const auto& d : summary.sample) add(d);
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : earlier(a.second, b.second);
  });
  std::vector<KeptDesign> out;
  for (const auto& [v, d] : all) {
    if (out.size() == n) break;
    if (std::none_of(out.begin(), out.end(), [&](const KeptDesign& o) { return o.index == d.index; }))
      out.push_back(d);
  }
  return out;
}

}  // namespace limbmatch
