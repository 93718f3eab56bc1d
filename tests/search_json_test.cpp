// Parsing of a design job's search sections (every problem with its JSON
// path), the design and summary writers, and `limbmatch search`.
#include <gtest/gtest.h>

#include <cmath>

#include "limbmatch/io/design_json.hpp"
#include "limbmatch/io/job.hpp"
#include "limbmatch/io/search_json.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

Json base_job() {
  return Json::parse(test::read_file(test::source_path("problems/sys_h_kinematic.json")));
}

// The problems reported for a document, as "path: reason" lines.
std::vector<InputProblem> problems_of(const Json& doc) {
  Diagnostics diag;
  parse_search_job(doc, diag);
  return diag.problems();
}

bool has_problem(const Json& doc, const std::string& path, const std::string& words) {
  for (const auto& p : problems_of(doc))
    if (p.path == path && p.reason.find(words) != std::string::npos) return true;
  return false;
}

std::string dump_problems(const Json& doc) {
  std::string s;
  for (const auto& p : problems_of(doc)) s += p.path + ": " + p.reason + "\n";
  return s;
}

TEST(SearchJson, ParsesTheShippedJob) {
  Diagnostics diag;
  const SearchJob job = parse_search_job(base_job(), diag);
  ASSERT_TRUE(diag.empty()) << dump_problems(base_job());
  EXPECT_EQ(job.space.variable_count(), 8u);
  EXPECT_EQ(job.space.thigh.length, 0.6);
  EXPECT_EQ(job.space.thigh.free[1].anchor, PositionAnchor::previous);
  EXPECT_EQ(job.space.thigh.free[0].anchor, PositionAnchor::joint);
  EXPECT_EQ(job.space.shank.free[1].mass.hi, 3.0);
  EXPECT_EQ(job.match.level, MatchLevel::kinematic);
  EXPECT_EQ(job.options.method, SearchMethod::eliminate);
  EXPECT_EQ(job.options.position_step, 0.05);
  ASSERT_EQ(job.objectives.size(), 5u);
  EXPECT_EQ(job.objectives[4].kind, ObjectiveKind::closest);
  EXPECT_NEAR(job.target.d, 0.65, 1e-15);  // 2.0 x 0.1 + 1.5 x 0.3 (Sys H)
}

TEST(SearchJson, DefaultsForEverythingButReferenceAndDesign) {
  Json doc = base_job();
  for (const char* k : {"limbmatch", "description", "match", "search", "objectives"}) doc.erase(k);
  Diagnostics diag;
  const SearchJob job = parse_search_job(doc, diag);
  ASSERT_TRUE(diag.empty()) << dump_problems(doc);
  const SearchOptions d;
  EXPECT_EQ(job.match.level, MatchLevel::kinematic);
  EXPECT_EQ(job.options.method, d.method);
  EXPECT_EQ(job.options.tolerance, d.tolerance);
  EXPECT_EQ(job.options.max_points, d.max_points);
  EXPECT_EQ(job.objectives.size(), 4u);
  EXPECT_TRUE(job.refine_enabled);  // run and search refine unless told not to
  // Missing reference or design are reported.
  Json empty = Json::object();
  EXPECT_TRUE(has_problem(empty, "reference", "")) << dump_problems(empty);
  EXPECT_TRUE(has_problem(empty, "design", "")) << dump_problems(empty);
}

// Ipopt is an optional module (solver_available). Where it runs, the default
// solvers are SLSQP and Ipopt; where it does not (a build without it, or
// tests/search.cmake's second run with LIMBMATCH_IPOPT_MODULE naming a
// missing file), the defaults leave it out with a note and a job that names
// it is refused at the solver's path.
TEST(SearchJson, DefaultSolversAreThoseThatRunHere) {
  Json doc = base_job();
  doc.erase("refine");
  Diagnostics diag;
  const SearchJob job = parse_search_job(doc, diag);
  ASSERT_TRUE(diag.empty()) << dump_problems(doc);
  const SolverAvailability ipopt = solver_availability(Solver::ipopt);
  if (ipopt.available) {
    EXPECT_EQ(job.refine.solvers, (std::vector<Solver>{Solver::nlopt_slsqp, Solver::ipopt}));
    EXPECT_TRUE(job.notes.empty());
    return;
  }
  EXPECT_EQ(job.refine.solvers, std::vector<Solver>{Solver::nlopt_slsqp});
  ASSERT_EQ(job.notes.size(), 1u);
  EXPECT_NE(job.notes[0].find("ipopt left out of the defaults: " + ipopt.detail), std::string::npos)
      << job.notes[0];
  doc["refine"] = {{"solvers", {"nlopt_slsqp", "ipopt"}}};
  EXPECT_TRUE(has_problem(doc, "refine.solvers[1]", "ipopt is not available: " + ipopt.detail))
      << dump_problems(doc);
  doc["refine"]["enabled"] = false;  // not refined: nothing to refuse
  EXPECT_TRUE(problems_of(doc).empty()) << dump_problems(doc);
}

TEST(SearchJson, UnknownKeysReportedVerifyAndOutputAccepted) {
  Json doc = base_job();
  doc["verify"] = {{"enabled", true}};
  doc["output"] = {{"designs_csv", true}};
  EXPECT_TRUE(problems_of(doc).empty()) << dump_problems(doc);
  doc["serach"] = Json::object();
  doc["design"]["thigh"]["free"][0]["colour"] = "red";
  EXPECT_TRUE(has_problem(doc, "serach", "")) << dump_problems(doc);
  EXPECT_TRUE(has_problem(doc, "design.thigh.free[0].colour", "")) << dump_problems(doc);
}

TEST(SearchJson, RangesAndAnchorsChecked) {
  Json doc = base_job();
  doc["design"]["thigh"]["free"][1]["offset"] = {0.3, 0.1};
  EXPECT_TRUE(has_problem(doc, "design.thigh.free[1].offset", "inverted")) << dump_problems(doc);
  doc = base_job();
  doc["design"]["shank"]["free"][0]["mass"] = {-1.0, 2.0};
  EXPECT_TRUE(has_problem(doc, "design.shank.free[0].mass", ">= 0")) << dump_problems(doc);
  doc = base_job();
  doc["design"]["shank"]["free"][0]["offset"] = {0.0, 0.1};
  EXPECT_TRUE(has_problem(doc, "design.shank.free[0]", "exactly one")) << dump_problems(doc);
  doc = base_job();
  doc["design"]["shank"]["free"][0]["position"] = 0.1;
  EXPECT_TRUE(has_problem(doc, "design.shank.free[0].position", "range")) << dump_problems(doc);
  doc = base_job();
  doc["search"]["position_step"] = 0.0;
  EXPECT_TRUE(has_problem(doc, "search.position_step", "> 0")) << dump_problems(doc);
  doc = base_job();
  doc["objectives"] = {"min_mass", {{"closest", {1.0, 2.0}}}};
  EXPECT_TRUE(has_problem(doc, "objectives[1].closest", "8 numbers")) << dump_problems(doc);
  doc = base_job();
  doc["match"] = {{"level", "similar"}, {"lambda", {1.0, 0.5}}};
  EXPECT_TRUE(has_problem(doc, "match.lambda", "inverted")) << dump_problems(doc);
}

TEST(SearchJson, DifferentLinkLengthIsInfeasible) {
  Json doc = base_job();
  doc["design"]["thigh"]["length"] = 0.55;
  EXPECT_TRUE(has_problem(doc, "design.thigh.length", "infeasible")) << dump_problems(doc);
  EXPECT_TRUE(has_problem(doc, "design.thigh.length", "0.6")) << dump_problems(doc);
}

TEST(SearchJson, UnreachableTargetNamesCoefficientAndInterval) {
  Json doc = base_job();
  // Shank masses of at most 0.5 kg each: d <= 0.5 x 0.2 + 0.5 x 0.5 = 0.35 < 0.65.
  doc["design"]["shank"]["free"][0]["mass"] = {0.0, 0.5};
  doc["design"]["shank"]["free"][1]["mass"] = {0.0, 0.5};
  const std::string all = dump_problems(doc);
  EXPECT_TRUE(has_problem(doc, "design", "cannot reach a = 0.15")) << all;
  EXPECT_TRUE(has_problem(doc, "design", "cannot reach d = 0.6")) << all;
  EXPECT_NE(all.find("the design space gives [0, "), std::string::npos) << all;
  // Full equivalence also needs k and s within reach.
  doc = base_job();
  doc["match"] = "full";
  doc["design"]["thigh"]["free"][0]["mass"] = {0.0, 1.0};
  doc["design"]["thigh"]["free"][1]["mass"] = {0.0, 1.0};
  EXPECT_TRUE(has_problem(doc, "design", "cannot reach k = 11")) << dump_problems(doc);
}

TEST(SearchJson, UnsupportedCombinationsAreSaid) {
  Json doc = base_job();
  doc["search"]["solve"] = "positions";
  doc["match"] = "similar";
  EXPECT_TRUE(has_problem(doc, "search.solve", "masses")) << dump_problems(doc);
  doc = base_job();
  doc.erase("objectives");
  doc["design"]["thigh"]["free"].push_back({{"mass", {0, 1}}, {"position", {0, 0.5}}});
  EXPECT_TRUE(has_problem(doc, "design.thigh.free", "exactly 2")) << dump_problems(doc);
}

// The library checks what the readers built; its problems still name what
// the user wrote: a cone or an inertia_proximal rather than the segment they
// became, and a field of the wrong type once, not again for its stand-in value.
TEST(SearchJson, ProblemsPointAtTheJsonTheUserWrote) {
  Json doc = base_job();
  doc["design"]["thigh"]["fixed"] = {
      {"segments", {{{"mass", 2.0}, {"com", 0.1}, {"inertia_proximal", 0.001}}}},
      {"cones",
       {{{"length", 0.3}, {"radius_proximal", 0.05}, {"radius_distal", 0.04}, {"density", 1000},
         {"start", 0.5}}}}};  // its centre of mass too lies past the link
  auto ps = problems_of(doc);
  ASSERT_EQ(ps.size(), 2u) << dump_problems(doc);
  EXPECT_TRUE(has_problem(doc, "design.thigh.fixed.segments[0].inertia_proximal",
                          "must be at least mass * com^2 = 0.02"));
  EXPECT_TRUE(has_problem(doc, "design.thigh.fixed.cones[0].start", "must lie on the link"));
  doc["design"]["thigh"]["fixed"]["cones"][0]["start"] = 0.2;
  doc["design"]["thigh"]["fixed"]["cones"][0]["density"] = -5;
  EXPECT_TRUE(has_problem(doc, "design.thigh.fixed.cones[0].density", "must be > 0 kg/m^3"));
  EXPECT_EQ(problems_of(doc).size(), 2u) << dump_problems(doc);
  doc["design"]["thigh"]["fixed"]["cones"][0]["density"] = 1000;
  doc["design"]["thigh"]["fixed"]["segments"][0]["inertia_proximal"] = 0.03;
  EXPECT_TRUE(problems_of(doc).empty()) << dump_problems(doc);

  doc = base_job();
  doc["design"]["shank"]["length"] = "long";
  doc["search"]["mass_step"] = Json::array();
  ps = problems_of(doc);
  ASSERT_EQ(ps.size(), 2u) << dump_problems(doc);
  EXPECT_TRUE(has_problem(doc, "design.shank.length", "must be a number, got a string"));
  EXPECT_TRUE(has_problem(doc, "search.mass_step", "must be a number, got an array"));
}

TEST(SearchJson, OptionsOutsideTheirTypesRange) {
  Json doc = base_job();
  doc["search"]["threads"] = -3;
  doc["search"]["sample"] = -1;
  doc["refine"] = {{"starts", 0}};
  EXPECT_TRUE(has_problem(doc, "search.threads", "must be >= 0 (0 = all cores); got -3"))
      << dump_problems(doc);
  EXPECT_TRUE(has_problem(doc, "search.sample", "must be >= 0; got -1")) << dump_problems(doc);
  EXPECT_TRUE(has_problem(doc, "refine.starts", "must be >= 1; got 0")) << dump_problems(doc);
  doc = base_job();
  doc["search"]["threads"] = 1e12;
  EXPECT_TRUE(has_problem(doc, "search.threads", "whole number")) << dump_problems(doc);
  doc["search"]["threads"] = 5000000000LL;
  EXPECT_TRUE(has_problem(doc, "search.threads", "got 5000000000")) << dump_problems(doc);
}

// A part given as a cone keeps its shape from the job to every limb
// limbmatch writes (the resolved reference and fixed parts, each design's
// limb), which reads back as it was written; the report draws it from there.
TEST(SearchJson, ConesKeepTheirShapeInEveryLimbWritten) {
  const Json doc = Json::parse(test::read_file(test::source_path("problems/dantchev_cone_socket.json")));
  const Job job = parse_job(doc, "cones");
  const Json resolved = resolved_job_json(job);
  const Json design = design_limb_json(job.search.space, DesignVector(job.search.space.variable_count(), 0.1));
  auto expect_carried = [](const Json& segment, const Json& cone, const std::string& where) {
    ASSERT_TRUE(segment.contains("cone")) << where << ": " << segment.dump();
    for (const char* key : {"start", "length", "radius_proximal", "radius_distal", "density"})
      EXPECT_EQ(segment["cone"][key], cone.value(key, 0.0)) << where << " " << key;
    // The segment is the cone's: its mass is the frustum's volume times its density.
    const double a = cone["radius_proximal"], b = cone["radius_distal"];
    const double volume = M_PI * cone["length"].get<double>() * (a * a + a * b + b * b) / 3;
    EXPECT_NEAR(segment["mass"].get<double>(), cone["density"].get<double>() * volume, 1e-12) << where;
  };
  for (const char* link : {"thigh", "shank"})
    expect_carried(resolved["reference"][link]["segments"][0], doc["reference"][link]["cones"][0],
                   std::string("reference ") + link);
  for (std::size_t i = 0; i < 2; ++i) {
    const Json& cone = doc["design"]["thigh"]["fixed"]["cones"][i];
    expect_carried(resolved["design"]["thigh"]["fixed"]["segments"][i], cone, "fixed " + std::to_string(i));
    expect_carried(design["thigh"]["segments"][i], cone, "design " + std::to_string(i));
  }
  EXPECT_EQ(design["thigh"]["segments"][0]["role"], "residual_limb");
  EXPECT_FALSE(design["shank"].contains("segments"));
  // Read back, the same job.
  EXPECT_EQ(resolved_job_json(parse_job(resolved, "resolved")), resolved);
  // A written cone is checked as a cone is: its shape, and on its link.
  Json bad = resolved;
  bad["reference"]["thigh"]["segments"][0]["cone"]["radius_distal"] = -0.01;
  EXPECT_TRUE(has_problem(bad, "reference.thigh.segments[0].cone.radius_distal", "")) << dump_problems(bad);
  bad = resolved;
  bad["design"]["thigh"]["fixed"]["segments"][1]["cone"]["start"] = 0.4;
  EXPECT_TRUE(has_problem(bad, "design.thigh.fixed.segments[1].cone.start", "must lie on the link"))
      << dump_problems(bad);
}

TEST(SearchJson, DesignWriterReevaluatesTheDesign) {
  Diagnostics diag;
  const SearchJob job = parse_search_job(base_job(), diag);
  KeptDesign d;
  d.x = {4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2};  // Sys H itself
  d.total_mass = 11.0;
  d.mass_ratio = 7.5 / 3.5;
  const Json j = design_json(job.space, job.target, job.match, d);
  EXPECT_EQ(j["variables"]["m1b"], 3.5);
  EXPECT_EQ(j["variables"]["l1b"], 0.2);
  EXPECT_NEAR(j["positions"]["m1b"].get<double>(), 0.4, 1e-15);
  EXPECT_NEAR(j["coefficients"]["a"].get<double>(), 0.155, 1e-15);
  EXPECT_LT(j["max_residual"].get<double>(), 1e-15);
  EXPECT_EQ(j["lambda"], 1.0);
}

TEST(SearchCli, PrintsTheSummary) {
  const auto r = test::run_cli("search " + test::source_path("problems/sys_h_kinematic.json") +
                               " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // stderr is not a terminal: no progress
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["solutions"], 469);
  EXPECT_EQ(j["points"], 3645);
  EXPECT_EQ(j["threads"], 2);
  EXPECT_EQ(j["best"].size(), 5u);
  EXPECT_EQ(j["best"][4]["objective"], "closest");
  EXPECT_LT(j["best"][4]["value"].get<double>(), 1e-20);  // Sys H itself is on the grid
  EXPECT_EQ(j["sample"].size(), 10u);
  EXPECT_FALSE(j["pareto"].empty());
}

// --threads means what it means for `run`: 0 = all cores, absurd counts
// clamped to the cores with a note.
TEST(SearchCli, ThreadsClampedToTheCores) {
  const std::string job = test::source_path("problems/sys_h_kinematic.json");
  const auto all = test::run_cli("search " + job + " --threads 0");
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const int cores = Json::parse(all.out)["threads"].get<int>();
  EXPECT_GE(cores, 1);
  const auto absurd = test::run_cli("search " + job + " --threads 100000");
  ASSERT_EQ(absurd.exit_code, 0) << absurd.err;
  EXPECT_EQ(Json::parse(absurd.out)["threads"], cores);
  EXPECT_NE(absurd.err.find("100000 threads requested, more than the"), std::string::npos)
      << absurd.err;
  EXPECT_EQ(test::run_cli("search " + job + " --threads -1").exit_code, 2);
}

TEST(SearchCli, BadJobAndTooLargeGridExitTwo) {
  Json doc = base_job();
  doc["design"]["thigh"]["length"] = 0.7;
  const auto bad = test::run_cli("search " + test::write_temp("bad_job.json", doc.dump()));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(bad.out.empty());
  EXPECT_NE(bad.err.find("design.thigh.length"), std::string::npos) << bad.err;
  doc = base_job();
  doc["search"]["max_points"] = 1000;
  const std::string file = test::write_temp("big_job.json", doc.dump());
  const auto refused = test::run_cli("search " + file);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_TRUE(refused.out.empty());
  // The one refusal `run` gives too: exact point count, time estimate, --force.
  for (const char* words : {"search.max_points", "3645 points", "roughly", "--force"})
    EXPECT_NE(refused.err.find(words), std::string::npos) << words << " in " << refused.err;
  const auto forced = test::run_cli("search " + file + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
}

}  // namespace
}  // namespace limbmatch

namespace limbmatch {
namespace {

// With refinement enabled, every objective gets a solve per start of the
// first solver and (certify = best) one Ipopt certificate, each at least as
// good as the grid's best (the start is feasible) and satisfying the
// equalities to the refinement's acceptance tolerance. Without the Ipopt
// module, SLSQP alone.
TEST(SearchCli, RefinesFromTheBestGridDesigns) {
  const bool ipopt = solver_available(Solver::ipopt);
  Json doc = base_job();
  doc["objectives"] = {"min_mass", "max_ratio"};
  doc["refine"] = {{"enabled", true}, {"solvers", {"nlopt_slsqp"}}, {"starts", 2}};
  if (ipopt) doc["refine"]["solvers"].push_back("ipopt");
  const auto r = test::run_cli("search " + test::write_temp("refine_job.json", doc.dump()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  ASSERT_EQ(j["refine"].size(), 2u);
  for (const auto& o : j["refine"]) {
    ASSERT_EQ(o["solves"].size(), ipopt ? 3u : 2u);
    const double grid = o["grid_best"].get<double>();
    for (const auto& s : o["solves"]) {
      EXPECT_EQ(s["status"], "converged") << s.dump();
      // 1e-9: the refinement's acceptance tolerance (relative, per coefficient).
      EXPECT_LT(s["max_residual"].get<double>(), 1e-9);
      EXPECT_LE(s["objective"].get<double>(), grid + 1e-9 * std::abs(grid));
    }
  }
}

}  // namespace
}  // namespace limbmatch
