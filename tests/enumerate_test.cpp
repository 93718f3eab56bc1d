// Both enumeration methods against obviously-correct nested-loop brute
// forces (tests/brute_force.hpp), exact ties, and thread independence.
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "brute_force.hpp"
#include "search/enumerate.hpp"
#include "limbmatch/search/search.hpp"
#include "limbmatch/io/search_json.hpp"
#include "limbmatch/sim/simulate.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

using test::load_search_job;

// Every solution of a plan, with its design at the middle of its lambda range.
struct Found {
  std::uint64_t index;
  DesignVector x;
  double lambda;
};
std::vector<Found> all_solutions(const EnumerationPlan& plan) {
  std::vector<Found> out;
  visit_solutions(plan, 0, plan.shank.size(), [&](const SolutionView& v) {
    const double l = 0.5 * (std::clamp(v.lambda.lo, plan.match.lambda.lo, plan.match.lambda.hi) +
                            std::clamp(v.lambda.hi, plan.match.lambda.lo, plan.match.lambda.hi));
    DesignVector x(v.x0->size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = (*v.x0)[i] + l * (*v.x1)[i];
    out.push_back({v.index, x, l});
  });
  return out;
}

std::vector<test::Tuple> sorted(std::vector<test::Tuple> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// A thigh socket and a shank pylon as fixed parts: lambda becomes a real
// design variable of the similar level.
DesignSpace with_fixed_parts(DesignSpace s) {
  s.thigh.fixed.segments.push_back({1.2, 0.12, 0.01});
  s.shank.fixed.masses.push_back({0.4, 0.25});
  return s;
}

TEST(Eliminate, KinematicMatchesBruteForce) {
  const SearchJob job = load_search_job("problems/sys_h_kinematic.json");
  const EnumerationPlan plan = plan_enumeration(job.space, job.target, job.match, job.options);
  std::vector<test::Tuple> found;
  for (const auto& f : all_solutions(plan))
    found.push_back(test::tuple_of(job.space, f.x, false, 0, job.options.position_step));
  const auto brute =
      test::brute_force_eliminate(job.space, job.target, job.match, job.options.position_step);
  EXPECT_GT(brute.size(), 100u);
  EXPECT_EQ(sorted(found), sorted(brute));
}

TEST(Eliminate, SimilarWithFixedPartsMatchesBruteForce) {
  SearchJob job = load_search_job("problems/sys_h_kinematic.json");
  job.space = with_fixed_parts(job.space);
  job.match = {MatchLevel::similar, {0.5, 1.0}};
  const EnumerationPlan plan = plan_enumeration(job.space, job.target, job.match, job.options);
  const auto all = all_solutions(plan);
  std::vector<test::Tuple> found;
  for (const auto& f : all) {
    found.push_back(test::tuple_of(job.space, f.x, false, 0, job.options.position_step));
    // 1e-12: masses from 2x2 solves of condition <= 1e3 in double precision.
    const Coefficients c = coefficients(realize(job.space, f.x));
    EXPECT_LT(max_relative_residual(c, job.target, MatchLevel::similar, f.lambda), 1e-12);
    EXPECT_NEAR(similarity_factor(c, job.target), f.lambda, 1e-12);
    EXPECT_TRUE(admissible(job.space, f.x, kTieTolerance));
  }
  const auto brute =
      test::brute_force_eliminate(job.space, job.target, job.match, job.options.position_step);
  EXPECT_GT(brute.size(), 50u);
  EXPECT_EQ(sorted(found), sorted(brute));
  // With fixed parts lambda really varies between solutions.
  double lo = 1e9, hi = -1e9;
  for (const auto& f : all) lo = std::min(lo, f.lambda), hi = std::max(hi, f.lambda);
  EXPECT_LT(lo, 0.9);
}

// Full equivalence solves the second position of each link; the solutions
// whose solved offsets happen to lie on the grid are exactly the grid tuples
// whose kinematic masses also give k and s.
TEST(Eliminate, FullOnGridSubsetMatchesBruteForce) {
  const SearchJob job = load_search_job("problems/sys_h_full.json");
  const double step = job.options.position_step;
  const EnumerationPlan plan = plan_enumeration(job.space, job.target, job.match, job.options);
  std::vector<test::Tuple> on_grid;
  const auto all = all_solutions(plan);
  EXPECT_GT(all.size(), 10u);
  for (const auto& f : all) {
    const Coefficients c = coefficients(realize(job.space, f.x));
    EXPECT_LT(max_relative_residual(c, job.target, MatchLevel::full), 1e-12);
    EXPECT_TRUE(admissible(job.space, f.x, kTieTolerance));
    const double o1 = f.x[3] / step, o2 = f.x[7] / step;
    if (std::abs(o1 - std::round(o1)) < 1e-6 && std::abs(o2 - std::round(o2)) < 1e-6)
      on_grid.push_back(test::tuple_of(job.space, f.x, false, 0, step));
  }
  std::vector<test::Tuple> brute;
  for (const auto& t :
       test::brute_force_eliminate(job.space, job.target, {MatchLevel::kinematic, {1, 1}}, step)) {
    DesignVector x(8, 0.0), m;
    for (int i = 0; i < 4; ++i) x[2 * i + 1] = static_cast<double>(t[2 * i + 1]) * step;
    ASSERT_TRUE(test::masses_for(job.space, x, job.target, 1.0, m));
    if (max_relative_residual(coefficients(realize(job.space, m)), job.target, MatchLevel::full) <
        1e-9)
      brute.push_back(t);
  }
  EXPECT_FALSE(brute.empty());  // Sys H itself lies on the grid
  EXPECT_EQ(sorted(on_grid), sorted(brute));
}

void expect_positions_match_brute_force(MatchLevel level, double mass_step) {
  SearchJob job = load_search_job(level == MatchLevel::full ? "problems/sys_h_full.json"
                                                     : "problems/sys_h_kinematic.json");
  job.options.solve = SolveFor::positions;
  job.options.mass_step = mass_step;
  const EnumerationPlan plan = plan_enumeration(job.space, job.target, job.match, job.options);
  std::vector<test::MassDesign> found;
  for (const auto& f : all_solutions(plan)) {
    found.push_back(test::mass_design(job.space, f.x, mass_step));
    // 1e-12: closed-form roots; a square root loses at most half the digits
    // of a near-zero discriminant, which the grid does not produce here.
    EXPECT_LT(max_relative_residual(coefficients(realize(job.space, f.x)), job.target, level),
              1e-12);
  }
  auto brute = test::brute_force_positions(job.space, job.target, level, mass_step);
  std::sort(found.begin(), found.end());
  std::sort(brute.begin(), brute.end());
  EXPECT_GT(brute.size(), 10u);
  EXPECT_EQ(found, brute);
}

TEST(Eliminate, SolvePositionsKinematicMatchesBruteForce) {
  expect_positions_match_brute_force(MatchLevel::kinematic, 0.25);
}
TEST(Eliminate, SolvePositionsFullMatchesBruteForce) {
  expect_positions_match_brute_force(MatchLevel::full, 0.05);
}

SearchJob small_grid_job(MatchLevel level) {
  SearchJob job = load_search_job("problems/sys_h_kinematic.json");
  job.match.level = level;
  job.options.method = SearchMethod::grid;
  job.options.mass_step = 0.5;
  job.options.position_step = 0.1;
  job.options.tolerance = 0.05;
  return job;
}

void expect_grid_matches_brute_force(MatchLevel level) {
  const SearchJob job = small_grid_job(level);
  const SearchOptions& o = job.options;
  const EnumerationPlan plan = plan_enumeration(job.space, job.target, job.match, o);
  std::vector<test::Tuple> found;
  for (const auto& f : all_solutions(plan))
    found.push_back(test::tuple_of(job.space, f.x, true, o.mass_step, o.position_step));
  const auto brute = test::brute_force_grid(job.space, job.target, level, o.mass_step,
                                            o.position_step, o.tolerance);
  EXPECT_GT(brute.size(), 10u);
  EXPECT_EQ(sorted(found), sorted(brute));
}

TEST(Grid, KinematicMatchesBruteForce) { expect_grid_matches_brute_force(MatchLevel::kinematic); }
TEST(Grid, FullMatchesBruteForce) { expect_grid_matches_brute_force(MatchLevel::full); }

// Sys H lies on the 0.05 m grid. With every mass range collapsed to its Sys H
// value its solved masses sit exactly at both bounds (up to round-off, either
// side): the tie tolerance must still admit it, on every build.
TEST(Eliminate, TiePointOnTheGridIsCounted) {
  SearchJob job = load_search_job("problems/sys_h_kinematic.json");
  const double m[4] = {4.0, 3.5, 2.0, 1.5};
  for (std::size_t i = 0; i < 4; ++i) {
    FreeMass& fm = i < 2 ? job.space.thigh.free[i] : job.space.shank.free[i - 2];
    fm.mass = {m[i], m[i]};
  }
  const SearchSummary s = search(job.space, job.target, job.match, job.options, {});
  ASSERT_EQ(s.solutions, 1u);
  ASSERT_EQ(s.sample.size(), 1u);
  const DesignVector sys_h = {4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2};
  for (std::size_t i = 0; i < 8; ++i) EXPECT_NEAR(s.sample[0].x[i], sys_h[i], 1e-12);
  // In the full job, found with the default ranges too.
  const SearchJob full = load_search_job("problems/sys_h_full.json");
  const SearchSummary f = search(full.space, full.target, full.match, full.options,
                                 {{ObjectiveKind::closest, sys_h}});
  ASSERT_TRUE(f.best[0].found);
  EXPECT_LT(f.best[0].value, 1e-20);
}

void expect_same(const SearchSummary& a, const SearchSummary& b) {
  EXPECT_EQ(a.solutions, b.solutions);
  EXPECT_EQ(a.degenerate, b.degenerate);
  ASSERT_EQ(a.best.size(), b.best.size());
  for (std::size_t i = 0; i < a.best.size(); ++i) {
    EXPECT_EQ(a.best[i].design.index, b.best[i].design.index);
    EXPECT_EQ(a.best[i].design.x, b.best[i].design.x);
    EXPECT_EQ(a.best[i].value, b.best[i].value);
  }
  auto same_list = [](const std::vector<KeptDesign>& p, const std::vector<KeptDesign>& q) {
    ASSERT_EQ(p.size(), q.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_EQ(p[i].index, q[i].index);
      EXPECT_EQ(p[i].x, q[i].x);
      EXPECT_EQ(p[i].lambda, q[i].lambda);
    }
  };
  same_list(a.pareto, b.pareto);
  same_list(a.sample, b.sample);
}

TEST(Search, SameResultOnOneAndTwoThreads) {
  const std::vector<Objective> objectives = {
      {ObjectiveKind::min_mass, {}}, {ObjectiveKind::max_mass, {}},
      {ObjectiveKind::min_ratio, {}}, {ObjectiveKind::max_ratio, {}},
      {ObjectiveKind::closest, {4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2}}};
  std::vector<SearchJob> jobs;
  SearchJob fine = load_search_job("problems/sys_h_kinematic.json");
  fine.options.position_step = 0.01;  // ~1e6 solutions: many chunks per thread
  jobs.push_back(fine);
  SearchJob similar = fine;
  similar.space = with_fixed_parts(similar.space);
  similar.match = {MatchLevel::similar, {0.5, 1.0}};
  similar.options.position_step = 0.02;
  jobs.push_back(similar);
  jobs.push_back(small_grid_job(MatchLevel::kinematic));
  SearchJob positions = load_search_job("problems/sys_h_kinematic.json");
  positions.options.solve = SolveFor::positions;
  positions.options.mass_step = 0.1;
  jobs.push_back(positions);
  for (SearchJob job : jobs) {
    job.options.sample = 50;
    job.options.threads = 1;
    const SearchSummary one = search(job.space, job.target, job.match, job.options, objectives);
    job.options.threads = 2;
    const SearchSummary two = search(job.space, job.target, job.match, job.options, objectives);
    EXPECT_EQ(one.threads, 1);
    EXPECT_EQ(two.threads, 2);
    EXPECT_GT(one.solutions, 0u);
    expect_same(one, two);
  }
}

// Every kept design, re-evaluated from its variables, matches the target:
// eliminate to round-off, grid within its tolerance.
TEST(Search, EveryReportedDesignMatches) {
  for (const char* file : {"problems/sys_h_kinematic.json", "problems/sys_h_full.json"}) {
    for (SearchMethod method : {SearchMethod::eliminate, SearchMethod::grid}) {
      SearchJob job = load_search_job(file);
      job.options.method = method;
      job.options.mass_step = 0.25;
      job.options.tolerance = 0.01;
      const SearchSummary s = search(job.space, job.target, job.match, job.options, job.objectives);
      std::vector<KeptDesign> kept = s.pareto;
      kept.insert(kept.end(), s.sample.begin(), s.sample.end());
      for (const auto& b : s.best)
        if (b.found) kept.push_back(b.design);
      EXPECT_GT(kept.size(), 3u) << file;
      // 1e-12: exact elimination leaves only round-off of 2x2 solves.
      const double tol = method == SearchMethod::eliminate ? 1e-12 : job.options.tolerance;
      for (const auto& d : kept) {
        const Coefficients c = coefficients(realize(job.space, d.x));
        EXPECT_LE(max_relative_residual(c, job.target, job.match.level), tol) << file;
        EXPECT_TRUE(admissible(job.space, d.x, kTieTolerance));
        EXPECT_NEAR(d.total_mass, total_mass(realize(job.space, d.x)), 1e-12);
      }
    }
  }
}

// The Pareto set is what it claims: no solution (in the sample) dominates it,
// and no member dominates another.
TEST(Search, ParetoSetIsNonDominated) {
  SearchJob job = load_search_job("problems/sys_h_kinematic.json");
  job.options.sample = 100000;  // keep every solution
  const SearchSummary s = search(job.space, job.target, job.match, job.options, job.objectives);
  ASSERT_EQ(s.sample.size(), s.solutions);
  for (const auto& p : s.pareto)
    for (const auto& q : s.sample)
      EXPECT_FALSE(q.total_mass < p.total_mass && q.mass_ratio > p.mass_ratio);
  std::set<std::uint64_t> members;
  for (const auto& p : s.pareto) members.insert(p.index);
  for (const auto& q : s.sample) {
    if (members.count(q.index)) continue;
    bool dominated = false;
    for (const auto& p : s.pareto)
      dominated |= p.total_mass <= q.total_mass && p.mass_ratio >= q.mass_ratio;
    EXPECT_TRUE(dominated);
  }
}

// The Pareto set is exactly the designs that no other solution dominates,
// ties (equal mass and ratio) going to the smaller index: checked against
// every solution, pair by pair (~1.5e4 solutions: the set changes often
// while they are visited).
TEST(Search, ParetoSetIsExactlyTheUndominatedSolutions) {
  SearchJob fine = load_search_job("problems/sys_h_kinematic.json");
  fine.options.position_step = 0.02;
  for (SearchJob job : {fine, small_grid_job(MatchLevel::kinematic)}) {
    job.options.sample = 100000;  // keep every solution
    const SearchSummary s = search(job.space, job.target, job.match, job.options, {});
    ASSERT_EQ(s.sample.size(), s.solutions);
    auto dominates = [](const KeptDesign& a, const KeptDesign& b) {
      return a.total_mass <= b.total_mass && a.mass_ratio >= b.mass_ratio &&
             (a.total_mass < b.total_mass || a.mass_ratio > b.mass_ratio || a.index < b.index);
    };
    std::vector<std::uint64_t> want;
    for (const auto& q : s.sample)
      if (std::none_of(s.sample.begin(), s.sample.end(),
                       [&](const KeptDesign& p) { return dominates(p, q); }))
        want.push_back(q.index);
    std::vector<std::uint64_t> got;
    for (const auto& p : s.pareto) got.push_back(p.index);
    EXPECT_GT(want.size(), 5u);
    EXPECT_EQ(std::multiset<std::uint64_t>(got.begin(), got.end()),
              std::multiset<std::uint64_t>(want.begin(), want.end()));
    for (std::size_t i = 1; i < s.pareto.size(); ++i)
      EXPECT_LT(s.pareto[i - 1].total_mass, s.pareto[i].total_mass);
  }
}

// The lightest similar design with fixed parts has lambda < 1 and, simulated
// from its own bodies, swings like the reference through knee lock and a wall
// impact: every term of the hybrid swing is homogeneous in a, b, d, e, f.
TEST(Search, LightestSimilarDesignSwingsLikeTheReference) {
  SearchJob job = load_search_job("problems/sys_h_kinematic.json");
  job.space = with_fixed_parts(job.space);
  job.match = {MatchLevel::similar, {0.3, 1.0}};
  const SearchSummary s =
      search(job.space, job.target, job.match, job.options, {{ObjectiveKind::min_mass, {}}});
  ASSERT_TRUE(s.best[0].found);
  const KeptDesign& d = s.best[0].design;
  EXPECT_LT(d.lambda, 0.9);
  const Limb design = realize(job.space, d.x);
  EXPECT_LT(max_relative_residual(coefficients(design), job.target, MatchLevel::similar, d.lambda),
            1e-12);

  Scenario sc = test::toe_off_scenario();
  sc.duration = 1.5;
  sc.tolerance = {1e-12, 1e-12};
  const SimResult ref = simulate(test::sys_h(), sc, DynamicsPath::bodies);
  const SimResult sim = simulate(design, sc, DynamicsPath::bodies);
  ASSERT_EQ(ref.status, sim.status);
  ASSERT_EQ(ref.events.size(), sim.events.size());
  bool locked = false, contact = false;
  for (std::size_t i = 0; i < ref.events.size(); ++i) {
    EXPECT_EQ(ref.events[i].kind, sim.events[i].kind);
    // 1e-8: event times located to 1e-12 s on integrations at 1e-12 tolerance.
    EXPECT_NEAR(ref.events[i].t, sim.events[i].t, 1e-8);
    locked |= ref.events[i].kind == EventKind::knee_lock;
    contact |= ref.events[i].kind == EventKind::contact;
  }
  EXPECT_TRUE(locked);
  EXPECT_TRUE(contact);
  ASSERT_EQ(ref.samples.size(), sim.samples.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < ref.samples.size(); ++i) {
    worst = std::max(worst, std::abs(ref.samples[i].state.theta1 - sim.samples[i].state.theta1));
    worst = std::max(worst, std::abs(ref.samples[i].state.phi - sim.samples[i].state.phi));
  }
  EXPECT_LT(worst, 1e-8);  // the specification's bound on angles [rad]
}

}  // namespace
}  // namespace limbmatch
