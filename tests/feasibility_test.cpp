// Why a search finds no design: the feasible common factors of a design
// space, checked on spaces whose answer follows by hand, and the message a
// run with no solution carries.
#include "limbmatch/search/feasibility.hpp"

#include <cstdlib>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "limbmatch/app/run.hpp"
#include "limbmatch/io/job.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

// Sys H (thigh 4.0 kg at 0.2 m and 3.5 kg at 0.4 m; shank 2.0 kg at 0.1 m
// and 1.5 kg at 0.3 m) with every position fixed at the reference's: a, d
// then fix the shank masses and e, f the thigh masses, each lambda x the
// reference's, so the feasible lambda is limited by the tightest mass range:
// thigh masses in [0, MAX] give lambda <= MAX / 4.0.
constexpr const char* kFixedPositionsJob = R"({
  "limbmatch": 1,
  "reference": {
    "thigh": {"length": 0.6, "masses": [{"mass": 4.0, "position": 0.2}, {"mass": 3.5, "position": 0.4}]},
    "shank": {"length": 0.5, "masses": [{"mass": 2.0, "position": 0.1}, {"mass": 1.5, "position": 0.3}]}
  },
  "design": {
    "thigh": {"free": [{"name": "m1a", "mass": [LO, MAX], "position": [0.2, 0.2]},
                       {"name": "m1b", "mass": [LO, MAX], "position": [0.4, 0.4]}]},
    "shank": {"free": [{"name": "m2a", "mass": [0, 5], "position": [0.1, 0.1]},
                       {"name": "m2b", "mass": [0, 5], "position": [0.3, 0.3]}]}
  },
  "match": MATCH,
  "search": {"position_step": 0.05},
  "refine": {"enabled": false},
  "verify": {"enabled": false}
})";

Job fixed_positions_job(const std::string& lo, const std::string& max, const std::string& match) {
  std::string text = kFixedPositionsJob;
  for (auto [key, value] : {std::pair{"LO", lo}, std::pair{"MAX", max}, std::pair{"MATCH", match}})
    for (std::size_t at; (at = text.find(key)) != std::string::npos;)
      text.replace(at, std::string(key).size(), value);
  return parse_job(parse_json_text(text, "job.json"), "job.json");
}

TEST(Feasibility, LargestLambdaIsTheTightestMassRange) {
  const Job job = fixed_positions_job("0", "3", "\"kinematic\"");
  const ScaleRange r = feasible_scale_range(job.search.space, job.search.target,
                                            MatchLevel::kinematic);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.hi, 3.0 / 4.0, 1e-9);  // m1a = 4 lambda <= 3
  EXPECT_NEAR(r.lo, 0.0, 1e-9);        // every mass may vanish together
  EXPECT_GT(r.accepted, 0);
  EXPECT_LE(r.bound_lo, r.lo);
  EXPECT_GE(r.bound_hi, r.hi);
}

TEST(Feasibility, SmallestLambdaIsTheHeaviestLowerEnd) {
  // Thigh masses of at least 3 kg: m1b = 3.5 lambda >= 3.
  const Job job = fixed_positions_job("3", "20", "\"kinematic\"");
  const ScaleRange r = feasible_scale_range(job.search.space, job.search.target,
                                            MatchLevel::kinematic);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.lo, 3.0 / 3.5, 1e-9);
  EXPECT_NEAR(r.hi, 2.5, 1e-9);  // m2a = 2 lambda <= 5 is now the tightest
}

// The number after `words` in `message`.
double number_after(const std::string& message, const std::string& words) {
  const std::size_t at = message.find(words);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no \"" << words << "\" in: " << message;
    return -1.0;
  }
  return std::strtod(message.c_str() + at + words.size(), nullptr);
}

TEST(Feasibility, ARunWithNoSolutionSaysWhichLambdaWouldAdmitADesign) {
  // Kinematic: lambda = 1 needs m1a = 4 kg, above the range's 3 kg.
  Job job = fixed_positions_job("0", "3", "\"kinematic\"");
  RunReport report = run_job(job, {});
  EXPECT_EQ(report.summary.solutions, 0u);
  ASSERT_TRUE(report.no_solution);
  const std::string& m = report.no_solution->message;
  EXPECT_NE(m.find("no design matches the reference (lambda = 1)"), std::string::npos) << m;
  EXPECT_NEAR(number_after(m, "the largest lambda a design of this space matches is "), 0.75, 1e-3)
      << m;
  EXPECT_NE(m.find("too light"), std::string::npos) << m;

  // Similar with lambda in [0.8, 1]: the same bound, named against the interval.
  job = fixed_positions_job("0", "3", R"({"level": "similar", "lambda": [0.8, 1]})");
  report = run_job(job, {});
  ASSERT_TRUE(report.no_solution);
  EXPECT_NE(report.no_solution->message.find("no design for lambda in [0.8, 1]"), std::string::npos)
      << report.no_solution->message;
  EXPECT_NEAR(number_after(report.no_solution->message, "matches is "), 0.75, 1e-3);

  // Too heavy: thigh masses of at least 6 kg need lambda >= 6 / 3.5.
  job = fixed_positions_job("6", "20", R"({"level": "similar", "lambda": [0.3, 1]})");
  report = run_job(job, {});
  ASSERT_TRUE(report.no_solution);
  EXPECT_NEAR(number_after(report.no_solution->message, "the smallest lambda a design of this "
                                                         "space matches is "),
              6.0 / 3.5, 1e-3)
      << report.no_solution->message;

  // A space with designs: no explanation.
  job = fixed_positions_job("0", "5", "\"kinematic\"");
  report = run_job(job, {});
  EXPECT_GT(report.summary.solutions, 0u);
  EXPECT_FALSE(report.no_solution);
}

TEST(Feasibility, ReportedInResultsAndOnTheCommandLine) {
  const std::string job_text = [] {
    std::string t = kFixedPositionsJob;
    for (auto [key, value] : {std::pair{"LO", "0"}, std::pair{"MAX", "3"},
                              std::pair{"MATCH", "\"kinematic\""}})
      for (std::size_t at; (at = t.find(key)) != std::string::npos;)
        t.replace(at, std::string(key).size(), value);
    return t;
  }();
  const std::string file = test::write_temp("no_solution.json", job_text);
  const std::string out = file + ".out";
  const auto r = test::run_cli("run " + file + " --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("the largest lambda a design of this space matches is 0.75"),
            std::string::npos)
      << r.err;
  const Json results = Json::parse(test::read_file(out + "/results.json"));
  ASSERT_TRUE(results.contains("no_solution"));
  EXPECT_NEAR(results["no_solution"]["feasible_lambda"][1].get<double>(), 0.75, 1e-9);
  const auto s = test::run_cli("search " + file);
  EXPECT_EQ(s.exit_code, 0) << s.err;
  EXPECT_TRUE(Json::parse(s.out).contains("no_solution"));
}

}  // namespace
}  // namespace limbmatch
