// NLopt adapter: SLSQP with the problem's analytic gradients, COBYLA without
// derivatives. Uses NLopt's C interface so that every outcome is a returned
// code (the C++ wrapper throws for several of them).
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <vector>

#include "limbmatch/search/refine.hpp"
#include "refine_backends.hpp"

namespace limbmatch {

namespace {

struct Context {
  const DesignProblem* p = nullptr;
  int evaluations = 0;
  nlopt_opt opt = nullptr;
  const Cancellation* cancel = nullptr;
};

double objective_cb(unsigned n, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<Context*>(data);
  ++ctx->evaluations;
  // NLopt returns NLOPT_FORCED_STOP once this evaluation is done.
  if (cancelled(ctx->cancel)) nlopt_force_stop(ctx->opt);
  (void)n;
  if (grad) problem_objective_gradient(*ctx->p, x, grad);
  return problem_objective(*ctx->p, x);
}

// Equalities: the scaled residuals themselves, written straight into NLopt's
// arrays (its m x n row-major gradient is the equality Jacobian's layout).
void equality_cb(unsigned m, double* result, unsigned n, const double* x, double* grad,
                 void* data) {
  const DesignProblem& p = *static_cast<Context*>(data)->p;
  (void)m;
  (void)n;
  problem_equalities(p, x, result);
  if (grad) problem_equality_jacobian(p, x, grad);
}

// Inequalities in NLopt's form g <= 0: for each link constraint with a finite
// upper bound, g = s - hi; with a finite lower bound, g = lo - s (scaled).
// They are linear, so they are evaluated here without the equalities.
struct InequalityRow {
  const LinkInequality* g;  // the link constraint
  double bound;             // scaled bound
  double sign;              // +1: s - bound, -1: bound - s
};

void inequality_cb(unsigned m, double* result, unsigned n, const double* x, double* grad,
                   void* data) {
  const auto& rows = *static_cast<const std::vector<InequalityRow>*>(data);
  if (grad) std::fill(grad, grad + static_cast<std::size_t>(m) * n, 0.0);
  for (unsigned i = 0; i < m; ++i) {
    const InequalityRow& row = rows[i];
    double s = 0.0;
    for (std::size_t v : row.g->vars) s += x[v];
    result[i] = row.sign * (s / row.g->length - row.bound);
    if (grad)
      for (std::size_t v : row.g->vars) grad[i * n + v] += row.sign / row.g->length;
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
                          Solver solver, const RefineOptions& options,
                          const Cancellation* cancel) {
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
    ctx.opt = opt;
    ctx.cancel = cancel;
    std::vector<InequalityRow> rows;
    for (const LinkInequality& g : problem.inequalities) {
      if (std::isfinite(g.hi)) rows.push_back({&g, g.hi / g.length, 1.0});
      if (std::isfinite(g.lo)) rows.push_back({&g, g.lo / g.length, -1.0});
    }
    const unsigned meq = static_cast<unsigned>(problem.equalities.size());
    const unsigned mineq = static_cast<unsigned>(rows.size());
    std::vector<double> residuals(meq);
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
    if (meq > 0)  // the `nearest` problems have none
      check(nlopt_add_equality_mconstraint(opt, meq, equality_cb, &ctx, eq_tol.data()));
    if (mineq > 0)
      check(nlopt_add_inequality_mconstraint(opt, mineq, inequality_cb, &rows, ineq_tol.data()));
    check(nlopt_set_ftol_rel(opt, options.objective_tolerance));
    if (cobyla && problem.initial_step > 0.0) {
      std::vector<double> step(n);
      for (unsigned i = 0; i < n; ++i)
        step[i] = std::max(problem.initial_step * (problem.upper[i] - problem.lower[i]), 1e-12);
      check(nlopt_set_initial_step(opt, step.data()));
    }
    check(nlopt_set_maxeval(opt, cobyla ? options.max_evaluations_derivative_free
                                        : options.max_iterations));
    if (setup < 0) {
      out.message = std::string("NLopt set-up: ") + nlopt_result_to_string(setup);
      nlopt_destroy(opt);
      return out;
    }
    // The variables are passed in their own units, unscaled. Mapping each onto
    // its range, or rescaling the objective, was measured over the 470
    // brute-force grid starts of tests/refine_test.cpp: no choice lowered the
    // minimum-mass evaluations robustly (mean 65 unscaled, 89 range-scaled),
    // and some cost optima of other objectives. What costs the iterations is
    // SLSQP's L1 line search, which cuts the steps towards the degenerate
    // minimum (a mass driven to 0 along a curved manifold on which the mass
    // barely changes), not its quasi-Newton start.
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
      out.status = r == NLOPT_FORCED_STOP && cancelled(cancel) ? RefineStatus::cancelled
                                                                : map_status(r);
      out.message = nlopt_result_to_string(r);
      if (const char* err = nlopt_get_errmsg(opt)) out.message += std::string(": ") + err;
      if (out.status != RefineStatus::converged || ctx.evaluations >= budget) break;
      problem_equalities(problem, out.x.data(), residuals.data());
      double worst = 0.0;
      for (double c : residuals) worst = std::max(worst, std::abs(c));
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
