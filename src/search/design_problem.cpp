#include "limbmatch/search/design_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "limbmatch/core/format.hpp"

namespace limbmatch {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Coefficient indices (kCoefficientNames order a, b, d, e, f, h, k, s).
constexpr std::size_t kA = 0, kB = 1, kD = 2, kE = 3, kF = 4, kH = 5, kK = 6, kS = 7;

// Weights (w0, w1, w2) of a thigh or shank free mass in a coefficient, and
// the fixed parts' constant (docs/model.md "Link moments and the
// coefficients").
CoefficientEquality make_equality(std::size_t c, const LinkMoments& fixed1,
                                  const LinkMoments& fixed2, double l1, double target) {
  CoefficientEquality eq;
  eq.coefficient = c;
  eq.target = target;
  eq.scale = target != 0.0 ? std::abs(target) : 1.0;
  auto& w1 = eq.weights[0];
  auto& w2 = eq.weights[1];
  switch (c) {
    case kA: w2[2] = 1.0; eq.constant = fixed2.second; break;
    case kD: w2[1] = 1.0; eq.constant = fixed2.first; break;
    case kE:
      w1[1] = 1.0;
      w2[0] = l1;
      eq.constant = fixed1.first + fixed2.mass * l1;
      break;
    case kF:
      w1[2] = 1.0;
      w2[0] = l1 * l1;
      eq.constant = fixed1.second + fixed2.mass * l1 * l1;
      break;
    case kK:
      w1[0] = w2[0] = 1.0;
      eq.constant = fixed1.mass + fixed2.mass;
      break;
    case kS: w2[0] = 1.0; eq.constant = fixed2.mass; break;
    default: break;  // b and h are implied by the lengths
  }
  return eq;
}

void add_link(DesignProblem& p, const DesignLink& link, bool shank, const std::string& link_name) {
  std::vector<std::size_t> chain;  // position variables summed into the current absolute position
  double chain_lo = 0.0, chain_hi = 0.0;
  for (const FreeMass& fm : link.free) {
    const std::size_t mv = p.lower.size(), pv = mv + 1;
    p.lower.insert(p.lower.end(), {fm.mass.lo, fm.position.lo});
    p.upper.insert(p.upper.end(), {fm.mass.hi, fm.position.hi});
    p.variable_names.push_back(fm.name + ".mass");
    p.variable_names.push_back(fm.name + (fm.anchor == PositionAnchor::previous ? ".offset"
                                                                                 : ".position"));
    p.objective_widths.push_back(fm.mass.width() > 0 ? fm.mass.width() : 1.0);
    p.objective_widths.push_back(fm.position.width() > 0 ? fm.position.width() : 1.0);
    if (fm.anchor == PositionAnchor::joint) {
      chain.clear();
      chain_lo = chain_hi = 0.0;
    }
    chain.push_back(pv);
    chain_lo += fm.position.lo;
    chain_hi += fm.position.hi;
    p.masses.push_back({mv, chain, shank});
    // The mass must lie on its link; add the constraint only where the
    // variables' bounds do not already imply it.
    if (chain_lo < 0.0 || chain_hi > link.length) {
      LinkInequality g;
      g.vars = chain;
      g.lo = chain_lo < 0.0 ? 0.0 : -kInf;
      g.hi = chain_hi > link.length ? link.length : kInf;
      g.length = link.length > 0 ? link.length : 1.0;
      g.name = fm.name + " on the " + link_name;
      p.inequalities.push_back(std::move(g));
    }
  }
}

// Value of equality's polynomial part for one mass and its derivatives.
struct MassTerm {
  double m, r;
};

MassTerm mass_term(const ProblemMass& pm, const double* x) {
  double r = 0.0;
  for (std::size_t v : pm.position_vars) r += x[v];
  return {x[pm.mass_var], r};
}

// v(x) of one coefficient row (unscaled, without the target).
double row_value(const DesignProblem& p, const CoefficientEquality& eq, const double* x) {
  double v = eq.constant;
  for (const ProblemMass& pm : p.masses) {
    const auto [m, r] = mass_term(pm, x);
    const double* w = eq.weights[pm.on_shank ? 1 : 0];
    v += m * (w[0] + r * (w[1] + r * w[2]));
  }
  return v;
}

// Adds scale x dv/dx of one coefficient row to grad (the surrogate's; the
// equality Jacobian keeps its own division by the row's scale, bit for bit).
void add_row_gradient(const DesignProblem& p, const CoefficientEquality& eq, const double* x,
                      double scale, double* grad) {
  for (const ProblemMass& pm : p.masses) {
    const auto [m, r] = mass_term(pm, x);
    const double* w = eq.weights[pm.on_shank ? 1 : 0];
    grad[pm.mass_var] += scale * (w[0] + r * (w[1] + r * w[2]));
    const double dr = scale * m * (w[1] + 2.0 * w[2] * r);  // d/dr of m (w1 r + w2 r^2)
    for (std::size_t v : pm.position_vars) grad[v] += dr;
  }
}

constexpr double kLogFloor = 1e-12;  // smallest v / target the surrogate's logarithm takes

double link_mass(const DesignProblem& p, const double* x, bool shank) {
  double m = p.fixed_mass[shank ? 1 : 0];
  for (const ProblemMass& pm : p.masses)
    if (pm.on_shank == shank) m += x[pm.mass_var];
  return m;
}

}  // namespace

std::string length_mismatch(const DesignSpace& space, const Coefficients& target,
                            MatchLevel level) {
  (void)level;  // every level fixes b / d = l1 and h
  const double l1 = space.thigh.length, l2 = space.shank.length;
  const auto differs = [](double x, double y) {
    return std::abs(x - y) > 1e-9 * std::max(std::abs(x), std::abs(y));
  };
  if (target.d != 0.0 && differs(l1, target.b / target.d))
    return "thigh length " + format_number(l1) + " m differs from the reference's " +
           format_number(target.b / target.d) +
           " m (b = d l1 forces equal thigh lengths): no design can match";
  if (differs(l1 + l2, target.h))
    return "leg length " + format_number(l1 + l2) + " m differs from the reference's h = " +
           format_number(target.h) + " m: no design can match";
  return {};
}

DesignProblem make_design_problem(const DesignSpace& space, const Coefficients& target,
                                  const MatchSpec& match, const Objective& objective) {
  DesignProblem p;
  p.free_count = space.free_count();
  p.objective = objective;
  add_link(p, space.thigh, false, "thigh");
  add_link(p, space.shank, true, "shank");
  p.has_lambda = match.level == MatchLevel::similar;
  if (p.has_lambda) {
    p.lower.push_back(match.lambda.lo);
    p.upper.push_back(match.lambda.hi);
    p.variable_names.push_back("lambda");
  }
  p.variable_count = p.lower.size();

  const LinkMoments f1 = moments(space.thigh.fixed), f2 = moments(space.shank.fixed);
  p.fixed_mass[0] = f1.mass;
  p.fixed_mass[1] = f2.mass;
  const double l1 = space.thigh.length;
  const auto t = to_array(target);
  std::vector<std::size_t> matched{kA, kD, kE, kF};
  if (match.level == MatchLevel::full) matched.insert(matched.end(), {kK, kS});
  for (std::size_t c : matched) {
    CoefficientEquality eq = make_equality(c, f1, f2, l1, t[c]);
    eq.proportional = p.has_lambda;
    p.equalities.push_back(eq);
  }
  (void)kB;
  (void)kH;
  return p;
}

std::vector<double> surrogate_residuals(const DesignProblem& p, const double* x) {
  std::vector<double> rho(p.surrogate_rows.size());
  for (std::size_t j = 0; j < rho.size(); ++j) {
    const CoefficientEquality& eq = p.surrogate_rows[j];
    rho[j] = std::log(std::max(row_value(p, eq, x) / eq.target, kLogFloor));
  }
  return rho;
}

double problem_objective(const DesignProblem& p, const double* x) {
  if (p.black_box) return p.black_box(x);
  if (!p.surrogate_rows.empty()) {
    const std::vector<double> rho = surrogate_residuals(p, x);
    const std::size_t n = rho.size();
    double q = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) q += rho[i] * p.surrogate_weights[i * n + j] * rho[j];
    return q;
  }
  if (p.lambda_objective != 0.0) return p.lambda_objective * x[p.variable_count - 1];
  switch (p.objective.kind) {
    case ObjectiveKind::min_mass:
    case ObjectiveKind::max_mass: {
      const double m = link_mass(p, x, false) + link_mass(p, x, true);
      return p.objective.kind == ObjectiveKind::min_mass ? m : -m;
    }
    case ObjectiveKind::min_ratio:
    case ObjectiveKind::max_ratio: {
      const double r = link_mass(p, x, false) / link_mass(p, x, true);
      return p.objective.kind == ObjectiveKind::min_ratio ? r : -r;
    }
    case ObjectiveKind::closest: {
      double d2 = 0.0;
      for (std::size_t i = 0; i < 2 * p.free_count; ++i) {
        const double d = (x[i] - p.objective.target[i]) / p.objective_widths[i];
        d2 += d * d;
      }
      return d2;
    }
  }
  return 0.0;
}

void problem_objective_gradient(const DesignProblem& p, const double* x, double* grad) {
  std::fill(grad, grad + p.variable_count, 0.0);
  if (!p.surrogate_rows.empty()) {
    // d(rho^T W rho)/dx = sum_i 2 (W rho)_i / v_i dv_i/dx (W symmetric).
    const std::vector<double> rho = surrogate_residuals(p, x);
    const std::size_t n = rho.size();
    for (std::size_t i = 0; i < n; ++i) {
      const CoefficientEquality& eq = p.surrogate_rows[i];
      const double v = row_value(p, eq, x);
      if (!(v / eq.target > kLogFloor)) continue;  // the clamped logarithm is flat
      double wr = 0.0;
      for (std::size_t j = 0; j < n; ++j) wr += p.surrogate_weights[i * n + j] * rho[j];
      add_row_gradient(p, eq, x, 2.0 * wr / v, grad);
    }
    return;
  }
  if (p.lambda_objective != 0.0) {
    grad[p.variable_count - 1] = p.lambda_objective;
    return;
  }
  switch (p.objective.kind) {
    case ObjectiveKind::min_mass:
    case ObjectiveKind::max_mass: {
      const double sign = p.objective.kind == ObjectiveKind::min_mass ? 1.0 : -1.0;
      for (const ProblemMass& pm : p.masses) grad[pm.mass_var] = sign;
      return;
    }
    case ObjectiveKind::min_ratio:
    case ObjectiveKind::max_ratio: {
      const double sign = p.objective.kind == ObjectiveKind::min_ratio ? 1.0 : -1.0;
      const double M1 = link_mass(p, x, false), M2 = link_mass(p, x, true);
      for (const ProblemMass& pm : p.masses)
        grad[pm.mass_var] = sign * (pm.on_shank ? -M1 / (M2 * M2) : 1.0 / M2);
      return;
    }
    case ObjectiveKind::closest:
      for (std::size_t i = 0; i < 2 * p.free_count; ++i) {
        const double w = p.objective_widths[i];
        grad[i] = 2.0 * (x[i] - p.objective.target[i]) / (w * w);
      }
      return;
  }
}

void problem_equalities(const DesignProblem& p, const double* x, double* c) {
  const double mu = p.has_lambda ? x[p.variable_count - 1] : 1.0;
  for (std::size_t row = 0; row < p.equalities.size(); ++row) {
    const CoefficientEquality& eq = p.equalities[row];
    const double v = row_value(p, eq, x);
    c[row] = (v - (eq.proportional ? mu : 1.0) * eq.target) / eq.scale;
  }
}

void problem_constraints(const DesignProblem& p, const double* x, double* c) {
  problem_equalities(p, x, c);
  std::size_t row = p.equalities.size();
  for (const LinkInequality& g : p.inequalities) {
    double s = 0.0;
    for (std::size_t v : g.vars) s += x[v];
    c[row++] = s / g.length;
  }
}

void problem_equality_jacobian(const DesignProblem& p, const double* x, double* jac) {
  const std::size_t n = p.variable_count;
  std::fill(jac, jac + p.equalities.size() * n, 0.0);
  for (std::size_t row = 0; row < p.equalities.size(); ++row) {
    const CoefficientEquality& eq = p.equalities[row];
    double* J = jac + row * n;
    for (const ProblemMass& pm : p.masses) {
      const auto [m, r] = mass_term(pm, x);
      const double* w = eq.weights[pm.on_shank ? 1 : 0];
      J[pm.mass_var] += (w[0] + r * (w[1] + r * w[2])) / eq.scale;
      const double dr = m * (w[1] + 2.0 * w[2] * r) / eq.scale;  // d/dr of m (w1 r + w2 r^2)
      for (std::size_t v : pm.position_vars) J[v] += dr;
    }
    if (eq.proportional) J[n - 1] = -eq.target / eq.scale;
  }
}

void problem_jacobian(const DesignProblem& p, const double* x, double* jac) {
  const std::size_t n = p.variable_count;
  problem_equality_jacobian(p, x, jac);
  std::size_t row = p.equalities.size();
  std::fill(jac + row * n, jac + p.constraint_count() * n, 0.0);
  for (const LinkInequality& g : p.inequalities) {
    for (std::size_t v : g.vars) jac[row * n + v] += 1.0 / g.length;
    ++row;
  }
}

void problem_lagrangian_hessian(const DesignProblem& p, const double* x, double sigma,
                                const double* mult, double* hess) {
  const std::size_t n = p.variable_count;
  std::fill(hess, hess + n * n, 0.0);
  const auto add = [&](std::size_t i, std::size_t j, double v) {
    hess[i * n + j] += v;
    if (i != j) hess[j * n + i] += v;
  };
  // Objective: only the mass ratios and the distance are curved.
  if (sigma != 0.0 && p.lambda_objective == 0.0) {  // +-lambda is linear
    switch (p.objective.kind) {
      case ObjectiveKind::min_mass:
      case ObjectiveKind::max_mass: break;
      case ObjectiveKind::min_ratio:
      case ObjectiveKind::max_ratio: {
        // R = M1 / M2: d2R/dM1dM2 = -1/M2^2, d2R/dM2^2 = 2 M1/M2^3, d2R/dM1^2 = 0.
        const double s = sigma * (p.objective.kind == ObjectiveKind::min_ratio ? 1.0 : -1.0);
        const double M1 = link_mass(p, x, false), M2 = link_mass(p, x, true);
        for (const ProblemMass& a : p.masses) {
          if (!a.on_shank) continue;
          for (const ProblemMass& b : p.masses) {
            if (b.on_shank) {
              if (b.mass_var <= a.mass_var) add(a.mass_var, b.mass_var, s * 2.0 * M1 / (M2 * M2 * M2));
            } else {
              add(a.mass_var, b.mass_var, -s / (M2 * M2));
            }
          }
        }
        break;
      }
      case ObjectiveKind::closest:
        for (std::size_t i = 0; i < 2 * p.free_count; ++i) {
          const double w = p.objective_widths[i];
          hess[i * n + i] += sigma * 2.0 / (w * w);
        }
        break;
    }
  }
  // Equalities: m (w0 + w1 r + w2 r^2) has d2/dm dr = w1 + 2 w2 r and
  // d2/dr2 = 2 w2 m, with r a sum of position variables; lambda enters linearly.
  for (std::size_t row = 0; row < p.equalities.size(); ++row) {
    const CoefficientEquality& eq = p.equalities[row];
    const double y = mult[row] / eq.scale;
    if (y == 0.0) continue;
    for (const ProblemMass& pm : p.masses) {
      const auto [m, r] = mass_term(pm, x);
      const double* w = eq.weights[pm.on_shank ? 1 : 0];
      const double dmdr = y * (w[1] + 2.0 * w[2] * r), drdr = y * 2.0 * w[2] * m;
      for (std::size_t i : pm.position_vars) {
        add(pm.mass_var, i, dmdr);
        for (std::size_t j : pm.position_vars)
          if (j <= i) add(i, j, drdr);
      }
    }
  }
  // Link inequalities are linear: no curvature.
}

DesignVector design_part(const DesignProblem& p, const std::vector<double>& x) {
  return DesignVector(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(2 * p.free_count));
}

double max_violation(const DesignProblem& p, const std::vector<double>& x) {
  double worst = 0.0;
  for (std::size_t i = 0; i < p.variable_count; ++i)
    worst = std::max({worst, p.lower[i] - x[i], x[i] - p.upper[i]});
  for (const LinkInequality& g : p.inequalities) {
    double s = 0.0;
    for (std::size_t v : g.vars) s += x[v];
    worst = std::max({worst, g.lo - s, s - g.hi});
  }
  return worst;
}

}  // namespace limbmatch
