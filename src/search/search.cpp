#include "limbmatch/search/search.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "limbmatch/core/threads.hpp"
#include "limbmatch/search/count.hpp"
#include "limbmatch/search/validate.hpp"
#include "enumerate.hpp"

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

SearchWork search_work(const DesignSpace& space, const MatchSpec& match,
                       const SearchOptions& options, double solutions) {
  // The constants and how they were calibrated: search.hpp.
  const double tuples = static_cast<double>(link_grid_size(space.thigh, match, options)) +
                        static_cast<double>(link_grid_size(space.shank, match, options));
  const double points = static_cast<double>(grid_points(space, match, options));
  SearchWork w;
  if (options.method == SearchMethod::grid) {
    w.plan = 2e-7 * tuples;
    w.visit = 3e-8 * points * options.tolerance * options.tolerance;
  } else {
    if (solutions < 0.0) solutions = 0.15 * points;
    w.plan = 1e-7 * tuples;
    w.visit = 1.5e-8 * points + 3e-7 * solutions;
  }
  return w;
}

double estimated_search_seconds(const DesignSpace& space, const Coefficients& target,
                                const MatchSpec& match, const SearchOptions& options,
                                int threads) {
  double solutions = -1.0;
  // The exact count plans the rows without keeping them: cheap up to some
  // ten million tuples (a 1 mm grid of Sys H has 240,000).
  const double tuples = static_cast<double>(link_grid_size(space.thigh, match, options)) +
                        static_cast<double>(link_grid_size(space.shank, match, options));
  if (options.method == SearchMethod::eliminate && match.level != MatchLevel::similar &&
      tuples <= 1e7) {
    try {
      SearchOptions o = options;
      o.threads = threads;
      solutions = static_cast<double>(count_solutions(space, target, match, o).solutions);
    } catch (const std::exception&) {
      solutions = -1.0;  // an invalid search: the model's density
    }
  }
  const SearchWork w = search_work(space, match, options, solutions);
  return 1e-4 + (w.plan + w.visit) / static_cast<double>(std::max(1, threads));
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
template <class A, class B>
bool earlier(const A& a, const B& b) {
  return a.index != b.index ? a.index < b.index : a.lambda < b.lambda;
}

// a dominates b: no heavier, no lower ratio, and better in one or earlier.
template <class A, class B>
bool dominates(const A& a, const B& b) {
  if (!(a.total_mass <= b.total_mass && a.mass_ratio >= b.mass_ratio)) return false;
  return a.total_mass < b.total_mass || a.mass_ratio > b.mass_ratio || earlier(a, b);
}

// A solution as it is offered: its scalars, and its variables in a buffer
// that the next solution overwrites. Only what is kept becomes a KeptDesign
// (one allocation), so visiting a solution allocates nothing.
struct Candidate {
  std::uint64_t index = 0;
  double lambda = 1.0;
  double total_mass = 0.0;
  double mass_ratio = 0.0;
  const DesignVector* x = nullptr;
};

KeptDesign to_kept(const Candidate& c) {
  KeptDesign d;
  d.index = c.index;
  d.x = *c.x;
  d.lambda = c.lambda;
  d.total_mass = c.total_mass;
  d.mass_ratio = c.mass_ratio;
  return d;
}
const KeptDesign& to_kept(const KeptDesign& d) { return d; }

struct SampleEntry {
  std::uint64_t hash;
  KeptDesign design;
};
template <class D>
bool sample_less(std::uint64_t ha, const D& a, std::uint64_t hb, const KeptDesign& b) {
  return ha != hb ? ha < hb : earlier(a, b);
}
bool heap_less(const SampleEntry& a, const SampleEntry& b) {
  return sample_less(a.hash, a.design, b.hash, b.design);
}

// What one worker keeps; merged associatively, independent of order.
struct Keeper {
  std::uint64_t solutions = 0;
  std::vector<ObjectiveBest> best;
  // The non-dominated set in increasing total mass. Along it the mass ratio
  // strictly increases too (a member no lighter and with no higher ratio than
  // another would be dominated by it), so the only member that can dominate a
  // design is the heaviest one no heavier than it, and the members the design
  // dominates are the run from there whose ratios are not above its own.
  // Keyed by total mass (unique along it); a map, as members come and go
  // often while the set is far from final.
  std::map<double, KeptDesign> pareto;
  // The member that dominated the last design turned away: neighbours in the
  // visit are alike, so it mostly dominates the next one too, which saves the
  // search. It may have left the set since; whatever displaced it dominates
  // what it dominates, so the test stays exact.
  Candidate last_dominator;
  bool has_last_dominator = false;
  std::vector<KeptDesign> unordered;  // NaN mass or ratio: never dominated, dominates nothing
  std::vector<SampleEntry> sample;    // max-heap by heap_less

  template <class D>
  void offer_best(std::size_t i, double value, const D& d) {
    ObjectiveBest& b = best[i];
    if (!b.found || value < b.value || (value == b.value && earlier(d, b.design))) {
      b.found = true;
      b.value = value;
      b.design = to_kept(d);
    }
  }
  template <class D>
  void offer_pareto(const D& d) {
    if (std::isnan(d.total_mass) || std::isnan(d.mass_ratio)) {
      unordered.push_back(to_kept(d));
      return;
    }
    if (has_last_dominator && dominates(last_dominator, d)) return;
    auto it = pareto.upper_bound(d.total_mass);
    if (it != pareto.begin() && dominates(std::prev(it)->second, d)) {
      const KeptDesign& p = std::prev(it)->second;
      last_dominator = {p.index, p.lambda, p.total_mass, p.mass_ratio, nullptr};
      has_last_dominator = true;
      return;
    }
    if (it != pareto.begin() && std::prev(it)->first == d.total_mass) --it;
    auto end = it;
    while (end != pareto.end() && dominates(d, end->second)) ++end;
    it = pareto.erase(it, end);
    pareto.emplace_hint(it, d.total_mass, to_kept(d));
  }
  template <class D>
  void offer_sample(std::size_t n, std::uint64_t hash, const D& d) {
    if (n == 0) return;
    if (sample.size() < n) {
      sample.push_back({hash, to_kept(d)});
      std::push_heap(sample.begin(), sample.end(), heap_less);
    } else if (sample_less(hash, d, sample.front().hash, sample.front().design)) {
      std::pop_heap(sample.begin(), sample.end(), heap_less);
      sample.back() = {hash, to_kept(d)};
      std::push_heap(sample.begin(), sample.end(), heap_less);
    }
  }
  void merge(const Keeper& o, std::size_t n) {
    solutions += o.solutions;
    for (std::size_t i = 0; i < best.size(); ++i)
      if (o.best[i].found) offer_best(i, o.best[i].value, o.best[i].design);
    for (const auto& p : o.pareto) offer_pareto(p.second);
    unordered.insert(unordered.end(), o.unordered.begin(), o.unordered.end());
    for (const auto& s : o.sample) offer_sample(n, s.hash, s.design);
  }
};

struct Context {
  const EnumerationPlan& plan;
  const std::vector<Objective>& objectives;
  std::size_t sample;
};

// objective_value() from the candidate's scalars where they suffice (the
// same doubles: it computes them the same way).
double value_of(const DesignSpace& space, const Objective& obj, const Candidate& c) {
  switch (obj.kind) {
    case ObjectiveKind::min_mass: return c.total_mass;
    case ObjectiveKind::max_mass: return -c.total_mass;
    case ObjectiveKind::min_ratio: return c.mass_ratio;
    case ObjectiveKind::max_ratio: return -c.mass_ratio;
    case ObjectiveKind::closest: break;
  }
  return objective_value(space, obj, *c.x);
}

void keep(const Context& ctx, const SolutionView& v, Keeper& k, DesignVector& x) {
  const DesignSpace& space = ctx.plan.space;
  ++k.solutions;
  const bool similar = ctx.plan.match.level == MatchLevel::similar;
  auto set = [&](double lambda) {
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = (*v.x0)[i] + lambda * (*v.x1)[i];
  };
  // The design at lambda, in x until the next call.
  auto at = [&](double lambda) {
    set(lambda);
    return Candidate{v.index, lambda, design_total_mass(space, x), design_mass_ratio(space, x), &x};
  };
  if (!similar) {
    const Candidate c = at(1.0);
    for (std::size_t i = 0; i < ctx.objectives.size(); ++i)
      k.offer_best(i, value_of(space, ctx.objectives[i], c), c);
    k.offer_pareto(c);
    k.offer_sample(ctx.sample, splitmix64(v.index), c);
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
    double tries[2] = {hi, hi};
    std::size_t n_tries = 1;
    if (obj.kind == ObjectiveKind::closest && hi > lo) {
      const double f0 = best_v, f1 = f(mid), f2 = f(hi);
      const double curv = f0 - 2.0 * f1 + f2;  // = 2 A (hi - lo)^2 / 4
      if (curv > 0.0) tries[n_tries++] = std::clamp(mid - 0.25 * (f2 - f0) * (hi - lo) / curv, lo, hi);
    }
    for (std::size_t t = 0; t < n_tries; ++t) {
      const double val = f(tries[t]);
      if (val < best_v) {
        best_v = val;
        best_l = tries[t];
      }
    }
    k.offer_best(i, best_v, at(best_l));
  }
  k.offer_pareto(at(lo));
  if (hi > lo) k.offer_pareto(at(hi));
  k.offer_sample(ctx.sample, splitmix64(v.index), at(mid));
}

}  // namespace

namespace {

// What the summary reports: every design snapped onto the bounds it touches
// within the tie tolerance (no -6e-9 kg masses), its masses recomputed, and
// Pareto members equal to 1e-9 reported once (the first by grid index;
// twins are neighbours in the set's order of total mass).
void report_clean_designs(const DesignSpace& space, SearchSummary& out) {
  auto clean = [&](KeptDesign& d) {
    d.x = snapped_to_bounds(space, d.x, kReportSnapTolerance);
    d.total_mass = design_total_mass(space, d.x);
    d.mass_ratio = design_mass_ratio(space, d.x);
  };
  for (ObjectiveBest& b : out.best)
    if (b.found) clean(b.design);
  for (KeptDesign& d : out.sample) clean(d);
  std::vector<KeptDesign> pareto;
  for (KeptDesign& d : out.pareto) {
    clean(d);
    // Twins are neighbours: the set is in increasing total mass.
    if (!pareto.empty() && same_design(pareto.back().x, d.x, kTieTolerance) &&
        pareto.back().lambda == d.lambda) {
      if (d.index < pareto.back().index) pareto.back() = std::move(d);
      continue;
    }
    pareto.push_back(std::move(d));
  }
  out.pareto = std::move(pareto);
}

}  // namespace

SearchSummary search(const DesignSpace& space, const Coefficients& target, const MatchSpec& match,
                     const SearchOptions& options, const std::vector<Objective>& objectives,
                     ProgressCallback* progress, const Cancellation* cancel) {
  throw_if_any("search", validate_search(space, match, options, objectives));
  const auto t0 = std::chrono::steady_clock::now();
  SearchSummary out;
  out.level = match.level;
  out.method = options.method;
  out.points = grid_points(space, match, options);
  out.threads = resolve_threads(options.threads).used;
  run_with_threads(out.threads, [&] {
    // Progress linear in work: the planning's share is its tuples' cost
    // against that of the pairs expected (search_work_model), the rest the
    // pairs visited once their number is known.
    const SearchWork work = search_work(space, match, options);
    const double plan_share = work.plan / std::max(1e-300, work.plan + work.visit);
    const ProgressCallback plan_progress = [&](double f) {
      if (progress && *progress) (*progress)(plan_share * f);
    };
    // The grid method's thigh rows are built a chunk at a time below, so
    // that memory follows what is kept, not the grid.
    const bool keep_rows = options.method != SearchMethod::grid;
    const EnumerationPlan plan =
        plan_enumeration(space, target, match, options, keep_rows, &plan_progress, cancel);
    out.degenerate = plan.degenerate;
    if (plan.cancelled) {
      out.cancelled = true;
      return;
    }
    const Context ctx{plan, objectives, options.sample};
    Keeper init;
    init.best.resize(objectives.size());
    for (std::size_t i = 0; i < objectives.size(); ++i) init.best[i].objective = objectives[i];
    std::mutex progress_mutex;
    const std::size_t total = plan.shank.size();
    // One Keeper per thread, kept across its chunks (a fresh one per chunk
    // would rebuild the Pareto set each time); the merge does not depend on
    // which thread kept what, nor on how the thigh rows were chunked.
    tbb::enumerable_thread_specific<Keeper> keepers(init);
    double before = 0.0;  // the share of the thigh rows visited before this chunk
    const bool complete = for_each_thigh_chunk(plan, [&](const std::vector<ThighRow>& rows,
                                                         double after) {
      std::size_t done = 0;  // shank candidates visited in this chunk, under progress_mutex
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, total, 16),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          Keeper& k = keepers.local();
                          DesignVector x(space.variable_count());
                          if (cancelled(cancel)) return;
                          visit_solutions(plan, rows, r.begin(), r.end(),
                                          [&](const SolutionView& v) { keep(ctx, v, k, x); },
                                          cancel);
                          // Every shank candidate meets every thigh row: the
                          // pairs visited are proportional to the candidates.
                          std::lock_guard<std::mutex> lock(progress_mutex);
                          done += r.size();
                          const double f = before + (after - before) * static_cast<double>(done) /
                                                        static_cast<double>(total);
                          if (progress && *progress) (*progress)(plan_share + (1.0 - plan_share) * f);
                        });
      before = after;
    }, cancel);
    // Checked after the loop: a request that came after the last pair still
    // marks the summary (conservatively) as partial.
    out.cancelled = !complete || cancelled(cancel);
    Keeper all = init;
    for (const Keeper& k : keepers) all.merge(k, options.sample);
    out.solutions = all.solutions;
    out.best = all.best;
    // By total mass (the map's order), thinned to options.max_pareto, then
    // any without a mass or ratio while there is room.
    out.pareto_count = all.pareto.size() + all.unordered.size();
    std::vector<const KeptDesign*> front;
    std::vector<double> masses;
    front.reserve(all.pareto.size());
    masses.reserve(all.pareto.size());
    for (const auto& p : all.pareto) {
      front.push_back(&p.second);
      masses.push_back(p.first);
    }
    for (std::size_t i : thin_pareto(masses, options.max_pareto)) out.pareto.push_back(*front[i]);
    std::sort(all.unordered.begin(), all.unordered.end(), earlier<KeptDesign, KeptDesign>);
    for (const KeptDesign& d : all.unordered)
      if (out.pareto.size() < options.max_pareto) out.pareto.push_back(d);
    for (const auto& s : all.sample) out.sample.push_back(s.design);
    std::sort(out.sample.begin(), out.sample.end(), earlier<KeptDesign, KeptDesign>);
  });
  report_clean_designs(space, out);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::vector<std::size_t> thin_pareto(const std::vector<double>& total_masses, std::size_t max) {
  const std::size_t n = total_masses.size();
  std::vector<std::size_t> keep;
  if (n <= max) {
    for (std::size_t i = 0; i < n; ++i) keep.push_back(i);
    return keep;
  }
  if (max == 0) return keep;
  if (max == 1) return {0};
  const double lo = total_masses.front(), hi = total_masses.back();
  keep.reserve(max);
  std::size_t next = 0;  // the first member not yet taken or passed
  for (std::size_t k = 0; k < max; ++k) {
    // The last k's target is the heaviest member itself (no rounding).
    const double target =
        k + 1 == max ? hi : lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(max - 1);
    std::size_t i = static_cast<std::size_t>(
        std::lower_bound(total_masses.begin() + static_cast<std::ptrdiff_t>(next),
                         total_masses.end(), target) -
        total_masses.begin());
    // Leave a member for every target still to come.
    i = std::min(i, n - (max - k));
    keep.push_back(i);
    next = i + 1;
  }
  return keep;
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
  for (const auto& ranked : all) {
    const KeptDesign& d = ranked.second;  // (not a structured binding: lambdas capture it)
    if (out.size() == n) break;
    if (std::none_of(out.begin(), out.end(), [&](const KeptDesign& o) { return o.index == d.index; }))
      out.push_back(d);
  }
  return out;
}

}  // namespace limbmatch
