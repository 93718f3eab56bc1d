// The `nearest` match level (search/nearest.hpp): exact similar designs above
// the similar minimum, a monotone front, sensitivities against the
// variational equations, stage 2 against random designs, the reported
// deviations against two `limbmatch simulate` runs, and its job format.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "limbmatch/app/run.hpp"
#include "limbmatch/io/job.hpp"
#include "limbmatch/search/design_problem.hpp"
#include "limbmatch/search/nearest.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

using test::run_cli;
using test::source_path;

constexpr const char* kShipped = "problems/sys_h_nearest_socket.json";

Job shipped_job() { return load_job(source_path(kShipped)); }

NearestSpec one_budget(double kg, BudgetKind kind = BudgetKind::total_mass) {
  NearestSpec spec;
  spec.kind = kind;
  spec.budgets = {kg};
  return spec;
}

NearestResult solve(const Job& job, const NearestSpec& spec) {
  return solve_nearest(job.search.space, job.search.reference, job.search.match.lambda, spec,
                       job.verify.scenarios);
}

// A budget at or above the lightest similar design: that design, exactly
// similar (every a..f the same multiple of the reference's), swinging like
// the reference to round-off.
TEST(Nearest, AboveTheSimilarMinimumTheAnswerIsAnExactSimilarDesign) {
  const Job job = shipped_job();
  const NearestResult r = solve(job, one_budget(6.0));
  ASSERT_TRUE(r.similar_found);
  // The socket case's lightest similar design (sys_h_similar_socket.json).
  EXPECT_GT(r.similar_budget, 5.0);
  EXPECT_LT(r.similar_budget, 5.5);
  ASSERT_EQ(r.front.size(), 1u);
  const NearestDesign& d = r.front[0];
  ASSERT_TRUE(d.found);
  EXPECT_TRUE(d.similar);
  EXPECT_LE(d.total_mass, 6.0);
  const Coefficients c = coefficients(realize(job.search.space, d.x));
  EXPECT_LE(max_relative_residual(c, job.search.target, MatchLevel::similar, d.lambda), 1e-9);
  // Scale invariance: equal ratios, equal swing (round-off of the integration).
  EXPECT_LT(std::max(d.deviation.hip_max, d.deviation.knee_max), 1e-8);
  EXPECT_LT(d.deviation.value, 1e-8);
  EXPECT_TRUE(d.deviation.same_events);
  // The same from the design's own bodies.
  VerifyOptions bodies = job.verify;
  const auto runs = simulate_reference(job.search.reference, bodies);
  const SwingDeviation b = design_deviation(job.search.space, d.x, job.verify.scenarios, runs,
                                            {}, DynamicsPath::bodies);
  EXPECT_LT(b.value, 1e-8);
}

// Below it the deviation is real, and a larger budget never departs more.
TEST(Nearest, SweepFrontIsMonotoneAndZeroFromTheSimilarMinimum) {
  const Job job = shipped_job();
  NearestSpec spec = one_budget(3.0);
  spec.sweep = true;
  spec.budgets = budget_sweep(3.8, 5.4, test::kSanitized ? 3 : 6);
  const NearestResult r = solve(job, spec);
  ASSERT_EQ(r.front.size(), spec.budgets.size());
  for (std::size_t i = 0; i < r.front.size(); ++i) {
    const NearestDesign& d = r.front[i];
    ASSERT_TRUE(d.found) << i;
    EXPECT_LE(d.total_mass, d.budget * (1 + 1e-9)) << i;
    EXPECT_EQ(d.similar, d.budget >= r.similar_budget) << i;
    if (d.similar) {
      EXPECT_LT(d.deviation.value, 1e-8) << i;
    } else {
      EXPECT_GT(d.deviation.value, 1e-4) << i;  // a real departure below
    }
    if (i > 0) {
      EXPECT_LE(d.deviation.value, r.front[i - 1].deviation.value) << i;
    }
  }
  EXPECT_FALSE(r.front.front().similar);
  EXPECT_TRUE(r.front.back().similar);
}

// The library's sensitivities (central differences of the simulation) against
// the variational equations: the swing and d(state)/d(ln c) integrated
// together by RK4 on a free swing without events (0.25 s from toe-off, knee
// lock off), the vector field's Jacobians by central differences of the
// equations of motion (dynamics.hpp), not of the trajectory.
TEST(Nearest, SensitivityMatchesTheVariationalEquations) {
  const Limb ref = test::sys_h();
  Scenario sc = default_verify_scenarios()[0];
  sc.knee_lock = false;
  sc.duration = 0.25;
  sc.sample_interval = 0.05;
  const SwingSensitivity s = swing_sensitivity(ref, {sc}, {});
  ASSERT_EQ(s.hip.size(), 6u);  // t = 0, 0.05, ..., 0.25
  const SwingModel m0 = swing_model(ref);
  using State = std::array<double, 4>;  // theta1, phi, theta1', phi'
  const auto field = [](const SwingModel& m, const State& x) {
    const Vec2 qdd = free_accelerations(m, {x[0], x[1]}, {x[2], x[3]});
    return State{x[2], x[3], qdd[0], qdd[1]};
  };
  const auto with = [&](std::size_t r, double step) {
    SwingModel m = m0;
    CoefficientArray c = to_array(m.coeffs);
    const std::size_t idx[4] = {0, 2, 3, 4};
    c[idx[r]] *= std::exp(step);
    if (r == 1) c[1] *= std::exp(step);
    m.coeffs = from_array(c);
    return m;
  };
  for (std::size_t r = 0; r < 4; ++r) {
    // z = (x, dx/dp): dz/dt = (F(x), F_x dx/dp + F_p).
    const auto rhs = [&](const std::array<double, 8>& z) {
      State x{z[0], z[1], z[2], z[3]}, dx{z[4], z[5], z[6], z[7]};
      const State f = field(m0, x);
      const double h = 1e-6;
      State fp = field(with(r, h), x), fm = field(with(r, -h), x);
      std::array<double, 8> out{};
      for (int i = 0; i < 4; ++i) out[i] = f[i], out[4 + i] = (fp[i] - fm[i]) / (2 * h);
      for (int j = 0; j < 4; ++j) {
        State xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        const State a = field(m0, xp), b = field(m0, xm);
        for (int i = 0; i < 4; ++i) out[4 + i] += (a[i] - b[i]) / (2 * h) * dx[j];
      }
      return out;
    };
    const SwingState init = initial_state(sc.initial);
    std::array<double, 8> z{init.theta1, init.phi, init.theta1_rate, init.phi_rate, 0, 0, 0, 0};
    const double dt = 1e-4;
    for (int k = 0; k <= 2500; ++k) {
      if (k % 500 == 0) {
        const std::size_t i = static_cast<std::size_t>(k / 500);
        // Agreement to 1e-6 rad per unit ln c: the differences' truncation
        // (1e-8 relative) and RK4's error at dt = 1e-4 (~1e-10) are far below.
        EXPECT_NEAR(s.hip[i][r], z[4], 1e-6) << r << " " << i;
        EXPECT_NEAR(s.knee[i][r], z[4] - z[5], 1e-6) << r << " " << i;
      }
      const auto k1 = rhs(z);
      std::array<double, 8> t{};
      for (int i = 0; i < 8; ++i) t[i] = z[i] + 0.5 * dt * k1[i];
      const auto k2 = rhs(t);
      for (int i = 0; i < 8; ++i) t[i] = z[i] + 0.5 * dt * k2[i];
      const auto k3 = rhs(t);
      for (int i = 0; i < 8; ++i) t[i] = z[i] + dt * k3[i];
      const auto k4 = rhs(t);
      for (int i = 0; i < 8; ++i) z[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
  // Scale invariance: the four sensitivities sum to zero (a common factor
  // changes nothing), here to the differences' accuracy.
  for (std::size_t i = 0; i < s.hip.size(); ++i)
    EXPECT_NEAR(s.hip[i][0] + s.hip[i][1] + s.hip[i][2] + s.hip[i][3], 0.0, 1e-6) << i;
}

// Stage 2 against brute force: no one of 10,000 random designs under the
// same budget (uniform in the box, kept if within every bound, link
// constraint and the budget; fixed seed) swings closer.
TEST(Nearest, BeatsTenThousandRandomFeasibleDesigns) {
  const Job job = shipped_job();
  const double budget = 4.0;
  const NearestResult r = solve(job, one_budget(budget));
  ASSERT_TRUE(r.front[0].found);
  ASSERT_FALSE(r.front[0].similar);
  const double best = r.front[0].deviation.value;

  const DesignSpace& space = job.search.space;
  const DesignProblem p = make_design_problem(space, job.search.target,
                                              {MatchLevel::kinematic, {1, 1}}, {});
  std::vector<SimResult> ref_runs;
  for (const Scenario& sc : job.verify.scenarios)
    ref_runs.push_back(simulate(job.search.reference, sc, DynamicsPath::coefficients));
  std::mt19937_64 rng(20261221);
  const int wanted = test::kSanitized ? 300 : 10000;
  int tried = 0, kept = 0;
  double brute = INFINITY;
  while (kept < wanted) {
    DesignVector x(p.lower.size());
    for (std::size_t i = 0; i < x.size(); ++i)
      x[i] = std::uniform_real_distribution<double>(p.lower[i], p.upper[i])(rng);
    ++tried;
    // Masses drawn under the budget's share, so that most draws are kept.
    const double scale = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    double free = 0.0;
    for (const ProblemMass& pm : p.masses) free += x[pm.mass_var];
    const double cap = budget - 3.5;  // the fixed residual limb and socket
    if (free > cap)
      for (const ProblemMass& pm : p.masses) x[pm.mass_var] *= scale * cap / free;
    if (!admissible(space, x, 0.0) || design_total_mass(space, x) > budget) continue;
    ++kept;
    brute = std::min(brute, design_deviation(space, x, job.verify.scenarios, ref_runs, {},
                                             DynamicsPath::coefficients)
                                .value);
  }
  EXPECT_LT(best, brute) << tried << " tried";
  // And stage 2 earns its place: the simulated deviation of stage 1's best
  // surrogate design is larger than the answer's.
  const DesignVector surrogate_x = design_part(p, r.front[0].surrogate_solve.x);
  const double surrogate = design_deviation(space, surrogate_x, job.verify.scenarios, ref_runs, {},
                                            DynamicsPath::coefficients)
                               .value;
  EXPECT_LT(best, surrogate);
}

// The reported deviations of a run, each recomputed from two `limbmatch
// simulate` runs of the reference and the design (the design's limb as
// results.json reports it, each verify scenario as the resolved job gives
// it), equal the reported ones.
TEST(Nearest, ReportedDeviationsAreThoseOfTwoSimulateRuns) {
  nlohmann::json doc = load_json_file(source_path(kShipped));
  doc["match"]["budgets"] = {4.0, 5.4, test::kSanitized ? 2 : 3};
  doc["match"]["budget_kind"] = "total_mass";
  const std::string job = test::write_temp("nearest_cli_job.json", doc.dump());
  const std::string dir = test::fresh_dir("nearest", "cli");
  const auto run = run_cli("run " + job + " --out " + dir + " --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json results = nlohmann::json::parse(test::read_file(dir + "/results.json"));
  ASSERT_TRUE(results.contains("nearest"));
  const auto& scenarios = results.at("job").at("verify").at("scenarios");
  const auto simulate_json = [&](const nlohmann::json& limb, const nlohmann::json& sc) {
    const std::string file = test::write_temp("nearest_sim.json",
                                              nlohmann::json{{"limb", limb}, {"scenario", sc}}.dump());
    const auto r = run_cli("simulate " + file);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  std::vector<nlohmann::json> reference;
  for (const auto& sc : scenarios) reference.push_back(simulate_json(results.at("reference_limb"), sc));
  std::size_t checked = 0;
  for (const auto& f : results.at("nearest").at("front")) {
    if (!f.at("found").get<bool>()) continue;
    const std::string label = f.at("label");
    const nlohmann::json* design = nullptr;
    for (const auto& d : results.at("designs"))
      if (d.at("label") == label) design = &d;
    ASSERT_NE(design, nullptr) << label;
    double hip = 0, knee = 0, events = 0;
    for (std::size_t s = 0; s < scenarios.size(); ++s) {
      const nlohmann::json run_s = simulate_json(design->at("limb"), scenarios[s]);
      const auto& a = run_s.at("samples");
      const auto& b = reference[s].at("samples");
      std::size_t i = 0, j = 0;
      while (i < a.size() && j < b.size()) {
        const double ta = a[i].at("t"), tb = b[j].at("t");
        if (std::abs(ta - tb) <= 1e-9 * std::max(1.0, std::abs(tb))) {
          hip = std::max(hip, std::abs(a[i].at("hip").get<double>() - b[j].at("hip").get<double>()));
          knee = std::max(knee, std::abs(a[i].at("knee").get<double>() - b[j].at("knee").get<double>()));
          ++i, ++j;
        } else if (ta < tb) {
          ++i;
        } else {
          ++j;
        }
      }
      const auto &ea = run_s.at("events"), &eb = reference[s].at("events");
      for (std::size_t e = 0; e < std::min(ea.size(), eb.size()) && ea[e].at("kind") == eb[e].at("kind"); ++e)
        events = std::max(events, std::abs(ea[e].at("t").get<double>() - eb[e].at("t").get<double>()));
    }
    const auto& rep = f.at("deviation_bodies");
    constexpr double deg = 180.0 / 3.14159265358979323846;
    // JSON carries every double exactly (17 digits): the same runs, so the
    // same differences up to the degree conversion's round-off.
    EXPECT_NEAR(rep.at("max_hip_angle_deg").get<double>(), hip * deg, 1e-12) << label;
    EXPECT_NEAR(rep.at("max_knee_angle_deg").get<double>(), knee * deg, 1e-12) << label;
    EXPECT_NEAR(rep.at("max_event_time_ms").get<double>(), events * 1e3, 1e-12) << label;
    const double value = std::max(hip, knee) + results.at("nearest").at("event_weight").get<double>() * events;
    EXPECT_NEAR(rep.at("value").get<double>(), value, 1e-14) << label;
    // And the coefficient path the solver ran on agrees with the bodies.
    EXPECT_NEAR(f.at("deviation").at("value").get<double>(), value, 1e-8) << label;
    ++checked;
  }
  EXPECT_EQ(checked, results.at("nearest").at("front").size());
  std::filesystem::remove_all(dir);
}

bool has_path(const std::vector<InputProblem>& ps, const std::string& path) {
  return std::any_of(ps.begin(), ps.end(), [&](const InputProblem& p) { return p.path == path; });
}

std::vector<InputProblem> match_problems(const nlohmann::json& match) {
  nlohmann::json doc = load_json_file(source_path(kShipped));
  doc["match"] = match;
  try {
    parse_job(doc, "job.json");
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}

TEST(NearestJob, BadInputNamesItsPath) {
  using nlohmann::json;
  EXPECT_TRUE(match_problems({{"level", "nearest"}, {"budget", {{"total_mass", 8.0}}}}).empty());
  EXPECT_TRUE(has_path(match_problems({{"level", "nearest"}, {"budget", {{"total_mass", -1.0}}}}),
                       "match.budget.total_mass"));
  // Below the space's lightest design (3.5 kg of fixed parts).
  EXPECT_TRUE(has_path(match_problems({{"level", "nearest"}, {"budget", {{"total_mass", 3.0}}}}),
                       "match.budget.total_mass"));
  EXPECT_TRUE(match_problems({{"level", "nearest"}, {"budget", {{"prosthesis_mass", 1.0}}}}).empty());
  EXPECT_TRUE(has_path(match_problems({{"level", "nearest"}, {"budget", {{"prosthesis_mass", 0.0}}}}),
                       "match.budget.prosthesis_mass"));
  EXPECT_TRUE(has_path(match_problems({{"level", "nearest"}, {"budgets", {5.0, 4.0, 3}}}), "match.budgets"));
  EXPECT_TRUE(has_path(match_problems({{"level", "nearest"}, {"budgets", {4.0, 5.0, 0}}}), "match.budgets"));
  EXPECT_TRUE(has_path(match_problems({{"level", "nearest"}, {"budgets", {4.0, 5.0}}}), "match.budgets"));
  EXPECT_TRUE(has_path(match_problems({{"level", "nearest"}}), "match"));
  EXPECT_TRUE(has_path(match_problems({{"level", "nearest"},
                                    {"budget", {{"total_mass", 8.0}, {"prosthesis_mass", 8.0}}}}),
                       "match.budget"));
  EXPECT_TRUE(has_path(match_problems({{"level", "nearest"},
                                    {"budget", {{"total_mass", 8.0}}},
                                    {"deviation", {{"event_weight", -1.0}}}}),
                       "match.deviation.event_weight"));
  EXPECT_TRUE(has_path(match_problems({{"level", "nearest"},
                                    {"budget", {{"total_mass", 8.0}}},
                                    {"deviation", {{"measure", "mean"}}}}),
                       "match.deviation.measure"));
  EXPECT_TRUE(has_path(match_problems({{"level", "nearest"}, {"budget", {{"total_mass", 8.0}}},
                                    {"budget_kind", "total_mass"}}),
                       "match.budget_kind"));
  EXPECT_TRUE(has_path(match_problems(json("nearest")), "match"));
  // budget/budgets belong to nearest only.
  EXPECT_TRUE(has_path(match_problems({{"level", "similar"}, {"budget", {{"total_mass", 8.0}}}}),
                       "match.budget"));
}

// Bad input through the program: non-zero exit, the path in the message, no
// output written.
TEST(NearestJob, CliRefusesBadBudgetWithoutOutput) {
  nlohmann::json doc = load_json_file(source_path(kShipped));
  doc["match"]["budgets"] = {3.0, 5.0, -2};
  const std::string job = test::write_temp("nearest_bad_job.json", doc.dump());
  const std::string dir = test::fresh_dir("nearest", "bad");
  const auto r = run_cli("run " + job + " --out " + dir + " --quiet");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("match.budgets"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/results.json"));
}

// The resolved job reads back as the same job.
TEST(NearestJob, ResolvedJobRoundTrips) {
  const Job job = shipped_job();
  ASSERT_TRUE(job.search.nearest.has_value());
  const Job again = parse_job(resolved_job_json(job), "resolved");
  ASSERT_TRUE(again.search.nearest.has_value());
  EXPECT_EQ(again.search.nearest->budgets, job.search.nearest->budgets);
  EXPECT_EQ(again.search.nearest->kind, job.search.nearest->kind);
  EXPECT_TRUE(again.search.nearest->sweep);
  EXPECT_EQ(again.search.match.lambda.lo, 0.3);
}

}  // namespace
}  // namespace limbmatch
