// NLopt adapter: SLSQP with the problem's analytic gradients, COBYLA without
// derivatives. Uses NLopt's C interface so that every outcome is a returned
// code (the C++ wrapper throws for several of them).
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <vector>

#include "limbmatch/refine.hpp"

namespace limbmatch {

namespace {

struct Context {
  const DesignProblem* p = nullptr;
  int evaluations = 0;
  std::vector<double> c, jac;  // scratch for all constraints
};

double objective_cb(unsigned n, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<Context*>(data);
  ++ctx->evaluations;
  (void)n;
  if (grad) problem_objective_gradient(*ctx->p, x, grad);
  return problem_objective(*ctx->p, x);
}

// Equalities: the scaled residuals themselves.
void equality_cb(unsigned m, double* result, unsigned n, const double* x, double* grad,
                 void* data) {
  auto* ctx = static_cast<Context*>(data);
  problem_constraints(*ctx->p, x, ctx->c.data());
  std::copy(ctx->c.begin(), ctx->c.begin() + m, result);
  if (grad) {
    problem_jacobian(*ctx->p, x, ctx->jac.data());
    std::copy(ctx->jac.begin(), ctx->jac.begin() + static_cast<std::ptrdiff_t>(m) * n, grad);
  }
}

// Inequalities in NLopt's form g <= 0: for each link constraint with a finite
// upper bound, g = s - hi; with a finite lower bound, g = lo - s (scaled).
struct InequalityRow {
  std::size_t constraint;  // row in problem_constraints
  double bound;            // scaled bound
  double sign;             // +1: s - bound, -1: bound - s
};

struct InequalityContext {
  Context* base = nullptr;
  std::vector<InequalityRow> rows;
};

void inequality_cb(unsigned m, double* result, unsigned n, const double* x, double* grad,
                   void* data) {
  auto* ic = static_cast<InequalityContext*>(data);
  Context* ctx = ic->base;
  problem_constraints(*ctx->p, x, ctx->c.data());
  if (grad) problem_jacobian(*ctx->p, x, ctx->jac.data());
  for (unsigned i = 0; i < m; ++i) {
    const InequalityRow& row = ic->rows[i];
    result[i] = row.sign * (ctx->c[row.constraint] - row.bound);
    if (grad)
      for (unsigned j = 0; j < n; ++j) grad[i * n + j] = row.sign * ctx->jac[row.constraint * n + j];
  }
}

RefineStatus map_status(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
    // SLSQP typically ends here at a solution (its line search cannot improve
    // on round-off); refine() then checks the point's feasibility itself.
    case NLOPT_ROUNDOFF_LIMITED: return RefineStatus::converged;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED: return RefineStatus::max_iterations;
    default: return RefineStatus::failed;
  }
}

}  // namespace

SolverOutcome solve_nlopt(const DesignProblem& problem, const std::vector<double>& x0,
                          Solver solver, const RefineOptions& options) {
  SolverOutcome out;
  out.x = x0;
  const unsigned n = static_cast<unsigned>(problem.variable_count);
  const bool cobyla = solver == Solver::nlopt_cobyla;
  nlopt_opt opt = nlopt_create(cobyla ? NLOPT_LN_COBYLA : NLOPT_LD_SLSQP, n);
  if (!opt) {
    out.message = "nlopt_create failed";
    return out;
  }
  try {
    Context ctx;
    ctx.p = &problem;
    ctx.c.resize(problem.constraint_count());
    ctx.jac.resize(problem.constraint_count() * n);
    InequalityContext ictx;
    ictx.base = &ctx;
    for (std::size_t i = 0; i < problem.inequalities.size(); ++i) {
      const LinkInequality& g = problem.inequalities[i];
      const std::size_t row = problem.equalities.size() + i;
      if (std::isfinite(g.hi)) ictx.rows.push_back({row, g.hi / g.length, 1.0});
      if (std::isfinite(g.lo)) ictx.rows.push_back({row, g.lo / g.length, -1.0});
    }
    const unsigned meq = static_cast<unsigned>(problem.equalities.size());
    const unsigned mineq = static_cast<unsigned>(ictx.rows.size());
    const std::vector<double> eq_tol(meq, options.equality_tolerance);
    // Inequalities are in metres / link length: the same relative tolerance.
    const std::vector<double> ineq_tol(mineq, options.equality_tolerance);

    nlopt_result setup = NLOPT_SUCCESS;
    const auto check = [&](nlopt_result r) {
      if (r < 0 && setup >= 0) setup = r;
    };
    check(nlopt_set_lower_bounds(opt, problem.lower.data()));
    check(nlopt_set_upper_bounds(opt, problem.upper.data()));
    check(nlopt_set_min_objective(opt, objective_cb, &ctx));
    check(nlopt_add_equality_mconstraint(opt, meq, equality_cb, &ctx, eq_tol.data()));
    if (mineq > 0)
      check(nlopt_add_inequality_mconstraint(opt, mineq, inequality_cb, &ictx, ineq_tol.data()));
    check(nlopt_set_ftol_rel(opt, options.objective_tolerance));
    check(nlopt_set_maxeval(opt, cobyla ? options.max_evaluations_derivative_free
                                        : options.max_iterations));
    if (setup < 0) {
      out.message = std::string("NLopt set-up: ") + nlopt_result_to_string(setup);
      nlopt_destroy(opt);
      return out;
    }
    // SLSQP's linearisation cannot move a position whose mass sits exactly at
    // 0 (every derivative with respect to it vanishes there), so it stalls at
    // such degenerate vertices, which grid designs often are. Start it a
    // little inside every bound instead (the equalities are restored by the
    // solve itself).
    if (!cobyla)
      for (unsigned i = 0; i < n; ++i) {
        const double inset = 1e-3 * (problem.upper[i] - problem.lower[i]);
        out.x[i] = std::clamp(out.x[i], problem.lower[i] + inset, problem.upper[i] - inset);
      }
    // SLSQP may stop on the objective's change before the equalities are
    // tight; restarting it from where it stopped (a fresh quasi-Newton model)
    // finishes the job. At most a few rounds within the evaluation budget.
    const int budget = cobyla ? options.max_evaluations_derivative_free : options.max_iterations;
    for (int round = 0; round < (cobyla ? 1 : 3); ++round) {
      double f = 0.0;
      const nlopt_result r = nlopt_optimize(opt, out.x.data(), &f);
      out.status = map_status(r);
      out.message = nlopt_result_to_string(r);
      if (const char* err = nlopt_get_errmsg(opt)) out.message += std::string(": ") + err;
      if (out.status != RefineStatus::converged || ctx.evaluations >= budget) break;
      problem_constraints(problem, out.x.data(), ctx.c.data());
      double worst = 0.0;
      for (unsigned i = 0; i < meq; ++i) worst = std::max(worst, std::abs(ctx.c[i]));
      if (worst <= options.equality_tolerance) break;
      nlopt_set_maxeval(opt, budget - ctx.evaluations);
    }
    out.evaluations = ctx.evaluations;
    out.iterations = ctx.evaluations;
  } catch (const std::exception& e) {
    out.status = RefineStatus::failed;
    out.message = std::string("NLopt: ") + e.what();
  }
  nlopt_destroy(opt);
  return out;
}

}  // namespace limbmatch
