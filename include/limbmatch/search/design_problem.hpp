// The continuous design problem, independent of any solver: variables,
// bounds, coefficient equalities, link inequalities and the objective, with
// exact first derivatives and the exact Hessian of the Lagrangian.
//
// Every coefficient is a sum of link moments; a free mass (m, r) contributes
// (m, m r, m r^2), where its absolute position r is a sum of position
// variables (one for a `position` anchor, a chain for `offset` anchors).
// The equalities are therefore cubic polynomials in the variables and their
// derivatives are exact in closed form.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/search/design_space.hpp"

namespace limbmatch {

// One free mass as the problem sees it.
struct ProblemMass {
  std::size_t mass_var = 0;                // index of its mass variable
  std::vector<std::size_t> position_vars;  // r = sum of these variables [m]
  bool on_shank = false;                   // link 2 (otherwise link 1)
};

// A matched coefficient, scaled relatively:
//   c(x) = (constant + sum_i (w0 m_i + w1 m_i r_i + w2 m_i r_i^2) - mu * target) / scale
// with mu = lambda (the last variable) for `similar`, 1 otherwise. Each
// weight w* is per link: weights[0] for thigh masses, weights[1] for shank.
struct CoefficientEquality {
  std::size_t coefficient = 0;  // index into kCoefficientNames
  double constant = 0.0;        // fixed parts' contribution [unit of the coefficient]
  double target = 0.0;          // the reference's value [unit of the coefficient]
  double scale = 1.0;           // |target| (1 where the target is 0)
  double weights[2][3] = {};    // [link][w0, w1, w2]: [1], [1/m], [1/m^2] times the unit
  bool proportional = false;    // `similar`: compared with lambda * target
};

// Sum of position variables bounded by [lo, hi] (a mass on its link),
// scaled by the link length: g(x) = (sum x[vars]) / length in [lo, hi] / length.
struct LinkInequality {
  std::vector<std::size_t> vars;
  double lo = 0.0;      // [m]; -inf when implied by the bounds
  double hi = 0.0;      // [m]; +inf when implied by the bounds
  double length = 1.0;  // link length [m], > 0 (the scale)
  std::string name;     // e.g. "m1b on the thigh"
};

struct DesignProblem {
  std::size_t free_count = 0;      // free masses; design variables are 2 * free_count
  std::size_t variable_count = 0;  // 2 * free_count (+1 for lambda with `similar`)
  bool has_lambda = false;         // `similar`: the last variable is lambda [-]
  std::vector<double> lower;       // per variable [kg], [m] or [-]
  std::vector<double> upper;
  std::vector<std::string> variable_names;
  std::vector<ProblemMass> masses;
  std::vector<CoefficientEquality> equalities;
  std::vector<LinkInequality> inequalities;
  Objective objective;
  // +1 or -1: the objective is +-lambda instead (a `similar` problem's extreme
  // common factors, feasibility.hpp); 0: `objective`.
  double lambda_objective = 0.0;
  std::vector<double> objective_widths;  // closest: each design variable's range width (> 0)
  double fixed_mass[2] = {0.0, 0.0};     // fixed parts' mass per link [kg]

  // The `nearest` level's objectives (nearest.hpp), each replacing `objective`:
  // - surrogate_rows non-empty: rho^T W rho with rho_j = ln(v_j(x) / target_j)
  //   over these rows (built like the equalities, not constraints) and
  //   W = surrogate_weights (rows x rows, row-major, symmetric); analytic
  //   gradient, no Hessian (NLopt's solvers only, not Ipopt);
  // - black_box set: its value at x (derivative-free solvers only: COBYLA).
  std::vector<CoefficientEquality> surrogate_rows;
  std::vector<double> surrogate_weights;
  std::function<double(const double* x)> black_box;
  // COBYLA's initial step relative to each variable's range; 0: NLopt's own.
  double initial_step = 0.0;

  // Equalities first, then inequalities.
  std::size_t constraint_count() const { return equalities.size() + inequalities.size(); }
};

// Builds the problem. For `kinematic` the equalities are a, d, e, f; `full`
// adds k, s; `similar` is a, d, e, f = lambda x target. b = d l1 and h are
// implied by the fixed link lengths, so they are not separate equalities
// (they would make the Jacobian rank-deficient); `length_mismatch` says
// whether the design's lengths differ from the target's (then no design can
// match and the message says why).
DesignProblem make_design_problem(const DesignSpace& space, const Coefficients& target,
                                  const MatchSpec& match, const Objective& objective);

// Empty if the design space's link lengths agree with the target's
// (l1 = b / d, l1 + l2 = h), else a message saying which one differs.
std::string length_mismatch(const DesignSpace& space, const Coefficients& target,
                            MatchLevel level);

// All functions take the full variable vector x (variable_count entries).
double problem_objective(const DesignProblem& p, const double* x);
void problem_objective_gradient(const DesignProblem& p, const double* x, double* grad);

// c[0..constraint_count): scaled equality residuals, then scaled inequality
// sums (compare with inequality_bounds).
void problem_constraints(const DesignProblem& p, const double* x, double* c);
// Dense row-major Jacobian, constraint_count x variable_count.
void problem_jacobian(const DesignProblem& p, const double* x, double* jac);
// The equalities alone (the leading rows of the two above), for solvers that
// take equalities and inequalities apart: c[0..equalities.size()) and the
// equalities.size() x variable_count row-major Jacobian.
void problem_equalities(const DesignProblem& p, const double* x, double* c);
void problem_equality_jacobian(const DesignProblem& p, const double* x, double* jac);
// Dense symmetric Hessian of sigma * objective + sum_j mult[j] * c_j,
// variable_count x variable_count, row-major.
void problem_lagrangian_hessian(const DesignProblem& p, const double* x, double sigma,
                                const double* mult, double* hess);

// The design vector (without lambda) of a full variable vector.
DesignVector design_part(const DesignProblem& p, const std::vector<double>& x);

// ln(v_j / target_j) of every surrogate row at x (the log-coefficient
// residuals, clamped at ln 1e-12 for a vanishing coefficient).
std::vector<double> surrogate_residuals(const DesignProblem& p, const double* x);

// Largest bound or inequality violation of x, in the variables' own units
// ([kg], [m], [-]): 0 for a point inside every bound and link constraint.
double max_violation(const DesignProblem& p, const std::vector<double>& x);

}  // namespace limbmatch
