// Every shipped design job conforms to the published JSON Schema
// (schema/job.schema.json), checked by an independent validator
// (python3-jsonschema), and the schema rejects what limbmatch rejects at the
// top level.
#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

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

std::vector<std::string> shipped_jobs() {
  std::vector<std::string> jobs;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("problems"))) {
    if (entry.path().extension() != ".json") continue;
    const Json doc = load_json_file(entry.path().string());
    if (doc.is_object() && doc.contains("design")) jobs.push_back(entry.path().string());
  }
  std::sort(jobs.begin(), jobs.end());
  return jobs;
}

TEST(JobSchema, EveryShippedJobConforms) {
  const auto jobs = shipped_jobs();
  ASSERT_GE(jobs.size(), 6u);
  for (const auto& job : jobs) EXPECT_EQ(validate(job), 0) << job;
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

}  // namespace
}  // namespace limbmatch
