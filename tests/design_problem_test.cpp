// The solver-neutral design problem: its constraint values against the
// coefficients of the realized limb, and every analytic derivative (objective
// gradient, constraint Jacobian, Hessian of the Lagrangian) against finite
// differences at random points.
#include "limbmatch/search/design_problem.hpp"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace limbmatch {
namespace {

using test::sys_h_space;

// The same with fixed parts on both links (a socket and residual limb on the
// thigh, a foot segment on the shank), so the problem's constants matter.
DesignSpace fixed_parts_space() {
  DesignSpace s = sys_h_space();
  s.thigh.fixed.masses = {{1.5, 0.1}};
  s.thigh.fixed.segments = {{3.0, 0.12, 0.02}};
  s.shank.fixed.segments = {{0.8, 0.45, 0.001}};
  return s;
}

// Independent route to the constraint values: realize the limb and take its
// coefficients (limb.cpp, coefficients.cpp), then scale as documented.
std::vector<double> constraints_via_limb(const DesignSpace& space, const DesignProblem& p,
                                         const std::vector<double>& x) {
  const auto c = to_array(coefficients(realize(space, design_part(p, x))));
  const double mu = p.has_lambda ? x.back() : 1.0;
  std::vector<double> out;
  for (const auto& eq : p.equalities)
    out.push_back((c[eq.coefficient] - (eq.proportional ? mu : 1.0) * eq.target) / eq.scale);
  for (const auto& g : p.inequalities) {
    double s = 0.0;
    for (std::size_t v : g.vars) s += x[v];
    out.push_back(s / g.length);
  }
  return out;
}

std::vector<double> random_point(const DesignProblem& p, std::mt19937& rng) {
  std::vector<double> x(p.variable_count);
  for (std::size_t i = 0; i < x.size(); ++i) {
    // Keep away from a zero shank mass (the ratio objective's pole).
    const double lo = p.lower[i] + 0.1 * (p.upper[i] - p.lower[i]);
    x[i] = std::uniform_real_distribution<double>(lo, p.upper[i])(rng);
  }
  return x;
}

struct Case {
  const char* name;
  DesignSpace space;
  MatchSpec match;
};

std::vector<Case> cases() {
  return {{"kinematic", sys_h_space(), {MatchLevel::kinematic, {1, 1}}},
          {"full", sys_h_space(), {MatchLevel::full, {1, 1}}},
          {"similar_fixed", fixed_parts_space(), {MatchLevel::similar, {0.3, 1.0}}},
          {"full_fixed", fixed_parts_space(), {MatchLevel::full, {1, 1}}}};
}

std::vector<Objective> objectives(const DesignProblem& p, std::mt19937& rng) {
  Objective closest{ObjectiveKind::closest, design_part(p, random_point(p, rng))};
  return {{ObjectiveKind::min_mass, {}},
          {ObjectiveKind::max_mass, {}},
          {ObjectiveKind::min_ratio, {}},
          {ObjectiveKind::max_ratio, {}},
          closest};
}

using test::kTarget;

TEST(DesignProblem, EqualitiesPerLevelHaveFullRankJacobian) {
  // b and h are implied by the fixed lengths: kinematic/similar match a, d,
  // e, f (4 rows), full adds k, s (6). A redundant row would make the rank
  // smaller than the row count.
  std::mt19937 rng(7);
  for (const Case& c : cases()) {
    const DesignProblem p = make_design_problem(c.space, kTarget, c.match, {});
    const std::size_t rows = c.match.level == MatchLevel::full ? 6u : 4u;
    ASSERT_EQ(p.equalities.size(), rows) << c.name;
    // Both offset masses need a link constraint (0.4 + 0.4 > 0.6, 0.2 + 0.4 > 0.5).
    ASSERT_EQ(p.inequalities.size(), 2u) << c.name;
    const auto x = random_point(p, rng);
    std::vector<double> jac(p.constraint_count() * p.variable_count);
    problem_jacobian(p, x.data(), jac.data());
    Eigen::MatrixXd J(rows, p.variable_count);
    for (std::size_t i = 0; i < rows; ++i)
      for (std::size_t j = 0; j < p.variable_count; ++j) J(i, j) = jac[i * p.variable_count + j];
    EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(J).rank(), static_cast<Eigen::Index>(rows))
        << c.name;
  }
}

TEST(DesignProblem, ValuesMatchTheRealizedLimb) {
  std::mt19937 rng(11);
  for (const Case& c : cases()) {
    for (int trial = 0; trial < 20; ++trial) {
      DesignProblem p = make_design_problem(c.space, kTarget, c.match, {});
      const auto x = random_point(p, rng);
      std::vector<double> got(p.constraint_count());
      problem_constraints(p, x.data(), got.data());
      const auto want = constraints_via_limb(c.space, p, x);
      // Same sums in a different order: round-off of O(1) scaled values.
      for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << c.name;
      for (const Objective& obj : objectives(p, rng)) {
        p.objective = obj;
        const double a = problem_objective(p, x.data());
        const double b = objective_value(c.space, obj, design_part(p, x));
        EXPECT_NEAR(a, b, 1e-12 * std::max(1.0, std::abs(b))) << c.name << " " << obj.name();
      }
    }
  }
}

TEST(DesignProblem, GradientsMatchFiniteDifferences) {
  std::mt19937 rng(13);
  // Central differences with h = 1e-6 (relative to the variable's range):
  // truncation h^2 f''' / 6 ~ 1e-12, round-off eps |f| / h ~ 1e-10.
  const double tol = 1e-7;
  for (const Case& c : cases()) {
    DesignProblem p = make_design_problem(c.space, kTarget, c.match, {});
    for (int trial = 0; trial < 10; ++trial) {
      const auto x = random_point(p, rng);
      const std::size_t n = p.variable_count, m = p.constraint_count();
      std::vector<double> jac(m * n);
      problem_jacobian(p, x.data(), jac.data());
      for (const Objective& obj : objectives(p, rng)) {
        p.objective = obj;
        std::vector<double> grad(n);
        problem_objective_gradient(p, x.data(), grad.data());
        for (std::size_t j = 0; j < n; ++j) {
          const double h = 1e-6 * (p.upper[j] - p.lower[j]);
          auto xp = x, xm = x;
          xp[j] += h;
          xm[j] -= h;
          // The objective through objective_value (design_space.cpp), lambda-free.
          const auto f = [&](const std::vector<double>& v) {
            return objective_value(c.space, obj, design_part(p, v));
          };
          const double fd = (f(xp) - f(xm)) / (2 * h);
          EXPECT_NEAR(grad[j], fd, tol * std::max(1.0, std::abs(fd)))
              << c.name << " " << obj.name() << " d/d" << p.variable_names[j];
        }
      }
      for (std::size_t j = 0; j < n; ++j) {
        const double h = 1e-6 * (p.upper[j] - p.lower[j]);
        auto xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        const auto cp = constraints_via_limb(c.space, p, xp), cm = constraints_via_limb(c.space, p, xm);
        for (std::size_t i = 0; i < m; ++i) {
          const double fd = (cp[i] - cm[i]) / (2 * h);
          EXPECT_NEAR(jac[i * n + j], fd, tol * std::max(1.0, std::abs(fd)))
              << c.name << " row " << i << " d/d" << p.variable_names[j];
        }
      }
    }
  }
}

// The equality-only functions (what the NLopt adapter calls) are the leading
// rows of the full ones, exactly, and write nothing past their own rows.
TEST(DesignProblem, EqualityFunctionsAreTheLeadingRows) {
  std::mt19937 rng(19);
  constexpr double kSentinel = 12345.0;
  for (const Case& c : cases()) {
    const DesignProblem p = make_design_problem(c.space, kTarget, c.match, {});
    const std::size_t n = p.variable_count, m = p.constraint_count(), me = p.equalities.size();
    for (int trial = 0; trial < 5; ++trial) {
      const auto x = random_point(p, rng);
      std::vector<double> all(m), jac(m * n), eq(me + 1, kSentinel), eq_jac(me * n + 1, kSentinel);
      problem_constraints(p, x.data(), all.data());
      problem_jacobian(p, x.data(), jac.data());
      problem_equalities(p, x.data(), eq.data());
      problem_equality_jacobian(p, x.data(), eq_jac.data());
      for (std::size_t i = 0; i < me; ++i) EXPECT_EQ(eq[i], all[i]) << c.name << " row " << i;
      for (std::size_t k = 0; k < me * n; ++k) EXPECT_EQ(eq_jac[k], jac[k]) << c.name << " entry " << k;
      EXPECT_EQ(eq[me], kSentinel) << c.name;
      EXPECT_EQ(eq_jac[me * n], kSentinel) << c.name;
    }
  }
}

TEST(DesignProblem, LagrangianHessianMatchesFiniteDifferences) {
  std::mt19937 rng(17);
  for (const Case& c : cases()) {
    DesignProblem p = make_design_problem(c.space, kTarget, c.match, {});
    const std::size_t n = p.variable_count, m = p.constraint_count();
    for (const Objective& obj : objectives(p, rng)) {
      p.objective = obj;
      for (int trial = 0; trial < 3; ++trial) {
        const auto x = random_point(p, rng);
        const double sigma = std::uniform_real_distribution<double>(0.5, 2.0)(rng);
        std::vector<double> y(m);
        for (double& v : y) v = std::uniform_real_distribution<double>(-3.0, 3.0)(rng);
        std::vector<double> H(n * n);
        problem_lagrangian_hessian(p, x.data(), sigma, y.data(), H.data());

        // (1) Second differences of the Lagrangian's value, computed through
        // the realized limb and objective_value (independent of every analytic
        // derivative). h = 1e-4 of the range: round-off eps |L| / h^2 ~ 1e-7,
        // truncation 0 for the cubic equalities and ~h^2 for the ratio.
        const auto L = [&](const std::vector<double>& v) {
          const auto cv = constraints_via_limb(c.space, p, v);
          double s = sigma * objective_value(c.space, obj, design_part(p, v));
          for (std::size_t i = 0; i < m; ++i) s += y[i] * cv[i];
          return s;
        };
        for (std::size_t i = 0; i < n; ++i)
          for (std::size_t j = 0; j <= i; ++j) {
            const double hi = 1e-4 * (p.upper[i] - p.lower[i]), hj = 1e-4 * (p.upper[j] - p.lower[j]);
            const auto at = [&](double si, double sj) {
              auto v = x;
              v[i] += si * hi;
              v[j] += sj * hj;
              return L(v);
            };
            const double fd = (at(1, 1) - at(1, -1) - at(-1, 1) + at(-1, -1)) / (4 * hi * hj);
            EXPECT_NEAR(H[i * n + j], fd, 1e-4 * std::max(1.0, std::abs(fd)))
                << c.name << " " << obj.name() << " d2/d" << p.variable_names[i] << " d"
                << p.variable_names[j];
            EXPECT_EQ(H[i * n + j], H[j * n + i]);  // stored symmetric
          }

        // (2) Central differences of the (separately checked) analytic
        // gradient of the Lagrangian: a tighter check, h = 1e-6.
        const auto grad_L = [&](const std::vector<double>& v) {
          std::vector<double> g(n), jac(m * n);
          problem_objective_gradient(p, v.data(), g.data());
          problem_jacobian(p, v.data(), jac.data());
          for (std::size_t k = 0; k < n; ++k) {
            g[k] *= sigma;
            for (std::size_t r = 0; r < m; ++r) g[k] += y[r] * jac[r * n + k];
          }
          return g;
        };
        for (std::size_t j = 0; j < n; ++j) {
          const double h = 1e-6 * (p.upper[j] - p.lower[j]);
          auto xp = x, xm = x;
          xp[j] += h;
          xm[j] -= h;
          const auto gp = grad_L(xp), gm = grad_L(xm);
          for (std::size_t i = 0; i < n; ++i) {
            const double fd = (gp[i] - gm[i]) / (2 * h);
            EXPECT_NEAR(H[i * n + j], fd, 1e-7 * std::max(1.0, std::abs(fd)))
                << c.name << " " << obj.name();
          }
        }
      }
    }
  }
}

TEST(DesignProblem, ViolationMeasuresBoundsAndLinkConstraints) {
  const DesignSpace space = sys_h_space();
  const DesignProblem p = make_design_problem(space, kTarget, {}, {});
  // Sys H itself: inside every bound, l1a + l1b = 0.4 <= 0.6.
  std::vector<double> x{4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2};
  EXPECT_EQ(max_violation(p, x), 0.0);
  x[3] = 0.45;  // l1a + l1b = 0.65: 0.05 m past the knee
  EXPECT_NEAR(max_violation(p, x), 0.05, 1e-15);
  x[3] = 0.2;
  x[0] = 8.25;  // 0.25 kg over m1a's bound
  EXPECT_NEAR(max_violation(p, x), 0.25, 1e-15);
}

TEST(DesignProblem, LengthMismatchIsExplained) {
  DesignSpace space = sys_h_space();
  EXPECT_EQ(length_mismatch(space, kTarget, MatchLevel::kinematic), "");
  space.thigh.length = 0.55;
  const std::string why = length_mismatch(space, kTarget, MatchLevel::kinematic);
  EXPECT_NE(why.find("thigh length"), std::string::npos) << why;
  space.thigh.length = 0.6;
  space.shank.length = 0.45;
  EXPECT_NE(length_mismatch(space, kTarget, MatchLevel::full).find("leg length"), std::string::npos);
}

}  // namespace
}  // namespace limbmatch
