// Every shipped design job conforms to the published JSON Schema
// (schema/job.schema.json), checked by an independent validator
// (python3-jsonschema), and the schema rejects what limbmatch rejects at the
// top level.
#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "limbmatch/io/job.hpp"
#include "limbmatch/io/json_input.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

// Exit code of validating `instance` against the schema (0 = valid).
int validate(const std::string& instance) {
  const std::string cmd = "/usr/bin/python3 " + test::source_path("tests/validate_json.py") + " " +
                          test::source_path("schema/job.schema.json") + " " + instance +
                          " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}


TEST(JobSchema, EveryShippedJobConforms) {
  const auto jobs = test::shipped_jobs();
  ASSERT_GE(jobs.size(), 6u);
  for (const auto& job : jobs) EXPECT_EQ(validate(test::source_path("problems/" + job)), 0) << job;
}

TEST(JobSchema, RejectsUnknownKeysAndMissingParts) {
  EXPECT_NE(validate(test::write_temp("no_design.json", R"({"reference": {"thigh": {"length": 0.5}, "shank": {"length": 0.5}}})")), 0);
  EXPECT_NE(validate(test::write_temp(
                "extra.json",
                R"({"reference": {"thigh": {"length": 0.5}, "shank": {"length": 0.5}}, "design": {"thigh": {}, "shank": {}}, "colour": 1})")),
            0);
  EXPECT_EQ(validate(test::write_temp(
                "minimal.json",
                R"({"reference": {"thigh": {"length": 0.5}, "shank": {"length": 0.5}}, "design": {"thigh": {}, "shank": {}}})")),
            0);
}

// Every problem of a job in one pass: each below would have been hidden
// behind the other before.
TEST(JobProblems, AreReportedTogether) {
  using test::refused;
  const auto paths = [](const std::vector<InputProblem>& ps) {
    std::vector<std::string> out;
    for (const auto& p : ps) out.push_back(p.path);
    std::sort(out.begin(), out.end());
    return out;
  };
  const auto job = [](const std::string& text) {
    return [text] { parse_job(parse_json_text(text, "two.json"), "two.json"); };
  };
  const std::string sys_h = R"("reference": {
      "thigh": {"length": 0.6, "masses": [{"mass": 4.0, "position": 0.2}, {"mass": 3.5, "position": 0.4}]},
      "shank": {"length": 0.5, "masses": [{"mass": 2.0, "position": 0.1}, {"mass": 1.5, "position": 0.3}]}})";
  // A bad reference mass and a bad step.
  EXPECT_EQ(paths(refused(job(R"({"limbmatch": 1,
      "reference": {"thigh": {"length": 0.6, "masses": [{"mass": -4.0, "position": 0.2}]},
                    "shank": {"length": 0.5, "masses": [{"mass": 2.0, "position": 0.1}]}},
      "design": {"thigh": {"free": [{"mass": [0, 8], "position": [0, 0.6]}, {"mass": [0, 7], "offset": [0, 0.6]}]},
                 "shank": {"free": [{"mass": [0, 4], "position": [0, 0.5]}, {"mass": [0, 3], "offset": [0, 0.5]}]}},
      "search": {"position_step": 0}})"), "two.json")),
            (std::vector<std::string>{"reference.thigh.masses[0].mass", "search.position_step"}));
  // A space that cannot reach the reference's a, and a bad verify threshold.
  EXPECT_EQ(paths(refused(job(R"({"limbmatch": 1, )" + sys_h + R"(,
      "design": {"thigh": {"free": [{"mass": [0, 8], "position": [0, 0.6]}, {"mass": [0, 7], "offset": [0, 0.6]}]},
                 "shank": {"free": [{"mass": [0, 0.1], "position": [0, 0.5]}, {"mass": [0, 0.1], "offset": [0, 0.5]}]}},
      "verify": {"thresholds": {"angle": -1}}})"), "two.json")),
            (std::vector<std::string>{"design", "design", "verify.thresholds.angle"}));
  // A range past the end of its link and an unknown objective.
  EXPECT_EQ(paths(refused(job(R"({"limbmatch": 1, )" + sys_h + R"(,
      "design": {"thigh": {"free": [{"mass": [0, 8], "position": [0, 0.7]}, {"mass": [0, 7], "offset": [0, 0.6]}]},
                 "shank": {"free": [{"mass": [0, 4], "position": [0, 0.5]}, {"mass": [0, 3], "offset": [0, 0.5]}]}},
      "objectives": ["min_mass", "lightest"]})"), "two.json")),
            (std::vector<std::string>{"design.thigh.free[0].position", "objectives[1]"}));
}

}  // namespace
}  // namespace limbmatch
