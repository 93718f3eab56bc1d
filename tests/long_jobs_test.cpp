// Long jobs: the Pareto set capped (search.max_pareto, thinned evenly along
// total mass, every non-dominated design still counted) on a 1 mm grid, the
// same on any thread count, and the results of such a job kept small;
// progress per phase (monotone, from 0 to 1) and as JSON lines; the time
// estimate's structure (its calibration is benchmarks/estimate, timings are
// not asserted here); every subcommand's --help.
#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "limbmatch/app/run.hpp"
#include "limbmatch/io/json_input.hpp"
#include "limbmatch/search/search.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

// Sys H's kinematic space on a 1 mm position grid, each position variable
// narrowed to 4 cm around its Sys H value: 2.8 million points, about 2.7
// million solutions and some 1,500 non-dominated designs, searched in about
// a second on 2 threads.
SearchJob kinematic_1mm() {
  SearchJob job = test::load_search_job("problems/sys_h_kinematic.json");
  const double centre[2][2] = {{0.2, 0.2}, {0.1, 0.2}};
  DesignLink* links[2] = {&job.space.thigh, &job.space.shank};
  for (int l = 0; l < 2; ++l)
    for (int i = 0; i < 2; ++i) links[l]->free[i].position = {centre[l][i] - 0.02, centre[l][i] + 0.02};
  job.options.position_step = 0.001;
  job.options.threads = 2;
  job.refine_enabled = false;
  return job;
}

SearchSummary search_of(const SearchJob& job) {
  return search(job.space, job.target, job.match, job.options, job.objectives);
}

void expect_same(const std::vector<KeptDesign>& a, const std::vector<KeptDesign>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].index, b[i].index) << i;
    EXPECT_EQ(a[i].x, b[i].x) << i;
    EXPECT_EQ(a[i].total_mass, b[i].total_mass) << i;
    EXPECT_EQ(a[i].mass_ratio, b[i].mass_ratio) << i;
  }
}

TEST(ThinPareto, KeepsASmallSetWhole) {
  EXPECT_EQ(thin_pareto({1.0, 2.0, 3.0}, 3), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(thin_pareto({1.0, 2.0, 3.0}, 10), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_TRUE(thin_pareto({}, 5).empty());
}

TEST(ThinPareto, KeepsExactlyMaxFromLightestToHeaviest) {
  EXPECT_EQ(thin_pareto({1.0, 2.0, 3.0}, 1), (std::vector<std::size_t>{0}));
  // Evenly spaced masses: every other one.
  EXPECT_EQ(thin_pareto({0, 1, 2, 3, 4, 5, 6, 7, 8}, 5), (std::vector<std::size_t>{0, 2, 4, 6, 8}));
  // Crowded at the light end: the targets 0, 25, 50, 75, 100 each take the
  // first member at or above them not yet taken, leaving one for each target
  // still to come.
  const std::vector<double> m = {0, 1, 2, 3, 4, 5, 6, 50, 99, 100};
  // (25's first member, 50 at index 7, is left to 50, which needs it.)
  EXPECT_EQ(thin_pareto(m, 5), (std::vector<std::size_t>{0, 6, 7, 8, 9}));
}

TEST(ThinPareto, IndicesStrictlyIncreaseAndBothEndsAreKept) {
  std::vector<double> m;
  for (int i = 0; i < 1000; ++i) m.push_back(i < 900 ? 0.001 * i : 10.0 + i);  // a dense run
  for (std::size_t max : {2u, 3u, 7u, 200u, 999u}) {
    const auto keep = thin_pareto(m, max);
    ASSERT_EQ(keep.size(), max);
    EXPECT_EQ(keep.front(), 0u);
    EXPECT_EQ(keep.back(), m.size() - 1);
    for (std::size_t i = 1; i < keep.size(); ++i) EXPECT_LT(keep[i - 1], keep[i]) << max;
  }
}

// The capped set is the thinned full set, and pareto_count the full set's size.
TEST(MaxPareto, CapsA1mmParetoSetAndCountsEveryNonDominatedDesign) {
  SearchJob job = kinematic_1mm();
  job.options.max_pareto = 1000000;
  const SearchSummary whole = search_of(job);
  ASSERT_GT(whole.pareto.size(), 1000u);
  EXPECT_EQ(whole.pareto_count, whole.pareto.size());
  job.options.max_pareto = 200;
  const SearchSummary capped = search_of(job);
  EXPECT_EQ(capped.solutions, whole.solutions);
  EXPECT_EQ(capped.pareto_count, whole.pareto_count);
  ASSERT_EQ(capped.pareto.size(), 200u);
  std::vector<double> masses;
  for (const auto& d : whole.pareto) masses.push_back(d.total_mass);
  std::vector<KeptDesign> expected;
  for (std::size_t i : thin_pareto(masses, 200)) expected.push_back(whole.pareto[i]);
  expect_same(capped.pareto, expected);
  EXPECT_EQ(capped.pareto.front().total_mass, whole.pareto.front().total_mass);
  EXPECT_EQ(capped.pareto.back().total_mass, whole.pareto.back().total_mass);
  // Evenly along total mass: each member is the first at or above its
  // target, so no gap between neighbours exceeds the even spacing by more
  // than the widest gap of the full set.
  const double spacing = (masses.back() - masses.front()) / 199.0;
  double widest = 0.0;
  for (std::size_t i = 1; i < masses.size(); ++i) widest = std::max(widest, masses[i] - masses[i - 1]);
  for (std::size_t i = 1; i < capped.pareto.size(); ++i)
    EXPECT_LE(capped.pareto[i].total_mass - capped.pareto[i - 1].total_mass,
              spacing + widest + 1e-12) << i;
}

TEST(MaxPareto, TheCappedSetIsTheSameOnOneAndTwoThreads) {
  SearchJob job = kinematic_1mm();
  job.options.max_pareto = 50;
  job.options.threads = 1;
  const SearchSummary one = search_of(job);
  job.options.threads = 2;
  const SearchSummary two = search_of(job);
  EXPECT_EQ(one.pareto_count, two.pareto_count);
  EXPECT_EQ(one.solutions, two.solutions);
  expect_same(one.pareto, two.pareto);
  expect_same(one.sample, two.sample);
}

// A whole run of the 1 mm job: results.json stays well under 5 MB (without
// the cap it holds every one of the non-dominated designs, verified).
TEST(MaxPareto, A1mmRunWritesResultsUnder5MB) {
  Job job;
  job.source = "sys_h_kinematic_1mm";
  job.search = kinematic_1mm();
  job.verify.scenarios = default_verify_scenarios();
  job.verify.max_sample = 5;
  job.output.trajectories = false;
  const std::string dir = ::testing::TempDir() + "limbmatch_long_1mm_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  RunOptions options;
  options.output_dir = dir;
  const RunReport report = run_job(job, options);
  ASSERT_FALSE(report.cancelled);
  EXPECT_GT(report.summary.pareto_count, 1000u);
  EXPECT_EQ(report.summary.pareto.size(), 200u);
  const auto size = std::filesystem::file_size(dir + "/results.json");
  std::printf("[ results  ] 1 mm job: %llu non-dominated, 200 reported, results.json %.2f MB\n",
              static_cast<unsigned long long>(report.summary.pareto_count), size / 1e6);
  EXPECT_LT(size, 5u * 1000u * 1000u);
  const Json results = load_json_file(dir + "/results.json");
  EXPECT_EQ(results["search"]["pareto_count"].get<std::uint64_t>(), report.summary.pareto_count);
  EXPECT_EQ(results["search"]["pareto"].size(), 200u);
  std::filesystem::remove_all(dir);
}

// Every phase of a run reports 0 first and 1 last, never going backwards, in
// the order search, refine, verify, write.
TEST(Progress, EveryPhaseIsMonotoneFromZeroToOne) {
  Job job;
  job.source = "sys_h_kinematic.json";
  job.search = test::load_search_job("problems/sys_h_kinematic.json");
  job.search.options.position_step = 0.01;  // 1.4 million points: many progress calls
  job.verify.scenarios = default_verify_scenarios();
  job.verify.max_sample = 3;
  const std::string dir = ::testing::TempDir() + "limbmatch_progress_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> seen;
  RunOptions options;
  options.output_dir = dir;
  options.threads = 2;
  options.progress = [&](const std::string& phase, double f) {
    if (order.empty() || order.back() != phase) order.push_back(phase);
    seen[phase].push_back(f);
  };
  const RunReport report = run_job(job, options);
  ASSERT_FALSE(report.cancelled);
  EXPECT_EQ(order, (std::vector<std::string>{"search", "refine", "verify", "write"}));
  for (const auto& [phase, fs] : seen) {
    ASSERT_GE(fs.size(), 2u) << phase;
    EXPECT_EQ(fs.front(), 0.0) << phase;
    EXPECT_EQ(fs.back(), 1.0) << phase;
    for (std::size_t i = 1; i < fs.size(); ++i) EXPECT_LE(fs[i - 1], fs[i]) << phase << " " << i;
    for (double f : fs) EXPECT_TRUE(f >= 0.0 && f <= 1.0) << phase;
  }
  EXPECT_GT(seen["search"].size(), 10u);  // reported along the way, not only at the ends
  std::filesystem::remove_all(dir);
}

// The search alone, on both methods and two threads: monotone, ending at 1.
TEST(Progress, SearchFractionsAreMonotoneAndReachOne) {
  for (const char* file : {"problems/sys_h_kinematic.json", "problems/sys_h_kinematic_grid.json"}) {
    SearchJob job = test::load_search_job(file);
    job.options.threads = 2;
    std::vector<double> fs;
    ProgressCallback sink = [&](double f) { fs.push_back(f); };
    const SearchSummary s =
        search(job.space, job.target, job.match, job.options, job.objectives, &sink);
    ASSERT_FALSE(fs.empty()) << file;
    EXPECT_EQ(fs.back(), 1.0) << file;
    for (std::size_t i = 1; i < fs.size(); ++i) EXPECT_LE(fs[i - 1], fs[i]) << file << " " << i;
    EXPECT_GT(s.solutions, 0u);
  }
}

// `--progress json`: every stderr line is a JSON object with the phase, the
// fraction, the seconds elapsed in the phase and the seconds left (null
// while unknown); each phase's last line says 1.
TEST(Progress, JsonLinesParse) {
  for (const char* command : {"search", "run"}) {
    const std::string dir = ::testing::TempDir() + "limbmatch_progress_json_" + std::to_string(::getpid());
    std::filesystem::remove_all(dir);
    std::string args = std::string(command) + " " +
                       test::source_path("problems/sys_h_kinematic.json") +
                       " --threads 2 --progress json";
    if (std::string(command) == "run") args += " --quiet --out " + dir;
    const test::CommandResult r = test::run_cli(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::istringstream lines(r.err);
    std::string line;
    std::map<std::string, double> last;
    std::size_t n = 0;
    while (std::getline(lines, line)) {
      ++n;
      const Json j = Json::parse(line);  // throws (fails the test) on anything else
      ASSERT_TRUE(j.is_object()) << line;
      for (const char* key : {"phase", "fraction", "elapsed", "eta", "run_elapsed"})
        EXPECT_TRUE(j.contains(key)) << key << " in " << line;
      const double f = j["fraction"].get<double>();
      EXPECT_TRUE(f >= 0.0 && f <= 1.0) << line;
      EXPECT_GE(j["elapsed"].get<double>(), 0.0) << line;
      EXPECT_TRUE(j["eta"].is_null() || j["eta"].get<double>() >= 0.0) << line;
      const std::string phase = j["phase"].get<std::string>();
      if (last.count(phase)) {
        EXPECT_LE(last[phase], f) << line;
      }
      last[phase] = f;
    }
    EXPECT_GE(n, 2u) << command;
    EXPECT_TRUE(last.count("search")) << command;
    for (const auto& [phase, f] : last) EXPECT_EQ(f, 1.0) << command << " " << phase;
    if (std::string(command) == "run") {
      EXPECT_TRUE(last.count("write"));
    }
    std::filesystem::remove_all(dir);
  }
}

// The estimate's structure (not its accuracy, which is timing): positive,
// growing as the grid gets finer, shrinking with more threads, for both
// methods; the grid method's also grows with the tolerance.
TEST(Estimate, PositiveAndMonotone) {
  for (const char* file : {"problems/sys_h_kinematic.json", "problems/sys_h_kinematic_grid.json",
                           "problems/sys_h_full.json", "problems/sys_h_similar_socket.json"}) {
    SearchJob job = test::load_search_job(file);
    double previous = 0.0;
    for (double step : {0.1, 0.05, 0.02, 0.01, 0.005}) {
      job.options.position_step = step;
      const double one = estimated_search_seconds(job.space, job.target, job.match, job.options, 1);
      const double two = estimated_search_seconds(job.space, job.target, job.match, job.options, 2);
      EXPECT_GT(two, 0.0) << file << " " << step;
      EXPECT_LE(two, one) << file << " " << step;
      EXPECT_GE(one, previous) << file << " " << step;
      previous = one;
      const SearchWork w = search_work(job.space, job.match, job.options);
      EXPECT_GE(w.plan, 0.0);
      EXPECT_GE(w.visit, 0.0);
    }
  }
  SearchJob grid = test::load_search_job("problems/sys_h_kinematic_grid.json");
  const double loose = search_work(grid.space, grid.match, grid.options).visit;
  grid.options.tolerance /= 10.0;
  EXPECT_LT(search_work(grid.space, grid.match, grid.options).visit, loose);
}

// Each subcommand's --help: an example of it, the input it reads, its exit codes.
TEST(Help, EverySubcommandShowsAnExampleItsInputAndExitCodes) {
  for (const char* sub : {"coeffs", "modes", "simulate", "search", "run", "validate"}) {
    const test::CommandResult r = test::run_cli(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    for (const std::string& words :
         {std::string("Example:\n  limbmatch ") + sub + " ", std::string("Input:\n"),
          std::string("Exit codes:\n"), std::string("0 success"), std::string("2 bad input")})
      EXPECT_NE(r.out.find(words), std::string::npos) << sub << ": no \"" << words << "\" in\n"
                                                      << r.out;
  }
}

}  // namespace
}  // namespace limbmatch
