// report.html: every shipped job's report is written with its results, is
// well-formed, has every section and shows the numbers of results.json
// (tests/check_report.py); `limbmatch report DIR` rebuilds it byte for byte;
// headless Chromium draws every plot of it without a script error
// (tests/browser_report.py); a run of 1e5 solutions gives a small report.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "limbmatch/app/report.hpp"
#include "limbmatch/core/format.hpp"
#include "limbmatch/io/json_input.hpp"
#include "limbmatch/io/output_files.hpp"
#include "limbmatch/io/simulation_json.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

namespace fs = std::filesystem;
using test::read_file;
using test::run_cli;
using test::source_path;

// Under AddressSanitizer (test::kSanitized) a run is ten to twenty times
// slower, and Chromium is not what the sanitizers check: the browser test
// runs in the Release tree only, and the sanitized tree reports the three
// smallest shipped jobs.
using test::kSanitized;

std::string report_dir(const std::string& name) { return test::fresh_dir("report", name); }

int python(const std::string& script, const std::string& args) {
  const std::string cmd = "/usr/bin/python3 " + source_path(script) + " " + args;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}


class ShippedJobReport : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedJobReport, IsTrueToTheResultsAndDrawsInABrowser) {
  const std::string dir = report_dir(GetParam());
  const auto r = run_cli("run " + source_path("problems/" + GetParam()) + " --out " + dir + " --threads 2 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Part of the published set.
  const Json manifest = load_json_file(dir + "/manifest.json");
  EXPECT_TRUE(std::any_of(manifest["files"].begin(), manifest["files"].end(),
                          [](const Json& f) { return f["name"] == kReportName; }));
  EXPECT_TRUE(check_output_set(dir).empty());
  EXPECT_EQ(python("tests/check_report.py", dir), 0);
  EXPECT_LT(fs::file_size(dir + "/report.html"), 5u << 20);

  // Rebuilt from the directory: the same page, and the set still checks.
  const std::string written = read_file(dir + "/report.html");
  const auto again = run_cli("report " + dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_file(dir + "/report.html"), written);
  EXPECT_TRUE(check_output_set(dir).empty());

  if (!kSanitized) {
    const int browser = python("tests/browser_report.py", dir);
    if (browser == 77) GTEST_SKIP() << "no chromium (scripts/setup.sh installs it)";
    EXPECT_EQ(browser, 0);
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Problems, ShippedJobReport, ::testing::ValuesIn(test::shipped_jobs(true)),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.size() - 5);
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// The results directory of one small run, made once per test program.
const std::string& small_run() {
  static const std::string dir = [] {
    const std::string d = report_dir("small");
    const auto r = run_cli("run " + source_path("problems/sys_h_full.json") + " --out " + d + " --threads 2 --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return d;
  }();
  return dir;
}

TEST(Report, StaysSmallForAHundredThousandSolutions) {
  Json results = load_json_file(small_run() + "/results.json");
  const auto trajectories = read_report_trajectories(small_run(), results);
  // The sample as a run would report it with search.sample = 1e5, each
  // solution with what the report reads of it.
  Json& sample = results["search"]["sample"];
  const Json one = sample.at(0);
  sample = Json::array();
  for (int i = 0; i < 100000; ++i)
    sample.push_back({{"total_mass", one["total_mass"].get<double>() + 1e-5 * i},
                      {"mass_ratio", one["mass_ratio"]}, {"lambda", one["lambda"]}});
  results["search"]["solutions"] = 100000;
  const std::string html = report_html(results, trajectories);
  EXPECT_LT(html.size(), 5u << 20);
  // The solutions are thinned by stride to at most kReportMaxSolutionPoints
  // (inline CSV, a header line and a line each), drawn on a canvas, and the
  // plot's title says how many of how many it shows.
  std::size_t design_spaces = 0;
  for (const ReportFigure& f : report_figures(results, trajectories))
    if (f.name == "design_space") {
      ++design_spaces;
      const std::string csv = f.spec["layer"][0]["data"]["values"].get<std::string>();
      const auto solutions = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) - 1;
      EXPECT_LE(solutions, kReportMaxSolutionPoints);
      EXPECT_GE(solutions, kReportMaxSolutionPoints / 2);
      EXPECT_EQ(f.renderer, "canvas");
      EXPECT_NE(f.title.find(std::to_string(solutions) + " of the 100000 solutions"), std::string::npos) << f.title;
    }
  EXPECT_EQ(design_spaces, 1u);
  // The tables: the first page in the HTML, every row in the page's data.
  EXPECT_EQ(html.find("<tr hidden"), std::string::npos);
  fs::remove_all(small_run());
}

// A run that found nothing still gets its page: the reference drawn and
// plotted, every objective saying it found no design.
TEST(Report, ARunWithoutSolutionsShowsTheReference) {
  Json results = load_json_file(small_run() + "/results.json");
  std::vector<ReportTrajectory> trajectories;
  for (ReportTrajectory& t : read_report_trajectories(small_run(), results))
    if (t.design == "reference") trajectories.push_back(std::move(t));
  for (Json& b : results["best"]) b = {{"objective", b["objective"]}, {"found", false}};
  results["designs"] = Json::array();
  results["search"]["pareto"] = Json::array();
  results["search"]["sample"] = Json::array();
  results["search"]["solutions"] = 0;
  results["no_solution"] = {{"message", "no design matches the reference (lambda = 1); the largest "
                                        "lambda a design of this space matches is 0.75"}};
  const std::string html = report_html(results, trajectories);
  EXPECT_NE(html.find("no design matches"), std::string::npos);
  // Why, as the run worked it out.
  EXPECT_NE(html.find("the largest lambda a design of this space matches is 0.75"), std::string::npos);
  std::size_t legs = 0;
  for (std::size_t at = 0; (at = html.find("class=\"leg\"", at)) != std::string::npos; ++at) ++legs;
  EXPECT_EQ(legs, 1u);  // the reference alone
  std::vector<std::string> names;
  for (const ReportFigure& f : report_figures(results, trajectories)) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"trajectories_scenario0", "trajectories_scenario1", "swing",
                                             "design_space"}));
  fs::remove_all(small_run());
}

TEST(Report, FiguresAreWrittenAsSpecsAndSvgs) {
  const std::string out = report_dir("figures");
  const auto r = run_cli("report " + small_run() + " --figures " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json printed = Json::parse(r.out);
  ASSERT_GE(printed["figures"].size(), 3u);
  const bool node = std::system("command -v node >/dev/null 2>&1") == 0;
  EXPECT_EQ(printed.contains("svg_note"), !node) << r.out;
  for (const Json& f : printed["figures"]) {
    const Json spec = load_json_file(f["spec"].get<std::string>());
    EXPECT_TRUE(spec.contains("$schema")) << f;
    if (node) {
      const std::string svg = read_file(f["svg"].get<std::string>());
      EXPECT_EQ(svg.rfind("<svg", 0), 0u) << f;
      EXPECT_NE(svg.find("<path"), std::string::npos) << f;
    }
  }
  fs::remove_all(out);
  fs::remove_all(small_run());
}

TEST(Report, ADirectoryWithoutResultsIsBadInput) {
  const std::string dir = report_dir("empty");
  fs::create_directories(dir);
  const auto r = run_cli("report " + dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("results.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/report.html"));
  fs::remove_all(dir);
}

TEST(ReadSamplesCsv, ReadsBackWhatWriteSamplesCsvWrote) {
  const SimulationFile file = load_simulation_file(source_path("problems/sys_h_swing.json"));
  const SimResult run = simulate(file.limb, file.scenario, DynamicsPath::bodies);
  std::stringstream csv;
  write_samples_csv(csv, run.samples);
  const std::vector<Sample> back = read_samples_csv(csv);
  ASSERT_EQ(back.size(), run.samples.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    const Sample &a = run.samples[i], &b = back[i];
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.state.theta1, b.state.theta1);
    EXPECT_EQ(a.state.phi, b.state.phi);
    EXPECT_EQ(a.state.knee(), b.state.knee());
    EXPECT_EQ(a.state.phi_rate, b.state.phi_rate);
    EXPECT_EQ(a.forces.hip, b.forces.hip);
    EXPECT_EQ(a.forces.knee_link, b.forces.knee_link);
    EXPECT_EQ(a.foot, b.foot);
    EXPECT_EQ(a.energy, b.energy);
    EXPECT_EQ(a.locked, b.locked);
  }
}

// Every cell is format_number's text (the shortest that reads back), also at
// the longest such texts, signed zero and the values that are no numbers.
TEST(ReadSamplesCsv, EveryCellIsTheNumbersShortestText) {
  const double extremes[] = {-2.2250738585072014e-308, -1.7976931348623157e308, 4.9406564584124654e-324,
                             -0.0, 0.1 + 0.2, -std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN()};
  std::vector<Sample> samples;
  for (double x : extremes) {
    Sample s;
    s.t = s.state.theta1 = s.state.phi = s.state.theta1_rate = s.state.phi_rate = x;
    s.theta1_acc = s.phi_acc = s.energy = x;
    s.forces.hip = s.forces.knee = s.forces.hip_link = s.forces.knee_link = s.foot = Vec2(x, x);
    s.locked = std::signbit(x);
    samples.push_back(s);
  }
  std::stringstream csv;
  write_samples_csv(csv, samples);
  std::string line;
  std::getline(csv, line);  // the header
  for (const Sample& s : samples) {
    ASSERT_TRUE(std::getline(csv, line));
    std::string want;
    for (double x : {s.t, s.state.theta1, s.state.knee(), s.state.phi, s.state.theta1_rate,
                     s.state.knee_rate(), s.state.phi_rate, s.theta1_acc, s.knee_acc(), s.phi_acc,
                     s.energy, s.forces.hip.x(), s.forces.hip.y(), s.forces.knee.x(),
                     s.forces.knee.y(), s.forces.hip_link.x(), s.forces.hip_link.y(),
                     s.forces.knee_link.x(), s.forces.knee_link.y(), s.foot.x(), s.foot.y()})
      want += format_number(x) + ',';
    want += s.locked ? "1" : "0";
    EXPECT_EQ(line, want);
  }
  EXPECT_FALSE(std::getline(csv, line));
}

TEST(ReadSamplesCsv, NamesTheLineAndColumnThatDoNotRead) {
  std::stringstream csv;
  write_samples_csv(csv, {Sample{}, Sample{}});
  std::string text = csv.str();
  const std::size_t second = text.find('\n', text.find('\n') + 1) + 1;
  text.replace(second, 1, "x");  // the t of the second sample
  std::stringstream bad(text);
  try {
    read_samples_csv(bad);
    ADD_FAILURE() << "read a bad CSV";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3: column t"), std::string::npos) << e.what();
  }
  std::stringstream headless("t,hip\n0,0\n");
  EXPECT_THROW(read_samples_csv(headless), std::runtime_error);
}

}  // namespace
}  // namespace limbmatch
