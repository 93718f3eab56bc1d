#include "limbmatch/search/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "limbmatch/core/input_error.hpp"
#include "limbmatch/search/design_problem.hpp"
#include "limbmatch/search/validate.hpp"
#include "halton.hpp"
#include "refine_backends.hpp"

namespace limbmatch {

namespace {

constexpr double kAccept = 1e-9;  // residual and violation of an accepted design
constexpr int kHaltonStarts = 15;

// The level's problem with every matched coefficient proportional to a
// free lambda >= 0 (the last variable).
DesignProblem scaled_problem(const DesignSpace& space, const Coefficients& target,
                             MatchLevel level) {
  const MatchLevel unscaled = level == MatchLevel::full ? MatchLevel::full : MatchLevel::kinematic;
  DesignProblem p = make_design_problem(space, target, MatchSpec{unscaled, {1.0, 1.0}}, {});
  p.has_lambda = true;
  p.lower.push_back(0.0);
  p.upper.push_back(0.0);  // set by lambda_bounds
  p.variable_names.push_back("lambda");
  p.variable_count = p.lower.size();
  for (CoefficientEquality& eq : p.equalities) eq.proportional = true;
  return p;
}

// Interval bounds of lambda from the variables' bounds alone: every term of
// an equality is m (w0 + w1 r + w2 r^2) with m, r, w >= 0, so each
// coefficient lies between its value at the lower and at the upper ends.
void lambda_bounds(const DesignProblem& p, double& lo, double& hi) {
  lo = 0.0;
  hi = std::numeric_limits<double>::infinity();
  for (const CoefficientEquality& eq : p.equalities) {
    if (!(eq.target > 0.0)) continue;
    double vlo = eq.constant, vhi = eq.constant;
    for (const ProblemMass& pm : p.masses) {
      double rlo = 0.0, rhi = 0.0;
      for (std::size_t v : pm.position_vars) rlo += p.lower[v], rhi += p.upper[v];
      const double* w = eq.weights[pm.on_shank ? 1 : 0];
      vlo += p.lower[pm.mass_var] * (w[0] + rlo * (w[1] + rlo * w[2]));
      vhi += p.upper[pm.mass_var] * (w[0] + rhi * (w[1] + rhi * w[2]));
    }
    lo = std::max(lo, vlo / eq.target);
    hi = std::min(hi, vhi / eq.target);
  }
}

std::vector<std::vector<double>> starts(const DesignProblem& p) {
  std::vector<std::vector<double>> out;
  for (int k = 0; k <= kHaltonStarts; ++k) {
    std::vector<double> x(p.variable_count);
    for (std::size_t i = 0; i < p.variable_count; ++i) {
      const double u = k == 0 ? 0.5 : halton(static_cast<unsigned>(k), halton_base(i));
      x[i] = p.lower[i] + u * (p.upper[i] - p.lower[i]);
    }
    out.push_back(std::move(x));
  }
  return out;
}

bool matches(const DesignProblem& p, const std::vector<double>& x) {
  std::vector<double> c(p.equalities.size());
  problem_equalities(p, x.data(), c.data());
  for (double r : c)
    if (!(std::abs(r) <= kAccept)) return false;
  return max_violation(p, x) <= kAccept;
}

std::string lambda_text(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.4g", x);
  return s;
}

std::string interval_text(double lo, double hi) {
  return lo == hi ? "lambda = " + lambda_text(lo)
                  : "lambda in [" + lambda_text(lo) + ", " + lambda_text(hi) + "]";
}

}  // namespace

ScaleRange feasible_scale_range(const DesignSpace& space, const Coefficients& target,
                                MatchLevel level, const Cancellation* cancel) {
  throw_if_any("design", validate(space));
  ScaleRange range;
  DesignProblem p = scaled_problem(space, target, level);
  lambda_bounds(p, range.bound_lo, range.bound_hi);
  if (!(range.bound_lo <= range.bound_hi) || !std::isfinite(range.bound_hi)) return range;
  p.lower.back() = range.bound_lo;
  p.upper.back() = range.bound_hi;
  RefineOptions options;
  options.max_iterations = 500;
  for (const std::vector<double>& x0 : starts(p)) {
    for (double direction : {1.0, -1.0}) {
      if (cancelled(cancel)) {
        range.cancelled = true;
        return range;
      }
      p.lambda_objective = direction;
      const SolverOutcome out = solve_nlopt(p, x0, Solver::nlopt_slsqp, options, cancel);
      ++range.solves;
      if (out.status != RefineStatus::converged || out.x.size() != p.variable_count ||
          !matches(p, out.x))
        continue;
      const double lambda = out.x.back();
      range.lo = range.found ? std::min(range.lo, lambda) : lambda;
      range.hi = range.found ? std::max(range.hi, lambda) : lambda;
      range.found = true;
      ++range.accepted;
    }
  }
  return range;
}

std::string no_solution_explanation(const MatchSpec& match, const ScaleRange& range) {
  const bool similar = match.level == MatchLevel::similar;
  const Range want = similar ? match.lambda : Range{1.0, 1.0};
  const std::string wanted = similar ? "no design for " + interval_text(want.lo, want.hi)
                                     : "no design matches the reference (lambda = 1)";
  const char* what = match.level == MatchLevel::full ? "a, d, e, f, k, s" : "a, d, e, f";
  if (range.cancelled) return wanted + "; the feasible range was not computed (cancelled)";
  if (!range.found)
    return wanted + "; no design of this space matches the reference's " + what +
           " at any common factor lambda (" + std::to_string(range.solves) +
           " local solves found none): its mass and position ranges cannot give the "
           "reference's ratios of these coefficients";
  const std::string found = "designs of this space match the reference's " + std::string(what) +
                            " scaled by " + interval_text(range.lo, range.hi);
  if (range.hi < want.lo - kAccept * want.lo)
    return wanted + "; the largest lambda a design of this space matches is " +
           lambda_text(range.hi) + " (" + found +
           "): its masses are too light; raise the mass ranges' upper ends" +
           (similar ? " or lower lambda's lower end" : "");
  if (range.lo > want.hi + kAccept * want.hi)
    return wanted + "; the smallest lambda a design of this space matches is " +
           lambda_text(range.lo) + " (" + found + "): its fixed parts and the mass ranges' " +
           "lower ends are too heavy" + (similar ? ", or raise lambda's upper end" : "");
  return "no grid point matches, but " + found +
         ", which meets the job's: the designs lie between the grid's points; a finer "
         "search.position_step or refinement (refine.enabled) finds them";
}

}  // namespace limbmatch
