#include "limbmatch/search/nearest.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "limbmatch/core/format.hpp"
#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/model/validate.hpp"
#include "limbmatch/search/design_problem.hpp"
#include "limbmatch/search/validate.hpp"
#include "limbmatch/sim/validate.hpp"
#include "halton.hpp"
#include "refine_backends.hpp"

namespace limbmatch {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kAcceptedViolation = 1e-9;  // bound, link and budget violation of an accepted design
constexpr double kLogStep = 1e-4;     // central-difference step in ln c: truncation ~1e-8 of
                                      // the sensitivity, round-off ~1e-12 / 1e-4 = 1e-8
constexpr std::size_t kRatios = SwingSensitivity::kRatios;
// a, d, e, f in kCoefficientNames order.
constexpr std::size_t kRatioIndex[kRatios] = {0, 2, 3, 4};

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string budget_key(BudgetKind kind) { return "budget." + to_string(kind); }

// What a budget counts of the fixed parts: all of them for total_mass,
// none for prosthesis_mass (the free masses only).
double fixed_counted(const DesignSpace& space, BudgetKind kind) {
  return kind == BudgetKind::total_mass
             ? moments(space.thigh.fixed).mass + moments(space.shank.fixed).mass
             : 0.0;
}

double free_mass(const DesignSpace& space, const DesignVector& x) {
  double m = 0.0;
  for (std::size_t i = 0; i < space.free_count(); ++i) m += x[2 * i];
  return m;
}

double budget_mass(const DesignSpace& space, BudgetKind kind, const DesignVector& x) {
  return kind == BudgetKind::total_mass ? design_total_mass(space, x) : free_mass(space, x);
}

SwingSystem coefficient_system(const Coefficients& c, double l1, double l2, double gravity) {
  SwingSystem s;
  s.path = DynamicsPath::coefficients;
  s.coefficient_model = SwingModel{c, l1, l2, gravity};
  return s;
}

// Pairs of sample indices at equal times (the regular grid both runs share).
template <class F>
void for_paired_samples(const SimResult& a, const SimResult& b, F&& f) {
  std::size_t i = 0, j = 0;
  while (i < a.samples.size() && j < b.samples.size()) {
    const double ta = a.samples[i].t, tb = b.samples[j].t;
    const double tie = 1e-9 * std::max(1.0, std::abs(tb));
    if (std::abs(ta - tb) <= tie) {
      f(i, j);
      ++i, ++j;
    } else if (ta < tb) {
      ++i;
    } else {
      ++j;
    }
  }
}

// Events paired by index up to the first that differs in kind or surface.
std::size_t paired_events(const SimResult& a, const SimResult& b) {
  std::size_t n = 0;
  while (n < a.events.size() && n < b.events.size() && a.events[n].kind == b.events[n].kind &&
         a.events[n].surface == b.events[n].surface)
    ++n;
  return n;
}

bool run_failed(SimStatus s) {
  return s == SimStatus::step_failure || s == SimStatus::step_budget ||
         s == SimStatus::invalid_initial_state || s == SimStatus::cancelled ||
         s == SimStatus::event_cap;
}

double measure_value(const SwingDeviation& d, double rms_all, const DeviationSpec& spec) {
  const double angle = spec.measure == DeviationMeasure::max_angle
                           ? std::max(d.hip_max, d.knee_max)
                           : rms_all;
  return angle + spec.event_weight * d.event_time;
}

RefineReport solve_report(Solver solver, const SolverOutcome& out, const DesignVector& start,
                          const DesignProblem& p, double objective, double seconds) {
  RefineReport r;
  r.solver = solver;
  r.status = out.status;
  r.message = out.message;
  r.iterations = out.iterations;
  r.evaluations = out.evaluations;
  r.seconds = seconds;
  r.start = start;
  r.x = out.x.size() == p.variable_count ? out.x : start;
  r.objective = objective;
  r.max_violation = max_violation(p, r.x);
  if (r.status == RefineStatus::converged && r.max_violation > kAcceptedViolation)
    r.status = RefineStatus::infeasible;
  return r;
}

// x moved inside its bounds and, masses first, under the budget: each
// mass's part above its lower end scaled by one common factor.
DesignVector within_budget(const DesignProblem& p, DesignVector x, double free_cap) {
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], p.lower[i], p.upper[i]);
  double lo = 0.0, sum = 0.0;
  for (const ProblemMass& pm : p.masses) lo += p.lower[pm.mass_var], sum += x[pm.mass_var];
  if (sum > free_cap && sum > lo) {
    const double t = std::max(0.0, (free_cap - lo) / (sum - lo)) * (1.0 - 1e-12);
    for (const ProblemMass& pm : p.masses)
      x[pm.mass_var] = p.lower[pm.mass_var] + t * (x[pm.mass_var] - p.lower[pm.mass_var]);
  }
  return x;
}

// The simulated deviation of design vectors on the coefficient path, one
// workspace reused.
struct Evaluator {
  const DesignSpace& space;
  const std::vector<Scenario>& scenarios;
  const std::vector<SimResult>& reference;
  DeviationSpec spec;
  const Cancellation* cancel = nullptr;
  SimWorkspace workspace;
  std::vector<SimResult> runs;
  int evaluations = 0;
  int swings = 0;

  SwingDeviation operator()(const DesignVector& x) {
    ++evaluations;
    SwingDeviation none;
    none.value = kNoSwing;
    const Limb limb = realize(space, x);
    if (!validate_numbers(limb).empty()) return none;  // e.g. a massless shank
    const SwingModel model = swing_model(limb);
    runs.resize(scenarios.size());
    for (std::size_t s = 0; s < scenarios.size(); ++s) {
      const SwingSystem system =
          coefficient_system(model.coeffs, model.l1, model.l2, scenarios[s].gravity);
      simulate(system, scenarios[s], workspace, runs[s], cancel);
      ++swings;
    }
    return swing_deviation(runs, reference, spec);
  }
};

std::vector<DesignVector> halton_starts(const DesignProblem& p, int count, unsigned offset) {
  std::vector<DesignVector> out;
  const std::size_t n = 2 * p.free_count;
  for (int k = 0; k < count; ++k) {
    DesignVector x(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = halton(static_cast<unsigned>(k) + offset, halton_base(i));
      x[i] = p.lower[i] + u * (p.upper[i] - p.lower[i]);
    }
    out.push_back(std::move(x));
  }
  return out;
}

std::array<double, kRatios> log_ratios(const Coefficients& c, const Coefficients& target) {
  const CoefficientArray v = to_array(c), t = to_array(target);
  std::array<double, kRatios> rho{};
  for (std::size_t i = 0; i < kRatios; ++i)
    rho[i] = std::log(std::max(v[kRatioIndex[i]] / t[kRatioIndex[i]], 1e-300));
  return rho;
}

}  // namespace

std::string to_string(BudgetKind kind) {
  return kind == BudgetKind::total_mass ? "total_mass" : "prosthesis_mass";
}

std::string to_string(DeviationMeasure measure) {
  return measure == DeviationMeasure::max_angle ? "max_angle" : "rms_angle";
}

std::vector<double> budget_sweep(double lo, double hi, std::size_t n) {
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(n == 1 ? lo : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1));
  return out;
}

std::vector<InputProblem> validate(const NearestSpec& spec) {
  std::vector<InputProblem> out;
  const std::string key = spec.sweep ? "budgets" : budget_key(spec.kind);
  if (spec.budgets.empty()) out.push_back({key, "must hold at least one budget"});
  for (std::size_t i = 0; i < spec.budgets.size(); ++i) {
    const double b = spec.budgets[i];
    if (!(std::isfinite(b) && b > 0.0)) {
      out.push_back({key, "must be a finite mass > 0 kg; got " + format_number(b)});
      break;
    }
    if (i > 0 && !(b >= spec.budgets[i - 1])) {
      out.push_back({key, "must ascend: [lo, hi, n] with lo <= hi"});
      break;
    }
  }
  const double w = spec.deviation.event_weight;
  if (!(std::isfinite(w) && w >= 0.0))
    out.push_back({"deviation.event_weight",
                   "must be a finite weight >= 0 rad/s; got " + format_number(w)});
  return out;
}

std::vector<InputProblem> validate_budgets(const NearestSpec& spec, const DesignSpace& space) {
  std::vector<InputProblem> out;
  if (spec.budgets.empty()) return out;
  double lightest = fixed_counted(space, spec.kind);
  for (const DesignLink* link : {&space.thigh, &space.shank})
    for (const FreeMass& fm : link->free) lightest += fm.mass.lo;
  const double b = spec.budgets.front();
  if (b < lightest * (1.0 - kAcceptedViolation))
    out.push_back({spec.sweep ? "budgets" : budget_key(spec.kind),
                   "budget " + format_number(b) + " kg is below the space's lightest design (" +
                       format_number(lightest) + " kg of " + to_string(spec.kind) +
                       ": its fixed parts and every free mass at its lower end)"});
  return out;
}

SwingDeviation swing_deviation(const std::vector<SimResult>& runs,
                               const std::vector<SimResult>& reference,
                               const DeviationSpec& spec) {
  SwingDeviation d;
  d.same_events = true;
  double hip2 = 0.0, knee2 = 0.0;
  std::size_t total = 0;
  bool failed = false;
  for (std::size_t s = 0; s < runs.size() && s < reference.size(); ++s) {
    const SimResult &a = runs[s], &b = reference[s];
    ScenarioDeviation c;
    c.status = a.status;
    const std::size_t events = paired_events(a, b);
    c.same_events = a.status == b.status && events == a.events.size() &&
                    events == b.events.size();
    for (std::size_t e = 0; e < events; ++e)
      c.event_time = std::max(c.event_time, std::abs(a.events[e].t - b.events[e].t));
    double h2 = 0.0, k2 = 0.0;
    for_paired_samples(a, b, [&](std::size_t i, std::size_t j) {
      const Sample &x = a.samples[i], &y = b.samples[j];
      const double dh = x.state.theta1 - y.state.theta1;
      const double dk = x.state.knee() - y.state.knee();
      c.hip_max = std::max(c.hip_max, std::abs(dh));
      c.knee_max = std::max(c.knee_max, std::abs(dk));
      h2 += dh * dh;
      k2 += dk * dk;
      c.hip_force = std::max(c.hip_force, (x.forces.hip - y.forces.hip).norm());
      c.knee_force = std::max(c.knee_force, (x.forces.knee - y.forces.knee).norm());
      ++c.samples;
    });
    if (c.samples > 0) {
      c.hip_rms = std::sqrt(h2 / static_cast<double>(c.samples));
      c.knee_rms = std::sqrt(k2 / static_cast<double>(c.samples));
    }
    failed = failed || c.samples == 0 || run_failed(a.status);
    hip2 += h2;
    knee2 += k2;
    total += c.samples;
    d.same_events = d.same_events && c.same_events;
    d.hip_max = std::max(d.hip_max, c.hip_max);
    d.knee_max = std::max(d.knee_max, c.knee_max);
    d.event_time = std::max(d.event_time, c.event_time);
    d.hip_force = std::max(d.hip_force, c.hip_force);
    d.knee_force = std::max(d.knee_force, c.knee_force);
    d.scenarios.push_back(c);
  }
  if (total > 0) {
    d.hip_rms = std::sqrt(hip2 / static_cast<double>(total));
    d.knee_rms = std::sqrt(knee2 / static_cast<double>(total));
  }
  const double rms_all = total > 0 ? std::sqrt((hip2 + knee2) / (2.0 * static_cast<double>(total)))
                                   : 0.0;
  d.value = failed || runs.size() != reference.size() ? kNoSwing
                                                      : measure_value(d, rms_all, spec);
  return d;
}

SwingSensitivity swing_sensitivity(const Limb& reference, const std::vector<Scenario>& scenarios,
                                   const DeviationSpec& spec) {
  SwingSensitivity out;
  const SwingModel model = swing_model(reference);
  SimWorkspace ws;
  SimResult base, plus, minus;
  for (const Scenario& sc : scenarios) {
    simulate(coefficient_system(model.coeffs, model.l1, model.l2, sc.gravity), sc, ws, base);
    ++out.swings;
    const std::size_t first_sample = out.hip.size(), first_event = out.events.size();
    for_paired_samples(base, base, [&](std::size_t, std::size_t) {
      out.hip.push_back({});
      out.knee.push_back({});
    });
    out.events.resize(first_event + base.events.size());
    for (std::size_t r = 0; r < kRatios; ++r) {
      const auto perturbed = [&](double step, SimResult& result) {
        CoefficientArray c = to_array(model.coeffs);
        c[kRatioIndex[r]] *= std::exp(step);
        if (kRatioIndex[r] == 2) c[1] *= std::exp(step);  // b = d l1 moves with d
        simulate(coefficient_system(from_array(c), model.l1, model.l2, sc.gravity), sc, ws,
                 result);
        ++out.swings;
      };
      perturbed(kLogStep, plus);
      perturbed(-kLogStep, minus);
      // The regular grid: the k-th paired sample of each run is at the same time.
      std::vector<const Sample*> p, m;
      for_paired_samples(plus, base, [&](std::size_t i, std::size_t) { p.push_back(&plus.samples[i]); });
      for_paired_samples(minus, base, [&](std::size_t i, std::size_t) { m.push_back(&minus.samples[i]); });
      const std::size_t n = std::min({p.size(), m.size(), out.hip.size() - first_sample});
      for (std::size_t k = 0; k < n; ++k) {
        out.hip[first_sample + k][r] =
            (p[k]->state.theta1 - m[k]->state.theta1) / (2.0 * kLogStep);
        out.knee[first_sample + k][r] =
            (p[k]->state.knee() - m[k]->state.knee()) / (2.0 * kLogStep);
      }
      const std::size_t ne = std::min({paired_events(plus, base), paired_events(minus, base)});
      for (std::size_t e = 0; e < ne; ++e)
        out.events[first_event + e][r] = (plus.events[e].t - minus.events[e].t) / (2.0 * kLogStep);
    }
  }
  const double n = static_cast<double>(std::max<std::size_t>(out.hip.size(), 1));
  const double w2 = spec.event_weight * spec.event_weight;
  for (std::size_t i = 0; i < kRatios; ++i)
    for (std::size_t j = 0; j < kRatios; ++j) {
      double s = 0.0;
      for (std::size_t k = 0; k < out.hip.size(); ++k)
        s += out.hip[k][i] * out.hip[k][j] + out.knee[k][i] * out.knee[k][j];
      double e = 0.0;
      for (const auto& ev : out.events) e += ev[i] * ev[j];
      out.weights[i * kRatios + j] = s / (2.0 * n) + w2 * e;
    }
  return out;
}

double surrogate_deviation(const SwingSensitivity& s, const std::array<double, 4>& rho,
                           const DeviationSpec& spec) {
  const auto dot = [&](const std::array<double, 4>& v) {
    double x = 0.0;
    for (std::size_t i = 0; i < kRatios; ++i) x += v[i] * rho[i];
    return x;
  };
  double mx = 0.0, sum2 = 0.0, ev = 0.0;
  for (std::size_t k = 0; k < s.hip.size(); ++k) {
    const double h = dot(s.hip[k]), q = dot(s.knee[k]);
    mx = std::max({mx, std::abs(h), std::abs(q)});
    sum2 += h * h + q * q;
  }
  for (const auto& e : s.events) ev = std::max(ev, std::abs(dot(e)));
  const double n = static_cast<double>(std::max<std::size_t>(s.hip.size(), 1));
  const double angle =
      spec.measure == DeviationMeasure::max_angle ? mx : std::sqrt(sum2 / (2.0 * n));
  return angle + spec.event_weight * ev;
}

SwingDeviation design_deviation(const DesignSpace& space, const DesignVector& x,
                                const std::vector<Scenario>& scenarios,
                                const std::vector<SimResult>& reference_runs,
                                const DeviationSpec& spec, DynamicsPath path) {
  const Limb limb = realize(space, x);
  std::vector<SimResult> runs;
  SimWorkspace ws;
  for (const Scenario& sc : scenarios) {
    runs.emplace_back();
    simulate(swing_system(limb, sc.gravity, path), sc, ws, runs.back());
  }
  return swing_deviation(runs, reference_runs, spec);
}

NearestResult solve_nearest(const DesignSpace& space, const Limb& reference, const Range& lambda,
                            const NearestSpec& spec, const std::vector<Scenario>& scenarios,
                            const NearestOptions& options, const std::vector<DesignVector>& starts,
                            const ProgressCallback* progress, const Cancellation* cancel) {
  const auto t_all = Clock::now();
  std::vector<InputProblem> problems;
  append_problems(problems, "design", validate(space));
  append_problems(problems, "reference", validate_numbers(reference));
  append_problems(problems, "match", validate(spec));
  if (problems.empty()) append_problems(problems, "match", validate_budgets(spec, space));
  if (scenarios.empty()) problems.push_back({"verify.scenarios", "must hold at least one scenario"});
  for (std::size_t i = 0; i < scenarios.size(); ++i)
    append_problems(problems, index_path("verify.scenarios", i), validate(scenarios[i]));
  throw_if_any("nearest", problems);

  NearestResult result;
  const Coefficients target = coefficients(reference);
  const SwingModel ref_model = swing_model(reference);
  std::vector<SimResult> ref_runs(scenarios.size());
  {
    SimWorkspace ws;
    for (std::size_t s = 0; s < scenarios.size(); ++s)
      simulate(coefficient_system(ref_model.coeffs, ref_model.l1, ref_model.l2,
                                  scenarios[s].gravity),
               scenarios[s], ws, ref_runs[s]);
    result.swings += static_cast<int>(scenarios.size());
  }
  result.sensitivity = swing_sensitivity(reference, scenarios, spec.deviation);
  result.swings += result.sensitivity.swings;

  // The lightest similar design: min total mass (the budget's mass differs
  // from it by a constant) subject to a, d, e, f = lambda x the reference's.
  RefineOptions ropts;
  ropts.max_iterations = 500;
  const MatchSpec similar{MatchLevel::similar, lambda};
  const DesignProblem base = make_design_problem(space, target, {MatchLevel::kinematic, {1, 1}}, {});
  {
    std::vector<DesignVector> similar_starts = starts;
    for (DesignVector& x : halton_starts(base, 16, 1)) similar_starts.push_back(std::move(x));
    for (const DesignVector& x0 : similar_starts) {
      if (cancelled(cancel)) break;
      const RefineReport r = refine(space, target, similar, Objective{ObjectiveKind::min_mass, {}},
                                    x0, Solver::nlopt_slsqp, ropts, cancel);
      if (r.status != RefineStatus::converged) continue;
      if (!result.similar_found || r.objective < result.similar_solve.objective - 1e-12) {
        result.similar_found = true;
        result.similar_solve = r;
      }
    }
    if (result.similar_found) {
      result.similar_x = snapped_to_bounds(space, result.similar_solve.x, kReportSnapTolerance);
      result.similar_lambda = result.similar_solve.lambda;
      result.similar_budget = budget_mass(space, spec.kind, result.similar_x);
    }
  }

  // The budget problems: no equalities; bounds, link constraints and the
  // budget row (sum of the free masses <= the budget less the fixed parts).
  DesignProblem p = base;
  p.surrogate_rows = p.equalities;
  p.equalities.clear();
  p.surrogate_weights.assign(result.sensitivity.weights.begin(), result.sensitivity.weights.end());
  LinkInequality budget_row;
  for (const ProblemMass& pm : p.masses) budget_row.vars.push_back(pm.mass_var);
  budget_row.lo = -kInfinity;
  budget_row.name = "mass budget";
  p.inequalities.push_back(budget_row);
  const double fixed = fixed_counted(space, spec.kind);

  Evaluator evaluate{space, scenarios, ref_runs, spec.deviation, cancel, {}, {}, 0, 0};
  const auto fill = [&](NearestDesign& d, const DesignVector& x, const SwingDeviation& dev) {
    d.found = true;
    d.x = x;
    d.total_mass = design_total_mass(space, x);
    d.prosthesis_mass = design_prosthesis_mass(space, x);
    d.free_mass = free_mass(space, x);
    const Coefficients c = coefficients(realize(space, x));
    d.rho = log_ratios(c, target);
    d.surrogate = surrogate_deviation(result.sensitivity, d.rho, spec.deviation);
    d.deviation = dev;
    if (!d.similar) d.lambda = similarity_factor(c, target);
  };

  std::optional<std::size_t> previous;  // index into result.front
  for (std::size_t b = 0; b < spec.budgets.size() && !result.cancelled; ++b) {
    const auto t0 = Clock::now();
    const int evals0 = evaluate.evaluations, swings0 = evaluate.swings;
    NearestDesign d;
    d.budget = spec.budgets[b];
    const double cap = d.budget - fixed;  // for the free masses [kg]
    p.inequalities.back().hi = cap;
    p.inequalities.back().length = std::max(1.0, d.budget);

    if (result.similar_found && result.similar_budget <= d.budget) {
      // Deviation zero is reachable: the lightest similar design is the answer.
      d.similar = true;
      d.lambda = result.similar_lambda;
      d.surrogate_solve = result.similar_solve;
      fill(d, result.similar_x, evaluate(result.similar_x));
    } else {
      // Stage 1: the surrogate from many starts, each moved under the budget.
      std::vector<DesignVector> s1 = starts;
      if (result.similar_found) s1.push_back(result.similar_x);
      for (DesignVector& x : halton_starts(p, options.surrogate_starts, 101))
        s1.push_back(std::move(x));
      if (previous) s1.push_back(result.front[*previous].x);
      struct Candidate {
        double q;
        RefineReport report;
      };
      std::vector<Candidate> candidates;
      for (const DesignVector& raw : s1) {
        if (cancelled(cancel)) break;
        const DesignVector x0 = within_budget(p, raw, cap);
        const auto ts = Clock::now();
        const SolverOutcome out = solve_nlopt(p, x0, Solver::nlopt_slsqp, ropts, cancel);
        ++d.surrogate_solves;
        RefineReport r = solve_report(Solver::nlopt_slsqp, out, x0, p, 0.0, seconds_since(ts));
        r.objective = problem_objective(p, r.x.data());
        if (r.status == RefineStatus::cancelled) result.cancelled = true;
        if (r.max_violation > kAcceptedViolation || !std::isfinite(r.objective)) continue;
        candidates.push_back({r.objective, std::move(r)});
      }
      std::stable_sort(candidates.begin(), candidates.end(),
                       [](const Candidate& x, const Candidate& y) { return x.q < y.q; });
      std::vector<DesignVector> s2;
      for (const Candidate& c : candidates) {
        if (s2.size() >= options.truth_starts) break;
        if (std::none_of(s2.begin(), s2.end(),
                         [&](const DesignVector& x) { return same_design(x, c.report.x, 1e-6); }))
          s2.push_back(c.report.x);
      }
      if (!candidates.empty()) d.surrogate_solve = candidates.front().report;

      // Stage 2: the simulated deviation, derivative-free. The previous
      // budget's answer fits this larger budget too: as a start and as a
      // candidate it keeps the front monotone.
      DesignProblem truth = p;
      truth.surrogate_rows.clear();
      truth.initial_step = options.truth_step;
      truth.black_box = [&](const double* x) {
        return evaluate(DesignVector(x, x + 2 * p.free_count)).value;
      };
      RefineOptions topts;
      topts.max_evaluations_derivative_free = options.truth_evaluations;
      topts.objective_tolerance = options.truth_tolerance;
      if (previous) s2.push_back(result.front[*previous].x);
      double best = kInfinity;
      DesignVector best_x;
      SwingDeviation best_dev;
      // Candidates are judged as reported: snapped onto the bounds they pass
      // by round-off (an absolute position 1e-16 m past its link's end).
      const auto consider = [&](const DesignVector& raw) {
        const DesignVector x = snapped_to_bounds(space, raw, kReportSnapTolerance);
        if (max_violation(p, x) > kAcceptedViolation) return false;
        const SwingDeviation dev = evaluate(x);
        if (!(dev.value < best)) return false;
        best = dev.value;
        best_x = x;
        best_dev = dev;
        return true;
      };
      if (previous) consider(result.front[*previous].x);
      for (const DesignVector& x0 : s2) {
        if (cancelled(cancel)) {
          result.cancelled = true;
          break;
        }
        const auto ts = Clock::now();
        const SolverOutcome out = solve_nlopt(truth, x0, Solver::nlopt_cobyla, topts, cancel);
        ++d.truth_solves;
        RefineReport r = solve_report(Solver::nlopt_cobyla, out, x0, truth, 0.0, seconds_since(ts));
        if (r.status == RefineStatus::cancelled) result.cancelled = true;
        // COBYLA may end a hair outside a constraint: moved back inside, then judged.
        r.x = within_budget(p, r.x, cap);
        r.max_violation = max_violation(p, r.x);
        if (r.status == RefineStatus::infeasible && r.max_violation <= kAcceptedViolation) {
          r.status = RefineStatus::converged;
          r.message += " (ended past a bound by round-off; moved inside)";
        }
        if (consider(r.x)) {
          r.x = best_x;  // as snapped
          r.max_violation = max_violation(p, r.x);
          r.objective = best;
          d.truth_solve = r;
        }
      }
      if (!best_x.empty()) fill(d, best_x, best_dev);
    }
    d.evaluations = evaluate.evaluations - evals0;
    d.swings = evaluate.swings - swings0;
    d.seconds = seconds_since(t0);
    result.front.push_back(std::move(d));
    if (result.front.back().found) previous = result.front.size() - 1;
    if (progress && *progress)
      (*progress)(static_cast<double>(b + 1) / static_cast<double>(spec.budgets.size()));
  }
  result.evaluations = evaluate.evaluations;
  result.swings += evaluate.swings;
  result.seconds = seconds_since(t_all);
  return result;
}

}  // namespace limbmatch
