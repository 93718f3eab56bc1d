// The search layer's checks of design spaces, match specs and search and
// refine options, called from C++ without JSON (one case per rule: field path
// and a fragment of the reason); search(), plan_enumeration(),
// count_solutions() and refine() refusing invalid arguments at entry; and the
// regression that five free masses on a link with method "grid" once overran
// a stack buffer in the enumeration.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "limbmatch/search/count.hpp"
#include "limbmatch/search/refine.hpp"
#include "limbmatch/search/search.hpp"
#include "limbmatch/search/validate.hpp"
#include "search/enumerate.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

using test::one_problem;
using test::refused;
using test::sys_h_space;
using test::text;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();


using test::kTarget;

TEST(ValidateDesignSpace, SysHIsValid) {
  EXPECT_TRUE(validate(sys_h_space()).empty()) << text(validate(sys_h_space()));
  EXPECT_TRUE(validate_search(sys_h_space(), {}, {}).empty());
}

TEST(ValidateDesignSpace, OneCasePerRule) {
  const auto with = [](auto edit) {
    DesignSpace s = sys_h_space();
    edit(s);
    return validate(s);
  };
  EXPECT_TRUE(one_problem(with([](DesignSpace& s) { s.thigh.length = 0.0; }), "thigh.length",
                          "must be > 0 m; got 0"));
  EXPECT_TRUE(one_problem(with([](DesignSpace& s) { s.thigh.free[0].mass = {-1.0, 2.0}; }),
                          "thigh.free[0].mass", "lower end must be >= 0; got -1"));
  EXPECT_TRUE(one_problem(with([](DesignSpace& s) { s.shank.free[1].mass = {3.0, 1.0}; }),
                          "shank.free[1].mass", "empty or inverted range [3, 1]"));
  EXPECT_TRUE(one_problem(with([](DesignSpace& s) { s.shank.free[0].mass = {0.0, kNaN}; }),
                          "shank.free[0].mass", "must be finite"));
  // An offset is named as the JSON names it.
  EXPECT_TRUE(one_problem(with([](DesignSpace& s) { s.thigh.free[1].position = {0.3, 0.1}; }),
                          "thigh.free[1].offset", "inverted"));
  EXPECT_TRUE(one_problem(with([](DesignSpace& s) { s.shank.free[0].position = {0.6, 0.7}; }),
                          "shank.free[0].position", "starts beyond the link (length 0.5 m)"));
  // A range reaching past the end is an error, not clipped; one ending at
  // the end is fine.
  EXPECT_TRUE(one_problem(with([](DesignSpace& s) { s.shank.free[0].position = {0.0, 0.55}; }),
                          "shank.free[0].position", "reaches past the end of the link"));
  EXPECT_TRUE(one_problem(with([](DesignSpace& s) { s.thigh.free[1].position = {0.0, 0.61}; }),
                          "thigh.free[1].offset", "end it at 0.6 or less"));
  EXPECT_TRUE(with([](DesignSpace& s) { s.shank.free[0].position = {0.0, 0.5}; }).empty());
  // Fixed parts lie on the design link (its length, whatever fixed.length says).
  EXPECT_TRUE(one_problem(with([](DesignSpace& s) { s.thigh.fixed.masses = {{1.0, 0.7}}; }),
                          "thigh.fixed.masses[0].position", "[0, 0.6] m; got 0.7"));
  EXPECT_TRUE(one_problem(with([](DesignSpace& s) {
                            s.shank.fixed.segments = {{1.0, 0.2, -0.1}};
                          }),
                          "shank.fixed.segments[0].inertia_com", ">= 0 kg m^2"));
}

// Two free masses of one name once gave one column twice in designs.csv and
// one key for two variables in results.json.
TEST(ValidateDesignSpace, VariableNamesAreUniqueAndNotEmpty) {
  DesignSpace s = sys_h_space();
  s.shank.free[0].name = s.thigh.free[0].name;
  EXPECT_TRUE(one_problem(validate(s), "shank.free[0].name",
                          "gives the variable name \"" + s.thigh.free[0].name +
                              "\", which thigh.free[0].name already has"));
  s = sys_h_space();
  s.thigh.free[1].name = position_variable_name(s.thigh.free[0]);  // "m1a" -> "l1a"
  EXPECT_FALSE(validate(s).empty());
  s = sys_h_space();
  s.shank.free[1].name = "";
  EXPECT_TRUE(one_problem(validate(s), "shank.free[1].name", "must not be empty"));
}

// A grid of 2^64 points or more once wrapped the 64-bit design index when
// forced: refused at entry, forced or not.
TEST(Regression, AGridBeyondA64BitIndexIsRefused) {
  SearchOptions o;
  o.method = SearchMethod::grid;
  o.position_step = 1e-9;
  o.mass_step = 1e-9;
  EXPECT_EQ(grid_points(sys_h_space(), {}, o), UINT64_MAX);
  EXPECT_TRUE(one_problem(refused([&] { search(sys_h_space(), kTarget, {}, o, {}); }, "search"),
                          "search.position_step", "beyond what a 64-bit design index can number"));
}

// realize() and the objectives read a design vector as long as the space
// says: a shorter one was read past its end.
TEST(EntryChecks, DesignVectorsOfTheWrongLengthAreRefused) {
  const DesignSpace s = sys_h_space();
  const DesignVector short_x{4.0, 0.2};
  EXPECT_THROW(realize(s, short_x), std::invalid_argument);
  EXPECT_THROW(design_total_mass(s, short_x), std::invalid_argument);
  EXPECT_THROW(design_mass_ratio(s, short_x), std::invalid_argument);
  EXPECT_THROW(objective_value(s, {ObjectiveKind::min_mass, {}}, short_x), std::invalid_argument);
  EXPECT_FALSE(admissible(s, short_x, kTieTolerance));
  const DesignVector x{4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2};
  EXPECT_THROW(objective_value(s, {ObjectiveKind::closest, {1.0}}, x), std::invalid_argument);
  try {
    realize(s, short_x);
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "realize: a design vector of 2 values for a space of 8 variables");
  }
}

// A report of 100,000 problems was 100,000 lines long.
TEST(InputErrorReport, ListsTheFirstFiftyProblemsAndCountsTheRest) {
  std::vector<InputProblem> many;
  for (int i = 0; i < 100000; ++i) {
    std::string key(1, 'k');  // (built in two steps: GCC 12 warns falsely on "k" + ...)
    key += std::to_string(i);
    many.push_back({key, "is not a field"});
  }
  const InputError e("job.json", many);
  EXPECT_EQ(e.problems().size(), 100000u);
  const std::string what = e.what();
  EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), 50);
  EXPECT_NE(what.find("job.json: ... and 99950 more problems (100000 in all)"), std::string::npos);
  EXPECT_NE(problems_text(many).find("; ... and 99950 more problems"), std::string::npos);
}

TEST(ValidateMatch, OneCasePerRule) {
  EXPECT_TRUE(validate(MatchSpec{MatchLevel::similar, {0.1, 1.0}}).empty());
  // Only the similar level reads lambda.
  EXPECT_TRUE(validate(MatchSpec{MatchLevel::kinematic, {2.0, 1.0}}).empty());
  EXPECT_TRUE(one_problem(validate(MatchSpec{MatchLevel::similar, {1.0, 0.5}}), "lambda",
                          "inverted"));
  EXPECT_TRUE(one_problem(validate(MatchSpec{MatchLevel::similar, {-0.5, 1.0}}), "lambda",
                          "lower end must be >= 0"));
  EXPECT_TRUE(one_problem(validate(MatchSpec{MatchLevel::similar, {0.0, 0.0}}), "lambda",
                          "must contain a positive factor"));
}

TEST(ValidateSearchOptions, OneCasePerRule) {
  EXPECT_TRUE(validate(SearchOptions{}).empty());
  const auto with = [](auto edit) {
    SearchOptions o;
    edit(o);
    return validate(o);
  };
  EXPECT_TRUE(one_problem(with([](SearchOptions& o) { o.position_step = 0.0; }), "position_step",
                          "must be > 0 m; got 0"));
  EXPECT_TRUE(one_problem(with([](SearchOptions& o) { o.mass_step = -0.1; }), "mass_step",
                          "must be > 0 kg; got -0.1"));
  EXPECT_TRUE(one_problem(with([](SearchOptions& o) { o.tolerance = kNaN; }), "tolerance",
                          "finite"));
  EXPECT_TRUE(one_problem(with([](SearchOptions& o) { o.threads = -1; }), "threads",
                          "must be >= 0 (0 = all cores); got -1"));
  EXPECT_TRUE(one_problem(with([](SearchOptions& o) { o.max_points = 0.0; }), "max_points",
                          "must be > 0"));
}

TEST(ValidateRefineOptions, OneCasePerRule) {
  EXPECT_TRUE(validate(RefineOptions{}).empty());
  const auto with = [](auto edit) {
    RefineOptions o;
    edit(o);
    return validate(o);
  };
  EXPECT_TRUE(one_problem(with([](RefineOptions& o) { o.starts = 0; }), "starts",
                          "must be >= 1; got 0"));
  EXPECT_TRUE(one_problem(with([](RefineOptions& o) { o.max_iterations = 0; }), "max_iterations",
                          "must be >= 1; got 0"));
  EXPECT_TRUE(one_problem(with([](RefineOptions& o) { o.max_evaluations_derivative_free = -5; }),
                          "max_evaluations_derivative_free", ">= 1; got -5"));
  EXPECT_TRUE(one_problem(with([](RefineOptions& o) { o.equality_tolerance = 0.0; }),
                          "equality_tolerance", "> 0"));
  EXPECT_TRUE(one_problem(with([](RefineOptions& o) { o.acceptance_tolerance = -1.0; }),
                          "acceptance_tolerance", "> 0"));
  EXPECT_TRUE(one_problem(with([](RefineOptions& o) { o.objective_tolerance = kNaN; }),
                          "objective_tolerance", "finite"));
  EXPECT_TRUE(one_problem(with([](RefineOptions& o) { o.solvers = {static_cast<Solver>(7)}; }),
                          "solvers[0]", "\"ipopt\""));
}

TEST(ValidateObjective, ClosestNeedsOneFiniteValuePerVariable) {
  const DesignSpace s = sys_h_space();
  EXPECT_TRUE(validate(Objective{}, s).empty());
  EXPECT_TRUE(one_problem(validate(Objective{ObjectiveKind::closest, {1.0, 2.0}}, s), "closest",
                          "must be an array of 8 numbers (mass, position variable per free "
                          "mass); got 2"));
  Objective o{ObjectiveKind::closest, {4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2}};
  EXPECT_TRUE(validate(o, s).empty());
  o.target[5] = kNaN;
  EXPECT_TRUE(one_problem(validate(o, s), "closest[5]", "finite"));
}

TEST(ValidateSearch, PartsAtTheJobsKeysAndTheRulesThatJoinThem) {
  DesignSpace s = sys_h_space();
  SearchOptions o;
  // Each part under its job key.
  s.thigh.free[0].mass = {2.0, 1.0};
  o.position_step = 0.0;
  const std::vector<Objective> objectives{{}, {ObjectiveKind::closest, {1.0}}};
  const auto ps = validate_search(s, {}, o, objectives);
  ASSERT_EQ(ps.size(), 3u) << text(ps);
  EXPECT_EQ(ps[0].path, "design.thigh.free[0].mass");
  EXPECT_EQ(ps[1].path, "search.position_step");
  EXPECT_EQ(ps[2].path, "objectives[1].closest");
  EXPECT_TRUE(one_problem(validate_search(sys_h_space(), {MatchLevel::similar, {0.5, 0.2}}, {}),
                          "match.lambda", "inverted"));
  // Free masses per method.
  s = sys_h_space();
  s.shank.free.pop_back();
  EXPECT_TRUE(one_problem(validate_search(s, {}, {}), "design.shank.free",
                          "method \"eliminate\" needs exactly 2 free masses on each link (got 1)"));
  o = SearchOptions{};
  o.method = SearchMethod::grid;
  EXPECT_TRUE(validate_search(s, {}, o).empty());
  s.shank.free.clear();
  EXPECT_TRUE(one_problem(validate_search(s, {}, o), "design.shank.free",
                          "method \"grid\" needs 1 to 4 free masses on each link (got 0)"));
  // The similar level: eliminate, solving for the masses.
  const MatchSpec similar{MatchLevel::similar, {0.1, 1.0}};
  EXPECT_TRUE(one_problem(validate_search(sys_h_space(), similar, o), "search.method",
                          "by method \"eliminate\" only"));
  o = SearchOptions{};
  o.solve = SolveFor::positions;
  EXPECT_TRUE(validate_search(sys_h_space(), {}, o).empty());
  EXPECT_TRUE(one_problem(validate_search(sys_h_space(), similar, o), "search.solve",
                          "solve = \"masses\" only"));
}

TEST(ValidateReachable, LinkLengthsAndReach) {
  EXPECT_TRUE(validate_reachable(test::sys_h(), sys_h_space(), {}).empty());
  DesignSpace s = sys_h_space();
  s.thigh.length = 0.55;
  EXPECT_TRUE(one_problem(validate_reachable(test::sys_h(), s, {}), "design.thigh.length",
                          "infeasible job: kinematic equivalence needs the reference's link "
                          "length 0.6 m"));
  // Shank masses of at most 0.5 kg each: d <= 0.5 x 0.2 + 0.5 x 0.5 < 0.65.
  s = sys_h_space();
  s.shank.free[0].mass = s.shank.free[1].mass = {0.0, 0.5};
  const auto ps = validate_reachable(test::sys_h(), s, {});
  ASSERT_FALSE(ps.empty());
  EXPECT_EQ(ps[0].path, "design");
  EXPECT_NE(text(ps).find("cannot reach d = 0.6"),
            std::string::npos)
      << text(ps);
  // Full equivalence also needs the masses k and s.
  s = sys_h_space();
  s.thigh.free[0].mass = s.thigh.free[1].mass = {0.0, 1.0};
  EXPECT_NE(text(validate_reachable(test::sys_h(), s, {MatchLevel::full, {1, 1}}))
                .find("design: cannot reach k = 11 kg"),
            std::string::npos);
}

// ---- Entry checks

TEST(EntryChecks, SearchPlanAndCountRefuseInvalidArguments) {
  DesignSpace s = sys_h_space();
  s.shank.free[1].mass = {3.0, 1.0};
  SearchOptions o;
  EXPECT_TRUE(one_problem(refused([&] { search(s, kTarget, {}, o, {}); }, "search"),
                          "design.shank.free[1].mass", "inverted"));
  EXPECT_TRUE(one_problem(
      refused([&] { plan_enumeration(s, kTarget, {}, o); }, "plan_enumeration"),
      "design.shank.free[1].mass", "inverted"));
  EXPECT_TRUE(one_problem(
      refused([&] { count_solutions(s, kTarget, {}, o); }, "count_solutions"),
      "design.shank.free[1].mass", "inverted"));
  o.tolerance = 0.0;
  o.method = SearchMethod::grid;
  EXPECT_TRUE(one_problem(refused([&] { search(sys_h_space(), kTarget, {}, o, {}); }, "search"),
                          "search.tolerance", "> 0"));
  // An objective that would read past its target.
  EXPECT_TRUE(one_problem(refused(
                              [&] {
                                search(sys_h_space(), kTarget, {}, {},
                                       {{ObjectiveKind::closest, {4.0, 0.2}}});
                              },
                              "search"),
                          "objectives[0].closest", "8 numbers"));
}

// Five free masses on one link with method "grid" overran the enumeration's
// per-link arrays of kMaxFreePerLink = 4 masses (AddressSanitizer:
// stack-buffer-overflow in src/search/enumerate.cpp): refused at entry now.
TEST(Regression, FiveFreeMassesOnALinkWithGridOverflowedTheEnumeration) {
  DesignSpace s = sys_h_space();
  s.thigh.free.clear();
  for (int i = 0; i < 5; ++i)
    s.thigh.free.push_back({"m1" + std::string(1, static_cast<char>('a' + i)), {0.0, 2.0},
                            {0.0, 0.12}, PositionAnchor::previous});
  SearchOptions o;
  o.method = SearchMethod::grid;
  o.position_step = 0.06;
  o.mass_step = 2.0;
  o.tolerance = 1.0;  // every tuple is near enough: the enumeration reaches the fifth mass
  o.threads = 1;
  const std::string why = "method \"grid\" needs 1 to 4 free masses on each link (got 5)";
  EXPECT_TRUE(one_problem(refused([&] { search(s, kTarget, {}, o, {}); }, "search"),
                          "design.thigh.free", why));
  EXPECT_TRUE(one_problem(
      refused([&] { plan_enumeration(s, kTarget, {}, o); }, "plan_enumeration"),
      "design.thigh.free", why));
  EXPECT_TRUE(one_problem(
      refused([&] { count_solutions(s, kTarget, {}, o); }, "count_solutions"),
      "design.thigh.free", why));
  // Four are fine.
  s.thigh.free.pop_back();
  EXPECT_NO_THROW(search(s, kTarget, {}, o, {}));
}

TEST(EntryChecks, RefineReportsInvalidArgumentsAsAFailedSolve) {
  const DesignVector sys_h{4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2};
  DesignSpace s = sys_h_space();
  s.thigh.free[1].mass = {-1.0, 7.0};
  RefineOptions o;
  o.max_iterations = 0;
  for (Solver solver : {Solver::nlopt_slsqp, Solver::ipopt}) {
    RefineReport r;
    EXPECT_NO_THROW(r = refine(s, kTarget, {}, {}, sys_h, solver, o));
    EXPECT_EQ(r.status, RefineStatus::failed);
    EXPECT_EQ(r.x, sys_h);
    EXPECT_NE(r.message.find("invalid input: design.thigh.free[1].mass: lower end must be >= 0"),
              std::string::npos)
        << r.message;
    EXPECT_NE(r.message.find("refine.max_iterations: must be >= 1; got 0"), std::string::npos)
        << r.message;
  }
  // A solver value outside the enumeration (once passed on to NLopt).
  const RefineReport bad = refine(sys_h_space(), kTarget, {}, {}, sys_h, static_cast<Solver>(7), {});
  EXPECT_EQ(bad.status, RefineStatus::failed);
  EXPECT_NE(bad.message.find("invalid input: solver: not nlopt_slsqp, nlopt_cobyla or ipopt (value 7)"),
            std::string::npos)
      << bad.message;
  const RefineReport r = refine(sys_h_space(), kTarget, {}, {ObjectiveKind::closest, {1.0}}, sys_h,
                                Solver::nlopt_slsqp, {});
  EXPECT_EQ(r.status, RefineStatus::failed);
  EXPECT_NE(r.message.find("objective.closest: must be an array of 8 numbers"), std::string::npos)
      << r.message;
}

}  // namespace
}  // namespace limbmatch
