#include "limbmatch/search/refine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "limbmatch/core/format.hpp"
#include "limbmatch/search/validate.hpp"
#include "refine_backends.hpp"

namespace limbmatch {

std::string to_string(Solver s) {
  switch (s) {
    case Solver::nlopt_slsqp: return "nlopt_slsqp";
    case Solver::nlopt_cobyla: return "nlopt_cobyla";
    case Solver::ipopt: return "ipopt";
  }
  return "unknown";
}

SolverAvailability solver_availability(Solver s) {
  if (s == Solver::ipopt) return ipopt_availability();
  return {true, "NLopt, linked in"};
}

bool solver_available(Solver s) { return solver_availability(s).available; }

std::string to_string(RefineCertify c) {
  return c == RefineCertify::every_start ? "every_start" : "best";
}

std::string to_string(RefineStatus s) {
  switch (s) {
    case RefineStatus::converged: return "converged";
    case RefineStatus::infeasible: return "infeasible";
    case RefineStatus::max_iterations: return "max_iterations";
    case RefineStatus::failed: return "failed";
    case RefineStatus::cancelled: return "cancelled";
  }
  return "unknown";
}

namespace {

// Objective, residual and violation of a design, recomputed from its realized
// limb (not from the problem's polynomials).
void evaluate(RefineReport& r, const DesignSpace& space, const Coefficients& target,
              const MatchSpec& match, const Objective& objective, const DesignProblem& problem,
              const std::vector<double>& vars) {
  // Reported snapped onto the bounds it touches within the tie tolerance.
  r.x = design_part(problem, vars);
  if (r.x.size() == space.variable_count()) r.x = snapped_to_bounds(space, r.x, kReportSnapTolerance);
  r.lambda = problem.has_lambda ? vars.back() : 1.0;
  r.objective = objective_value(space, objective, r.x);
  r.max_residual =
      max_relative_residual(coefficients(realize(space, r.x)), target, match.level, r.lambda);
  r.max_violation = std::max(0.0, max_violation(problem, vars));
}

// Why a start cannot be used, or "" if it can (then `vars` holds it, clamped
// onto the bounds). A start is only a hint: grid designs that sit on a bound
// carry round-off of the order of the tie tolerance (an exact design at a
// lambda-interval end, say), so starts within 1e-6 of the range's scale are
// projected onto the range; only clearly outside starts are refused.
std::string prepare_start(const DesignProblem& p, const DesignVector& start,
                          const Coefficients& target, const DesignSpace& space,
                          std::vector<double>& vars) {
  if (start.size() != 2 * p.free_count)
    return "start has " + std::to_string(start.size()) + " variables, the design space " +
           std::to_string(2 * p.free_count);
  vars.assign(start.begin(), start.end());
  if (p.has_lambda)
    vars.push_back(similarity_factor(coefficients(realize(space, start)), target));
  for (std::size_t i = 0; i < p.variable_count; ++i) {
    if (!std::isfinite(vars[i]))
      return "start variable " + p.variable_names[i] + " is not a finite number";
    const double tie = 1e-6 * std::max(1.0, std::max(std::abs(p.lower[i]), std::abs(p.upper[i])));
    if (p.has_lambda && i + 1 == p.variable_count) {
      vars[i] = std::clamp(vars[i], p.lower[i], p.upper[i]);  // lambda is ours to choose
      continue;
    }
    if (vars[i] < p.lower[i] - tie || vars[i] > p.upper[i] + tie)
      return "start variable " + p.variable_names[i] + " = " + format_number(vars[i]) +
             " lies outside its range [" + format_number(p.lower[i]) + ", " +
             format_number(p.upper[i]) + "]";
    vars[i] = std::clamp(vars[i], p.lower[i], p.upper[i]);
  }
  return {};
}

}  // namespace

RefineReport refine(const DesignSpace& space, const Coefficients& target, const MatchSpec& match,
                    const Objective& objective, const DesignVector& start, Solver solver,
                    const RefineOptions& options, const Cancellation* cancel) {
  RefineReport r;
  r.solver = solver;
  r.start = start;
  r.x = start;
  // Invalid arguments are a failed status too (the no-throw contract).
  if (solver != Solver::nlopt_slsqp && solver != Solver::nlopt_cobyla && solver != Solver::ipopt) {
    r.message = "invalid input: solver: not nlopt_slsqp, nlopt_cobyla or ipopt (value " +
                std::to_string(static_cast<int>(solver)) + ")";
    return r;
  }
  if (const auto problems = validate_refine(space, match, objective, options); !problems.empty()) {
    r.message = "invalid input: " + problems_text(problems);
    return r;
  }
  const DesignProblem problem = make_design_problem(space, target, match, objective);
  std::vector<double> x0;
  if (std::string why = prepare_start(problem, start, target, space, x0); !why.empty()) {
    r.message = why;
    return r;
  }
  evaluate(r, space, target, match, objective, problem, x0);
  if (std::string why = length_mismatch(space, target, match.level); !why.empty()) {
    r.status = RefineStatus::infeasible;
    r.message = why;
    return r;
  }

  if (cancelled(cancel)) {
    r.status = RefineStatus::cancelled;
    r.message = "cancelled before the solve";
    return r;
  }
  const auto t0 = std::chrono::steady_clock::now();
  SolverOutcome out = solver == Solver::ipopt ? solve_ipopt(problem, x0, options, cancel)
                                              : solve_nlopt(problem, x0, solver, options, cancel);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.message = out.message;
  r.iterations = out.iterations;
  r.evaluations = out.evaluations;
  if (out.x.size() != problem.variable_count) out.x = x0;
  evaluate(r, space, target, match, objective, problem, out.x);
  const bool feasible = std::isfinite(r.objective) &&
                        r.max_residual <= options.acceptance_tolerance &&
                        r.max_violation <= options.acceptance_tolerance;
  r.status = out.status;
  if (out.status == RefineStatus::converged && !feasible) r.status = RefineStatus::infeasible;
  return r;
}

}  // namespace limbmatch
