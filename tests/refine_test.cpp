// Refinement on paper 2's Sys H set-up: from feasible grid designs (found by
// a brute force written here, independent of the library's enumeration),
// SLSQP and Ipopt must reach feasible optima at least as good as the grid's
// best, and agree with each other.
#include "limbmatch/search/refine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace limbmatch {
namespace {

using test::sys_h_space;

using test::kTarget;

// Masses (m_a, m_b) at radii ra < rb with first moment S and second moment J
// (Cramer's rule on [ra rb; ra^2 rb^2]).
bool two_masses(double S, double J, double ra, double rb, double& ma, double& mb) {
  const double det = ra * rb * (rb - ra);
  if (ra <= 0.0 || rb <= ra) return false;
  ma = (S * rb * rb - J * rb) / det;
  mb = (J * ra - S * ra * ra) / det;
  return true;
}

// Every grid design: positions and offsets on a 0.05 m grid, masses solved
// from the link moments the target demands, kept if admissible (and for
// `full` if k and s match too). Same space as sys_h_space().
std::vector<DesignVector> brute_force_grid(const Coefficients& t, MatchLevel level) {
  const DesignSpace space = sys_h_space();
  const double l1 = 0.6, step = 0.05;
  std::vector<DesignVector> out;
  for (int i1 = 0; i1 <= 8; ++i1)
    for (int j1 = 0; j1 <= 8; ++j1)
      for (int i2 = 0; i2 <= 4; ++i2)
        for (int j2 = 0; j2 <= 8; ++j2) {
          const double l1a = i1 * step, l1b = j1 * step, l2a = i2 * step, l2b = j2 * step;
          double m2a, m2b, m1a, m1b;
          if (!two_masses(t.d, t.a, l2a, l2a + l2b, m2a, m2b)) continue;
          const double M2 = m2a + m2b;
          if (!two_masses(t.e - M2 * l1, t.f - M2 * l1 * l1, l1a, l1a + l1b, m1a, m1b)) continue;
          const DesignVector x{m1a, l1a, m1b, l1b, m2a, l2a, m2b, l2b};
          if (!admissible(space, x, kTieTolerance)) continue;
          if (level == MatchLevel::full &&
              (std::abs(M2 - t.s) > 1e-9 * t.s || std::abs(m1a + m1b + M2 - t.k) > 1e-9 * t.k))
            continue;
          out.push_back(x);
        }
  return out;
}

// The grid designs sorted best first for the objective.
std::vector<DesignVector> best_first(std::vector<DesignVector> designs, const Objective& obj) {
  const DesignSpace space = sys_h_space();
  std::stable_sort(designs.begin(), designs.end(), [&](const auto& a, const auto& b) {
    return objective_value(space, obj, a) < objective_value(space, obj, b);
  });
  return designs;
}

// A converged report: the equalities to 1e-9 relative and the bounds and
// link constraints to 1e-9 [kg]/[m], as the task demands.
void expect_feasible(const RefineReport& r, const std::string& what) {
  EXPECT_EQ(r.status, RefineStatus::converged) << what << ": " << r.message;
  EXPECT_LE(r.max_residual, 1e-9) << what;
  EXPECT_LE(r.max_violation, 1e-9) << what;
  // Independently of the report: the realized design's coefficients.
  const DesignSpace space = sys_h_space();
  EXPECT_TRUE(admissible(space, r.x, 1e-9)) << what;
}

// Ipopt is an optional module (CMake option LIMBMATCH_WITH_IPOPT): without
// it a test that compares with Ipopt stops here, skipped, after the checks of
// SLSQP before it have run.
#define SKIP_WITHOUT_IPOPT()                                                \
  do {                                                                      \
    if (const SolverAvailability a = solver_availability(Solver::ipopt);    \
        !a.available)                                                       \
      GTEST_SKIP() << "Ipopt unavailable: " << a.detail;                    \
  } while (false)

struct LevelCase {
  MatchLevel level;
  ObjectiveKind kind;
};

std::string case_name(const LevelCase& c) {
  Objective obj;
  obj.kind = c.kind;
  return std::string(to_string(c.level)) + "_" + obj.name();
}

class SysHRefine : public ::testing::TestWithParam<LevelCase> {};

TEST_P(SysHRefine, SlsqpAndIpoptBeatTheGridAndAgree) {
  const auto [level, kind] = GetParam();
  const DesignSpace space = sys_h_space();
  const Objective obj{kind, {}};
  const MatchSpec match{level, {1, 1}};
  const auto grid = best_first(brute_force_grid(kTarget, level), obj);
  ASSERT_FALSE(grid.empty());
  // Sanity of the brute force: every grid design matches the target to round-off.
  for (const auto& x : grid)
    ASSERT_LE(max_relative_residual(coefficients(realize(space, x)), kTarget, level), 1e-12);
  const double grid_best = objective_value(space, obj, grid.front());

  // Multi-start from the best grid designs, as the search does.
  const RefineOptions options;
  const std::size_t starts = std::min<std::size_t>(4, grid.size());
  double best[2] = {INFINITY, INFINITY};
  const Solver solvers[2] = {Solver::nlopt_slsqp, Solver::ipopt};
  for (int s = 0; s < 2; ++s)
    for (std::size_t k = 0; k < starts; ++k) {
      if (solvers[s] == Solver::ipopt) SKIP_WITHOUT_IPOPT();
      const RefineReport r = refine(space, kTarget, match, obj, grid[k], solvers[s], options);
      const std::string what = to_string(solvers[s]) + " start " + std::to_string(k);
      expect_feasible(r, what);
      // A local solver started at a feasible point never ends worse than it
      // (up to the acceptance tolerance of the equalities, ~1e-9 relative).
      EXPECT_LE(r.objective, objective_value(space, obj, grid[k]) + 1e-9 * std::abs(grid_best))
          << what;
      if (r.status == RefineStatus::converged) best[s] = std::min(best[s], r.objective);
    }
  const double scale = std::max(1.0, std::abs(grid_best));
  EXPECT_LE(best[0], grid_best + 1e-9 * scale);
  EXPECT_LE(best[1], grid_best + 1e-9 * scale);
  // Agreement of the two solvers' best objective values: both stop at a
  // first-order point to ~1e-10 (Ipopt's tol, SLSQP's ftol 1e-12); we
  // demand 1e-8 relative, and print what we measure.
  const double gap = std::abs(best[0] - best[1]) / scale;
  std::printf("[ measured ] %s %s: grid best %.12g, SLSQP %.12g, Ipopt %.12g, gap %.2e\n",
              std::string(to_string(level)).c_str(), obj.name().c_str(), grid_best, best[0],
              best[1], gap);
  EXPECT_LE(gap, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(
    Objectives, SysHRefine,
    ::testing::Values(LevelCase{MatchLevel::kinematic, ObjectiveKind::min_mass},
                      LevelCase{MatchLevel::kinematic, ObjectiveKind::max_mass},
                      LevelCase{MatchLevel::kinematic, ObjectiveKind::min_ratio},
                      LevelCase{MatchLevel::kinematic, ObjectiveKind::max_ratio},
                      LevelCase{MatchLevel::full, ObjectiveKind::min_mass},
                      LevelCase{MatchLevel::full, ObjectiveKind::max_mass},
                      LevelCase{MatchLevel::full, ObjectiveKind::min_ratio},
                      LevelCase{MatchLevel::full, ObjectiveKind::max_ratio}),
    [](const auto& info) { return case_name(info.param); });


// Closest to a given (non-equivalent) design: the one objective that is not
// constant on the full-equivalence manifold (there k and s fix the total mass
// and the mass ratio).
TEST(SysHRefineClosest, SlsqpAndIpoptAgree) {
  const DesignSpace space = sys_h_space();
  const Objective obj{ObjectiveKind::closest, {6.0, 0.3, 2.0, 0.1, 1.0, 0.15, 2.5, 0.3}};
  for (MatchLevel level : {MatchLevel::kinematic, MatchLevel::full}) {
    const auto grid = best_first(brute_force_grid(kTarget, level), obj);
    ASSERT_FALSE(grid.empty());
    const double grid_best = objective_value(space, obj, grid.front());
    double best[2] = {INFINITY, INFINITY};
    const Solver solvers[2] = {Solver::nlopt_slsqp, Solver::ipopt};
    for (int s = 0; s < 2; ++s)
      for (std::size_t k = 0; k < std::min<std::size_t>(4, grid.size()); ++k) {
        if (solvers[s] == Solver::ipopt) SKIP_WITHOUT_IPOPT();
        const RefineReport r = refine(space, kTarget, {level, {1, 1}}, obj, grid[k], solvers[s], {});
        expect_feasible(r, to_string(solvers[s]));
        best[s] = std::min(best[s], r.objective);
      }
    const double gap = std::abs(best[0] - best[1]) / std::max(1.0, std::abs(grid_best));
    std::printf("[ measured ] %s closest: grid best %.12g (%zu grid designs), SLSQP %.12g, "
                "Ipopt %.12g, gap %.2e\n",
                std::string(to_string(level)).c_str(), grid_best, grid.size(), best[0], best[1],
                gap);
    EXPECT_LE(best[0], grid_best + 1e-9);
    EXPECT_LE(best[1], grid_best + 1e-9);
    EXPECT_LE(gap, 1e-8);  // as above
  }
}

// Closest to designs whose outer mass lies past the end of its link (each
// variable within its own range): the link constraint l1a + l1b <= l1 (first
// case) or l2a + l2b <= l2 (second) is active at the optimum, so SLSQP's
// inequality rows (value, sign and gradient) decide it. Ipopt evaluates the
// same constraint through problem_constraints, independently of them.
TEST(SysHRefineClosest, LinkConstraintActive) {
  const DesignSpace space = sys_h_space();
  const DesignVector sys_h{4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2};
  const struct {
    DesignVector target;
    std::size_t position;  // index of l1a (thigh) or l2a (shank); its offset is 2 further
    double length;
  } cases[] = {{{6.0, 0.3, 1.0, 0.4, 2.0, 0.1, 1.5, 0.2}, 1, 0.6},
               {{4.0, 0.2, 3.5, 0.2, 2.0, 0.2, 1.5, 0.4}, 5, 0.5}};
  for (const auto& c : cases) {
    const Objective obj{ObjectiveKind::closest, c.target};
    const RefineReport s = refine(space, kTarget, {}, obj, sys_h, Solver::nlopt_slsqp, {});
    expect_feasible(s, "SLSQP");
    const double reach = s.x[c.position] + s.x[c.position + 2];
    EXPECT_NEAR(reach, c.length, 1e-9);
    SKIP_WITHOUT_IPOPT();
    const RefineReport i = refine(space, kTarget, {}, obj, sys_h, Solver::ipopt, {});
    expect_feasible(i, "Ipopt");
    std::printf("[ measured ] closest past the end of the link: SLSQP %.12g (outer mass at %.12g m "
                "of %.2g m, %d evaluations), Ipopt %.12g\n",
                s.objective, reach, c.length, s.evaluations, i.objective);
    // Active: the outer mass sits at the joint, to the feasibility tolerance
    // (SLSQP above; Ipopt, an interior method, ends within ~its tol inside).
    EXPECT_NEAR(i.x[c.position] + i.x[c.position + 2], c.length, 1e-7);
    EXPECT_LE(std::abs(s.objective - i.objective), 1e-8 * std::max(1.0, i.objective));
  }
}

// A thigh with a socket (1.5 kg point mass at 0.1 m) and a residual-limb
// segment: lambda is a real design variable.
DesignSpace socket_space() {
  DesignSpace s = sys_h_space();
  s.thigh.fixed.masses = {{1.5, 0.1}};
  s.thigh.fixed.segments = {{2.5, 0.1, 0.005}};
  return s;
}

// Brute force for `similar`: lambda on a 0.05 grid in [0.3, 1] as well, the
// masses solved for lambda x target minus the fixed parts' moments.
std::vector<DesignVector> similar_grid(const DesignSpace& space) {
  const LinkMoments fixed = moments(space.thigh.fixed);
  std::vector<DesignVector> out;
  const double l1 = 0.6, step = 0.05;
  for (int il = 6; il <= 20; ++il) {
    const double lam = il * step;
    for (int i1 = 0; i1 <= 8; ++i1)
      for (int j1 = 0; j1 <= 8; ++j1)
        for (int i2 = 0; i2 <= 4; ++i2)
          for (int j2 = 0; j2 <= 8; ++j2) {
            const double l1a = i1 * step, l1b = j1 * step, l2a = i2 * step, l2b = j2 * step;
            double m2a, m2b, m1a, m1b;
            if (!two_masses(lam * kTarget.d, lam * kTarget.a, l2a, l2a + l2b, m2a, m2b)) continue;
            const double M2 = m2a + m2b;
            if (!two_masses(lam * kTarget.e - fixed.first - M2 * l1,
                            lam * kTarget.f - fixed.second - M2 * l1 * l1, l1a, l1a + l1b, m1a, m1b))
              continue;
            const DesignVector x{m1a, l1a, m1b, l1b, m2a, l2a, m2b, l2b};
            if (admissible(space, x, kTieTolerance)) out.push_back(x);
          }
  }
  return out;
}

TEST(SimilarRefine, LightestDesignWithSocketScalesTheReference) {
  const DesignSpace space = socket_space();
  const MatchSpec match{MatchLevel::similar, {0.3, 1.0}};
  const Objective obj{ObjectiveKind::min_mass, {}};
  const auto grid = best_first(similar_grid(space), obj);
  ASSERT_FALSE(grid.empty());
  const double grid_best = objective_value(space, obj, grid.front());
  double best[2] = {INFINITY, INFINITY};
  const Solver solvers[2] = {Solver::nlopt_slsqp, Solver::ipopt};
  for (int s = 0; s < 2; ++s)
    for (std::size_t k = 0; k < std::min<std::size_t>(4, grid.size()); ++k) {
      if (solvers[s] == Solver::ipopt) SKIP_WITHOUT_IPOPT();
      const RefineReport r = refine(space, kTarget, match, obj, grid[k], solvers[s], {});
      const std::string what = to_string(solvers[s]) + " start " + std::to_string(k);
      expect_feasible(r, what);
      EXPECT_LT(r.lambda, 1.0 - 1e-6) << what;
      EXPECT_GE(r.lambda, 0.3) << what;
      // The design's own coefficients, from its realized bodies: a..f are
      // lambda x the reference's, h is equal (1e-9 relative, as demanded).
      const auto c = to_array(coefficients(realize(space, r.x))), t = to_array(kTarget);
      for (std::size_t i = 0; i < 5; ++i)
        EXPECT_NEAR(c[i], r.lambda * t[i], 1e-9 * r.lambda * std::abs(t[i]))
            << what << " " << kCoefficientNames[i];
      EXPECT_NEAR(c[5], t[5], 1e-12);
      EXPECT_NEAR(similarity_factor(coefficients(realize(space, r.x)), kTarget), r.lambda, 1e-9);
      if (r.objective < best[s]) best[s] = r.objective;
      if (k == 0)
        std::printf("[ measured ] similar min_mass %s: lambda %.9f, mass %.9f kg, residual %.2e, "
                    "%d iterations\n",
                    to_string(solvers[s]).c_str(), r.lambda, r.objective, r.max_residual,
                    r.iterations);
    }
  const double gap = std::abs(best[0] - best[1]) / grid_best;
  std::printf("[ measured ] similar min_mass: grid best %.12g (%zu grid designs), SLSQP %.12g, "
              "Ipopt %.12g, gap %.2e\n",
              grid_best, grid.size(), best[0], best[1], gap);
  EXPECT_LE(best[0], grid_best * (1 + 1e-9));
  EXPECT_LE(best[1], grid_best * (1 + 1e-9));
  EXPECT_LE(gap, 1e-8);
}

TEST(RefineFailure, BadStartsAreReportedNotThrown) {
  const DesignSpace space = sys_h_space();
  const DesignVector sys_h{4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2};
  for (Solver s : {Solver::nlopt_slsqp, Solver::nlopt_cobyla, Solver::ipopt}) {
    RefineReport r;
    EXPECT_NO_THROW(r = refine(space, kTarget, {}, {}, {4.0, 0.2}, s, {}));
    EXPECT_EQ(r.status, RefineStatus::failed);
    EXPECT_NE(r.message.find("variables"), std::string::npos) << r.message;
    DesignVector outside = sys_h;
    outside[0] = 9.0;  // m1a's range is [0, 8]
    EXPECT_NO_THROW(r = refine(space, kTarget, {}, {}, outside, s, {}));
    EXPECT_EQ(r.status, RefineStatus::failed);
    EXPECT_NE(r.message.find("m1a.mass"), std::string::npos) << r.message;
  }
}

TEST(RefineFailure, UnreachableTargetIsNotConverged) {
  const DesignSpace space = sys_h_space();
  const DesignVector sys_h{4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2};
  // Five times Sys H's masses: a..f and k, s scale by 5, beyond every
  // design (the free masses sum to at most 22 kg, the reference's 11 x 5 = 55).
  Limb heavy = test::sys_h();
  for (Link* l : {&heavy.thigh, &heavy.shank})
    for (PointMass& p : l->masses) p.mass *= 5;
  const Coefficients target = coefficients(heavy);
  for (MatchLevel level : {MatchLevel::kinematic, MatchLevel::full})
    for (Solver s : {Solver::nlopt_slsqp, Solver::nlopt_cobyla, Solver::ipopt}) {
      RefineReport r;
      EXPECT_NO_THROW(r = refine(space, target, {level, {1, 1}}, {}, sys_h, s, {}));
      EXPECT_NE(r.status, RefineStatus::converged) << to_string(s) << " " << r.message;
      EXPECT_FALSE(r.message.empty());
      EXPECT_GT(r.max_residual, 1e-3) << to_string(s);
      std::printf("[ measured ] unreachable %s %s: %s (%s), residual %.3g\n",
                  std::string(to_string(level)).c_str(), to_string(s).c_str(),
                  to_string(r.status).c_str(), r.message.c_str(), r.max_residual);
    }
  // A thigh length the coefficients cannot accept.
  DesignSpace longer = space;
  longer.thigh.length = longer.thigh.fixed.length = 0.65;
  const RefineReport r = refine(longer, kTarget, {}, {}, sys_h, Solver::ipopt, {});
  EXPECT_EQ(r.status, RefineStatus::infeasible);
  EXPECT_NE(r.message.find("thigh length"), std::string::npos) << r.message;
}

// COBYLA (derivative-free): NLopt turns each equality into two inequalities.
// Reported honestly: its status must be consistent with what it reached.
TEST(RefineCobyla, ReportsWhatItReaches) {
  const DesignSpace space = sys_h_space();
  const Objective obj{ObjectiveKind::min_mass, {}};
  const auto grid = best_first(brute_force_grid(kTarget, MatchLevel::kinematic), obj);
  const RefineReport slsqp = refine(space, kTarget, {}, obj, grid.front(), Solver::nlopt_slsqp, {});
  const RefineReport r = refine(space, kTarget, {}, obj, grid.front(), Solver::nlopt_cobyla, {});
  std::printf("[ measured ] cobyla kinematic min_mass: %s (%s), mass %.9f kg (SLSQP %.9f), "
              "residual %.2e, violation %.2e, %d evaluations\n",
              to_string(r.status).c_str(), r.message.c_str(), r.objective, slsqp.objective,
              r.max_residual, r.max_violation, r.evaluations);
  EXPECT_TRUE(std::isfinite(r.objective));
  if (r.status == RefineStatus::converged) {
    EXPECT_LE(r.max_residual, 1e-9);
    EXPECT_LE(r.max_violation, 1e-9);
  }
  // Whatever its status, it must not claim a design lighter than the
  // constrained optimum while matching the target.
  if (r.max_residual <= 1e-9) {
    EXPECT_GE(r.objective, slsqp.objective - 1e-6);
  }
}

// The Ipopt module is looked up once per process; tests/search.cmake runs
// this suite a second time with LIMBMATCH_IPOPT_MODULE naming a missing file.
TEST(RefineModule, NloptIsAlwaysAvailable) {
  EXPECT_TRUE(solver_available(Solver::nlopt_slsqp));
  EXPECT_TRUE(solver_available(Solver::nlopt_cobyla));
  std::printf("[ measured ] ipopt: %s\n", solver_availability(Solver::ipopt).detail.c_str());
}

// Available, it names the module loaded; unavailable, an Ipopt solve fails
// with the reason and leaves the start as it was.
TEST(RefineModule, IpoptRunsOrSaysWhyNot) {
  const SolverAvailability ipopt = solver_availability(Solver::ipopt);
  ASSERT_FALSE(ipopt.detail.empty());
  const DesignVector sys_h{4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2};
  RefineReport r;
  EXPECT_NO_THROW(r = refine(sys_h_space(), kTarget, {}, {}, sys_h, Solver::ipopt, {}));
  if (ipopt.available) {
    EXPECT_TRUE(std::filesystem::exists(ipopt.detail)) << ipopt.detail;
    EXPECT_EQ(r.status, RefineStatus::converged) << r.message;
    return;
  }
  if (const char* env = std::getenv("LIMBMATCH_IPOPT_MODULE")) {
    EXPECT_NE(ipopt.detail.find(env), std::string::npos) << ipopt.detail;
  }
  EXPECT_EQ(r.status, RefineStatus::failed);
  EXPECT_NE(r.message.find("Ipopt is not available: " + ipopt.detail), std::string::npos)
      << r.message;
  EXPECT_EQ(r.x, sys_h);
}

// A certificate begins at the optimum it checks (start_is_optimum): on each
// objective Ipopt reaches the same optimum as from its default start, and
// over the four in fewer iterations.
TEST(RefineModule, ACertificateBeginsAtTheOptimumItChecks) {
  SKIP_WITHOUT_IPOPT();
  const DesignVector sys_h{4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2};
  int cold_iterations = 0, warm_iterations = 0;
  for (ObjectiveKind kind : {ObjectiveKind::min_mass, ObjectiveKind::max_mass, ObjectiveKind::min_ratio,
                             ObjectiveKind::max_ratio}) {
    const Objective obj{kind, {}};
    const RefineReport slsqp = refine(sys_h_space(), kTarget, {}, obj, sys_h, Solver::nlopt_slsqp, {});
    ASSERT_EQ(slsqp.status, RefineStatus::converged) << slsqp.message;
    RefineOptions warm;
    warm.start_is_optimum = true;
    const RefineReport cold_cert = refine(sys_h_space(), kTarget, {}, obj, slsqp.x, Solver::ipopt, {});
    const RefineReport warm_cert = refine(sys_h_space(), kTarget, {}, obj, slsqp.x, Solver::ipopt, warm);
    ASSERT_EQ(cold_cert.status, RefineStatus::converged) << cold_cert.message;
    ASSERT_EQ(warm_cert.status, RefineStatus::converged) << warm_cert.message;
    const double scale = std::max(1.0, std::abs(slsqp.objective));
    EXPECT_LT(std::abs(warm_cert.objective - slsqp.objective) / scale, 1e-9) << obj.name();
    EXPECT_LT(std::abs(cold_cert.objective - slsqp.objective) / scale, 1e-9) << obj.name();
    std::printf("[ measured ] %s certificate: %d iterations from the optimum, %d from Ipopt's start\n",
                obj.name().c_str(), warm_cert.iterations, cold_cert.iterations);
    cold_iterations += cold_cert.iterations;
    warm_iterations += warm_cert.iterations;
  }
  EXPECT_LT(warm_iterations, cold_iterations);
}

}  // namespace
}  // namespace limbmatch
