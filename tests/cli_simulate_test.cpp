// `limbmatch simulate` and the scenario format: output contract, CSV, paths,
// and bad scenarios reported with their JSON paths.
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "limbmatch/io/scenario_json.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

using test::run_cli;
using test::source_path;

const char* kLimb =
    R"({"thigh": {"length": 0.6, "masses": [{"mass": 4.0, "position": 0.2}, {"mass": 3.5, "position": 0.4}]},
        "shank": {"length": 0.5, "masses": [{"mass": 2.0, "position": 0.1}, {"mass": 1.5, "position": 0.3}]}})";

std::string sim_file(const std::string& name, const std::string& scenario) {
  return test::write_temp(name, std::string(R"({"limb": )") + kLimb + R"(, "scenario": )" +
                                    scenario + "}");
}

std::vector<InputProblem> problems_of(const std::string& scenario) {
  Diagnostics diag;
  parse_scenario(Json::parse(scenario), "scenario", diag);
  return diag.problems();
}

bool has_problem(const std::vector<InputProblem>& ps, const std::string& path) {
  for (const auto& p : ps)
    if (p.path == path) return true;
  return false;
}

TEST(SimulateCli, SysHSwingPrintsSamplesAndEvents) {
  const auto r = run_cli("simulate " + source_path("problems/sys_h_swing.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("status"), "completed");
  EXPECT_EQ(j.at("path"), "bodies");
  const auto& samples = j.at("samples");
  ASSERT_EQ(samples.size(), 201u);  // 2 s at 0.01 s, both ends
  for (const char* key : {"t", "hip", "knee", "shank", "hip_rate", "knee_rate", "energy",
                          "hip_force", "knee_force", "foot", "locked"})
    EXPECT_TRUE(samples[0].contains(key)) << key;
  EXPECT_EQ(samples[0]["hip_force"].size(), 2u);
  EXPECT_NEAR(samples[0]["hip"].get<double>(), -0.349066, 1e-15);
  EXPECT_NEAR(samples[0]["knee"].get<double>(), 0.698132, 1e-15);
  EXPECT_NEAR(samples[0]["shank"].get<double>(), -0.349066 - 0.698132, 1e-15);
  // At rest the hip would carry the weight: here it carries it plus the swing.
  EXPECT_GT(samples[0]["hip_force"][1].get<double>(), 0.0);
  bool lock = false, contact = false;
  for (const auto& e : j.at("events")) {
    lock |= e.at("kind") == "knee_lock";
    contact |= e.at("kind") == "contact";
    EXPECT_TRUE(e.contains("before") && e.contains("after") && e.contains("t"));
  }
  EXPECT_TRUE(lock);
  EXPECT_TRUE(contact);
  // The resolved scenario echoes every default.
  EXPECT_EQ(j.at("scenario").at("max_events"), 100);
  EXPECT_EQ(j.at("scenario").at("stepper"), "dop853");
}

TEST(SimulateCli, CsvHasAHeaderAndOneRowPerSample) {
  const std::string csv = ::testing::TempDir() + "sim_samples.csv";
  const auto r = run_cli("simulate " + source_path("problems/dantchev_fig3_swing.json") +
                         " --csv " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::istringstream in(test::read_file(csv));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t,hip,knee,shank,hip_rate,knee_rate,", 0), 0u) << line;
  std::size_t rows = 0;
  std::string last;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, j.at("samples").size());
  EXPECT_EQ(last.rfind("20,", 0), 0u) << last;
}

TEST(SimulateCli, BothPathsGiveTheSameSwing) {
  const std::string f = source_path("problems/sys_h_swing.json");
  const auto a = run_cli("simulate " + f + " --path coefficients");
  const auto b = run_cli("simulate " + f + " --path bodies");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["path"], "coefficients");
  ASSERT_EQ(ja["samples"].size(), jb["samples"].size());
  for (std::size_t i = 0; i < ja["samples"].size(); ++i)
    EXPECT_NEAR(ja["samples"][i]["hip"].get<double>(), jb["samples"][i]["hip"].get<double>(),
                1e-9);
}

TEST(SimulateCli, HelpNamesTheDefaultPath) {
  const auto r = run_cli("simulate --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--path"), std::string::npos);
  EXPECT_NE(r.out.find("bodies (default"), std::string::npos);
}

TEST(SimulateCli, BadScenarioIsReportedWithPathsAndExitCode2) {
  const auto f = sim_file("bad_scenario.json",
                          R"({"duration": -1, "initial": {"knee": -0.1},
                              "surfaces": [{"kind": "cliff", "x": 1}]})");
  const auto r = run_cli("simulate " + f);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("scenario.duration: must be > 0 s; got -1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("scenario.initial.knee: must be >= 0 rad with knee_lock on"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("scenario.surfaces[0].kind: must be one of"), std::string::npos) << r.err;
}

TEST(SimulateCli, FootStartingInsideASurfaceIsBadInput) {
  const auto f = sim_file("inside.json", R"({"initial": {"hip": 0.5},
                                             "surfaces": [{"kind": "wall", "x": 0.3}]})");
  const auto r = run_cli("simulate " + f);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("scenario.surfaces[0]: the foot starts inside this surface"),
            std::string::npos)
      << r.err;
}

TEST(ScenarioJson, ReportsEveryProblemWithItsPath) {
  const auto ps = problems_of(R"({"duration": -1, "sample_interval": 0, "gravity": -9,
      "initial": {"knee": -0.2, "hip_rat": 1},
      "surfaces": [{"kind": "ground", "y": 0.5}, {"x": 0.3}, {"kind": "wall", "x": 0.3, "restitution": 2, "knee": "soft"},
                   {"kind": "half_plane", "point": [0, -1], "normal": [0, -1]}],
      "tolerance": {"relative": 0}, "stepper": "euler", "stop": {"after_events": -1},
      "max_events": 0, "torques": [{"t": 1}, {"t": 0.5}], "colour": "red"})");
  for (const char* path :
       {"scenario.duration", "scenario.sample_interval", "scenario.gravity",
        "scenario.initial.knee", "scenario.initial.hip_rat", "scenario.surfaces[0].y",
        "scenario.surfaces[1].kind", "scenario.surfaces[2].restitution", "scenario.surfaces[2].knee",
        "scenario.surfaces[3].point", "scenario.tolerance.relative", "scenario.stepper",
        "scenario.stop.after_events", "scenario.max_events", "scenario.torques[1].t",
        "scenario.colour"})
    EXPECT_TRUE(has_problem(ps, path)) << path;
}

// A surface whose JSON could not be read is not judged on the stand-in
// values: a zero normal says so, and the hip's side is not guessed from it.
TEST(ScenarioJson, OneProblemPerBadSurfaceField) {
  auto ps = problems_of(R"({"surfaces": [{"kind": "half_plane", "point": [0, -1], "normal": [0, 0]},
                                         {"kind": "wall"}, {"kind": "ground", "y": "low"}]})");
  ASSERT_EQ(ps.size(), 3u);
  EXPECT_EQ(ps[0].path, "scenario.surfaces[0].normal");
  EXPECT_EQ(ps[1].path, "scenario.surfaces[1].x");
  EXPECT_EQ(ps[1].reason, "missing required field");
  EXPECT_EQ(ps[2].path, "scenario.surfaces[2].y");
  ps = problems_of(R"({"surfaces": [{"kind": "wall", "x": 0}]})");
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].path, "scenario.surfaces[0].x");
  EXPECT_NE(ps[0].reason.find("would pass through the hip"), std::string::npos);
}

TEST(ScenarioJson, KneeBelowZeroIsFineWithoutTheLock) {
  EXPECT_TRUE(problems_of(R"({"initial": {"knee": -0.2}, "knee_lock": false})").empty());
}

TEST(ScenarioJson, ResolvedScenarioReadsBackToItself) {
  const std::string text = R"({"initial": {"hip": -0.3, "knee": 0.6, "hip_rate": 0.5},
      "duration": 2, "surfaces": [{"kind": "wall", "x": 0.3, "restitution": 0.5, "knee": "impulse"},
      {"kind": "ground", "y": -1.05}, {"kind": "half_plane", "point": [0.2, -1], "normal": [-1, 1]}],
      "stepper": "bulirsch_stoer", "stop": {"first_contact": true}, "torques": [{"t": 0, "hip": 1}]})";
  Diagnostics diag;
  const Scenario sc = parse_scenario(Json::parse(text), "scenario", diag);
  ASSERT_TRUE(diag.empty());
  const Json resolved = scenario_to_json(sc);
  const Scenario again = parse_scenario(resolved, "scenario", diag);
  ASSERT_TRUE(diag.empty()) << diag.problems()[0].path;
  EXPECT_EQ(scenario_to_json(again), resolved);
  EXPECT_NEAR(sc.surfaces[2].normal.norm(), 1.0, 1e-15);
  EXPECT_EQ(resolved["surfaces"][0]["knee"], "impulse");
  EXPECT_EQ(resolved["tolerance"]["relative"], 1e-10);
}

}  // namespace
}  // namespace limbmatch
