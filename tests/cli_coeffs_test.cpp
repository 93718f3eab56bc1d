// The command-line contract: output formats, exit codes, error messages.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/dynamics/modes.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

using test::run_cli;
using test::source_path;

TEST(Cli, CoeffsPrintsTheCoefficients) {
  const auto r = run_cli("coeffs " + source_path("problems/sys_h.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto expected = to_array(coefficients(test::sys_h()));
  ASSERT_EQ(j.size(), kCoefficientCount);
  for (std::size_t i = 0; i < kCoefficientCount; ++i)
    EXPECT_DOUBLE_EQ(j.at(std::string(kCoefficientNames[i])).get<double>(), expected[i]);
}

TEST(Cli, CoeffsReadsSegments) {
  const auto r = run_cli("coeffs " + source_path("problems/dantchev_table1.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // f = I1 + m2 L1^2, a = I2 (inertias about the proximal joints).
  EXPECT_NEAR(j["f"].get<double>(), 0.632142 + 3.3 * 0.51 * 0.51, 1e-12);
  EXPECT_NEAR(j["a"].get<double>(), 0.11243, 1e-12);
  EXPECT_NEAR(j["e"].get<double>(), 11.0 * 0.211 + 3.3 * 0.51, 1e-12);
}

TEST(Cli, ModesAscendingWithThighNormalisedShapes) {
  const auto r = run_cli("modes " + source_path("problems/sys_h.json") + " --gravity 9.8");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& modes = j.at("modes");
  ASSERT_EQ(modes.size(), 2u);
  const auto expected = normal_modes(coefficients(test::sys_h()), 9.8);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(modes[i]["omega"].get<double>(), expected[i].omega);
    EXPECT_DOUBLE_EQ(modes[i]["shape"]["thigh"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(modes[i]["shape"]["shank"].get<double>(), expected[i].shape[1]);
    EXPECT_DOUBLE_EQ(modes[i]["period"].get<double>(), expected[i].period);
  }
  EXPECT_LT(modes[0]["omega"].get<double>(), modes[1]["omega"].get<double>());
}

TEST(Cli, CoeffsOfADesignJobUsesItsReference) {
  const std::string job = test::write_temp(
      "job.json",
      R"({"reference": {"thigh": {"length": 0.6, "masses": [{"mass": 4.0, "position": 0.2}, {"mass": 3.5, "position": 0.4}]},
                        "shank": {"length": 0.5, "masses": [{"mass": 2.0, "position": 0.1}, {"mass": 1.5, "position": 0.3}]}},
          "design": {}})");
  const auto r = run_cli("coeffs " + job);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["e"].get<double>(), 4.3);
}

struct BadLimb {
  const char* name;
  const char* json;
  const char* expected;  // substring of stderr: JSON path and reason
};

void PrintTo(const BadLimb& b, std::ostream* os) { *os << b.name; }

class CliBadInput : public ::testing::TestWithParam<BadLimb> {};

TEST_P(CliBadInput, NamesThePathExitsTwoPrintsNothing) {
  const BadLimb& c = GetParam();
  const std::string file = test::write_temp(std::string(c.name) + ".json", c.json);
  for (const char* cmd : {"coeffs ", "modes "}) {
    const auto r = run_cli(cmd + file);
    EXPECT_EQ(r.exit_code, 2) << cmd << c.name;
    EXPECT_EQ(r.out, "") << cmd << c.name;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << cmd << c.name << ": " << r.err;
  }
}

#define SHANK R"("shank": {"length": 0.5, "masses": [{"mass": 2.0, "position": 0.1}]})"
INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    ::testing::Values(
        BadLimb{"unknown_key",
                R"({"thigh": {"length": 0.6, "masses": [{"mass": 4, "position": 0.2, "colour": 1}]}, )" SHANK "}",
                "thigh.masses[0].colour: unknown field"},
        BadLimb{"wrong_type", R"({"thigh": {"length": "long", "masses": []}, )" SHANK "}",
                "thigh.length: must be a number, got a string"},
        BadLimb{"negative_mass",
                R"({"thigh": {"length": 0.6, "masses": [{"mass": -1, "position": 0.2}]}, )" SHANK "}",
                "thigh.masses[0].mass: must be >= 0 kg"},
        BadLimb{"outside_link",
                R"({"thigh": {"length": 0.6, "masses": [{"mass": 1, "position": 0.7}]}, )" SHANK "}",
                "thigh.masses[0].position: must lie on the link, in [0, 0.6] m; got 0.7"},
        BadLimb{"missing_field", R"({"thigh": {"masses": [{"mass": 1, "position": 0.2}]}, )" SHANK "}",
                "thigh.length: missing required field"},
        BadLimb{"missing_link", R"({)" SHANK "}", "thigh: missing required field"},
        BadLimb{"bad_inertia",
                R"({"thigh": {"length": 0.5, "segments": [{"mass": 10, "com": 0.2, "inertia_proximal": 0.1}]}, )" SHANK "}",
                "thigh.segments[0].inertia_proximal: must be at least mass * com^2"},
        BadLimb{"both_inertias",
                R"({"thigh": {"length": 0.5, "segments": [{"mass": 10, "com": 0.2, "inertia_com": 0.1, "inertia_proximal": 0.5}]}, )" SHANK "}",
                "thigh.segments[0]: give exactly one of inertia_com and inertia_proximal"},
        BadLimb{"not_json", R"({"thigh": )", "not valid JSON"},
        // Once exit 1 with the parser's raw message and no path.
        BadLimb{"number_past_a_double",
                R"({"thigh": {"length": 0.6, "masses": [{"mass": 1e309, "position": 0.2}]}, )" SHANK "}",
                "thigh.masses[0].mass: is a number beyond a double's range"},
        // Once silently the last value.
        BadLimb{"duplicate_key",
                R"({"thigh": {"length": 0.6, "length": 0.7, "masses": [{"mass": 1, "position": 0.2}]}, )" SHANK "}",
                "thigh.length: is given twice in one object"},
        // Once exit 0 with "k": null.
        BadLimb{"masses_summing_past_a_double",
                R"({"thigh": {"length": 0.6, "masses": [{"mass": 1e308, "position": 0.2}, {"mass": 1e308, "position": 0.3}]}, )" SHANK "}",
                "thigh: its masses and moments add up beyond a double's range"},
        BadLimb{"massless_shank",
                R"({"thigh": {"length": 0.6, "masses": [{"mass": 4, "position": 0.2}]}, "shank": {"length": 0.5}})",
                "shank: carries no mass"}),
    [](const ::testing::TestParamInfo<BadLimb>& info) { return std::string(info.param.name); });

TEST(Cli, ReportsEveryProblemAtOnce) {
  const std::string file = test::write_temp(
      "many.json",
      R"({"thigh": {"length": -1, "masses": [{"mass": -1, "position": 0.2}]}, "shank": {"length": 0.5, "masses": [{"mass": "x", "position": 0.1}]}, "extra": 1})");
  const auto r = run_cli("coeffs " + file);
  EXPECT_EQ(r.exit_code, 2);
  for (const char* path : {"thigh.length", "thigh.masses[0].mass", "shank.masses[0].mass", "extra"})
    EXPECT_NE(r.err.find(path), std::string::npos) << path << " in " << r.err;
}

// Once read forever.
TEST(Cli, CoeffsOfDevZeroIsRefusedAtOnce) {
  const auto r = run_cli("coeffs /dev/zero");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("/dev/zero: is not a regular file"), std::string::npos) << r.err;
}

// Once `--gravity nan` exited 0 printing nulls, and `--gravity 0` was refused
// with a 300-digit range.
TEST(Cli, ModesGravityMustBeFiniteAndPositive) {
  for (const char* g : {"nan", "inf", "0", "-1"}) {
    const auto r = run_cli("modes " + source_path("problems/sys_h.json") + " --gravity " + g);
    EXPECT_EQ(r.exit_code, 2) << g;
    EXPECT_EQ(r.out, "") << g;
    EXPECT_NE(r.err.find("--gravity: must be a finite number > 0 m/s^2; got " + std::string(g)),
              std::string::npos)
        << r.err;
    EXPECT_LT(r.err.size(), 200u) << r.err;
  }
}

TEST(Cli, MissingFileAndBadArguments) {
  auto r = run_cli("coeffs /nonexistent/limb.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot open"), std::string::npos);
  r = run_cli("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  r = run_cli("modes " + source_path("problems/sys_h.json") + " --gravity -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  r = run_cli("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("coeffs"), std::string::npos);
}

}  // namespace
}  // namespace limbmatch
