// `limbmatch run` and `limbmatch validate` end to end: every shipped job runs
// and writes a results document that conforms to its schema; bad jobs are
// refused with a path-named message, exit code 2 and no output; an interrupted
// run exits non-zero and leaves nothing behind.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "limbmatch/io/json_input.hpp"
#include "limbmatch/io/output_files.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

namespace fs = std::filesystem;
using test::run_cli;
using test::source_path;

std::string run_dir(const std::string& name) { return test::fresh_dir("run", name); }

int validate_with_schema(const std::string& schema, const std::string& instance) {
  const std::string cmd = "/usr/bin/python3 " + source_path("tests/validate_json.py") + " " +
                          source_path(schema) + " " + instance + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}


class ShippedJob : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedJob, RunsAndWritesConformingResults) {
  const std::string job = source_path("problems/" + GetParam());
  const std::string dir = run_dir(GetParam());
  const auto r = run_cli("run " + job + " --out " + dir + " --threads 2 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir + "/results.json"));
  EXPECT_EQ(validate_with_schema("schema/results.schema.json", dir + "/results.json"), 0);
  const Json res = load_json_file(dir + "/results.json");
  EXPECT_EQ(res["limbmatch_results"], 1);
  EXPECT_FALSE(res["interrupted"].get<bool>());
  EXPECT_GT(res["search"]["solutions"].get<double>(), 0) << GetParam();
  // Exact (eliminate) designs verify: they match to round-off, so their
  // simulated motion agrees with the reference's to 1e-8 rad.
  const bool exact = res["job"]["search"]["method"] == "eliminate";
  std::size_t verified = 0;
  for (const auto& d : res["designs"]) {
    ASSERT_TRUE(d.contains("verification")) << d.dump();
    if (d["verification"]["verified"].get<bool>()) ++verified;
    else if (exact && d["origin"] == "grid") ADD_FAILURE() << GetParam() << ": " << d.dump();
  }
  EXPECT_GT(verified, 0u);
  EXPECT_TRUE(fs::exists(dir + "/designs.csv"));
  EXPECT_TRUE(fs::exists(dir + "/trajectory_reference_scenario0.csv"));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  // No reported value outside its range: masses and position variables in
  // their ranges, absolute positions on their links (exactly: values within
  // the tie tolerance are reported snapped onto the bound).
  auto within_bounds = [&](const Json& d, const std::string& where) {
    for (const char* link : {"thigh", "shank"}) {
      const Json& l = res["job"]["design"][link];
      const double length = l["length"].get<double>();
      for (const Json& fm : l["free"]) {
        const std::string name = fm["name"].get<std::string>();
        const double m = d["variables"][name].get<double>();
        EXPECT_TRUE(m >= fm["mass"][0].get<double>() && m <= fm["mass"][1].get<double>())
            << GetParam() << " " << where << " " << name << " = " << m;
        const double p = d["positions"][name].get<double>();
        EXPECT_TRUE(p >= 0.0 && p <= length) << GetParam() << " " << where << " " << name << " at " << p;
        const Json& range = fm.contains("offset") ? fm["offset"] : fm["position"];
        for (const auto& [key, v] : d["variables"].items())
          if (key != name && key.size() > 1 && name.size() > 1 && key[0] == 'l' &&
              key.substr(1) == name.substr(1)) {
            const double x = v.get<double>();
            EXPECT_TRUE(x >= range[0].get<double>() && x <= range[1].get<double>())
                << GetParam() << " " << where << " " << key << " = " << x;
          }
      }
    }
  };
  for (const auto& d : res["designs"]) within_bounds(d, d["label"].get<std::string>());
  for (const auto& d : res["search"]["pareto"]) within_bounds(d, "pareto");
  // Pareto members are distinct designs.
  const Json& pareto = res["search"]["pareto"];
  for (std::size_t i = 1; i < pareto.size(); ++i)
    EXPECT_NE(pareto[i]["variables"], pareto[i - 1]["variables"]) << GetParam() << " pareto " << i;
  // One set: the manifest names every file, checks, and carries the run id.
  EXPECT_EQ(validate_with_schema("schema/manifest.schema.json", dir + "/manifest.json"), 0);
  std::string run_id;
  EXPECT_TRUE(check_output_set(dir, &run_id).empty());
  EXPECT_EQ(run_id, res["run_id"].get<std::string>());
  const Json manifest = load_json_file(dir + "/manifest.json");
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file() ? 1 : 0;
  EXPECT_EQ(manifest["files"].size() + 1, files);
  fs::remove_all(dir);
}

// Every shipped job; under AddressSanitizer all but the nearest sweep, whose
// ten budgets of some two thousand swings each would take minutes there
// (nearest_test runs the same pipeline on two budgets under the sanitizers).
std::vector<std::string> shipped_jobs_to_run() {
  std::vector<std::string> jobs = test::shipped_jobs();
  if (test::kSanitized) std::erase(jobs, std::string("sys_h_nearest_socket.json"));
  return jobs;
}

INSTANTIATE_TEST_SUITE_P(Problems, ShippedJob, ::testing::ValuesIn(shipped_jobs_to_run()),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.size() - 5);
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// The whole results document, timings and the thread count aside, is the
// same on 1 and on 2 threads.
TEST(RunCli, ResultsDoNotDependOnTheThreadCount) {
  auto strip = [](Json r) {
    r.erase("seconds");
    r.erase("run_id");
    r.erase("threads_requested");
    r.erase("threads_used");
    r["search"].erase("seconds");
    for (auto& d : r["designs"])
      if (d.contains("solver")) d["solver"].erase("seconds");
    for (auto& u : r["unconverged_refinements"]) u.erase("seconds");
    return r;
  };
  const std::string job = source_path("problems/sys_h_similar_socket.json");
  Json results[2];
  for (int threads : {1, 2}) {
    const std::string dir = run_dir("threads" + std::to_string(threads));
    const auto r = run_cli("run " + job + " --out " + dir + " --quiet --threads " +
                           std::to_string(threads));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    results[threads - 1] = strip(load_json_file(dir + "/results.json"));
    fs::remove_all(dir);
  }
  EXPECT_EQ(results[0]["designs"].size(), results[1]["designs"].size());
  EXPECT_TRUE(results[0] == results[1]);
}

TEST(RunCli, ReplacesAnEarlierRunsTrajectoriesAndKeepsOtherFiles) {
  const std::string dir = run_dir("rerun");
  fs::create_directories(dir);
  std::ofstream(dir + "/trajectory_gone_scenario7.csv") << "t\n";
  std::ofstream(dir + "/notes.txt") << "mine\n";
  const auto r = run_cli("run " + source_path("problems/sys_h_full.json") + " --out " + dir + "/ --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/trajectory_gone_scenario7.csv"));
  EXPECT_TRUE(fs::exists(dir + "/notes.txt"));
  EXPECT_TRUE(fs::exists(dir + "/trajectory_reference_scenario0.csv"));
  fs::remove_all(dir);
}

TEST(RunCli, ValidatePrintsTheGridSize) {
  const auto r = run_cli("validate " + source_path("problems/sys_h_kinematic.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_GT(j["grid_points"].get<double>(), 0);
}

// A Sys H job with `edit` applied to its JSON.
std::string sys_h_job_with(const std::function<void(Json&)>& edit, const std::string& name) {
  Json doc = load_json_file(source_path("problems/sys_h_kinematic.json"));
  edit(doc);
  return test::write_temp(name + ".json", doc.dump());
}

struct BadJob {
  std::string name;
  std::function<void(Json&)> edit;
  std::string expected;  // substring of stderr
};

void PrintTo(const BadJob& b, std::ostream* os) { *os << b.name; }

class RunCliBadJob : public ::testing::TestWithParam<BadJob> {};

TEST_P(RunCliBadJob, RefusedWithPathExitTwoAndNoOutput) {
  const BadJob& c = GetParam();
  const std::string job = sys_h_job_with(c.edit, c.name);
  const std::string dir = run_dir(c.name);
  for (const std::string& cmd : {"run " + job + " --out " + dir, "validate " + job}) {
    const auto r = run_cli(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
    EXPECT_EQ(r.out, "") << cmd;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir)) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, RunCliBadJob,
    ::testing::Values(
        BadJob{"unknown_key", [](Json& j) { j["serch"] = 1; }, "serch: unknown field"},
        BadJob{"wrong_type", [](Json& j) { j["search"]["position_step"] = "fine"; },
               "search.position_step: must be a number"},
        BadJob{"inverted_range",
               [](Json& j) { j["design"]["thigh"]["free"][0]["mass"] = {5.0, 1.0}; },
               "design.thigh.free[0].mass"},
        BadJob{"empty_range",
               [](Json& j) { j["design"]["shank"]["free"][1]["offset"] = Json::array(); },
               "design.shank.free[1].offset"},
        BadJob{"unreachable",
               [](Json& j) {
                 for (auto& fm : j["design"]["shank"]["free"]) fm["mass"] = {0.0, 0.1};
               },
               "cannot reach"},
        BadJob{"length_mismatch", [](Json& j) { j["design"]["thigh"]["length"] = 0.55; },
               "design.thigh.length"},
        BadJob{"bad_match", [](Json& j) { j["match"] = "approximate"; }, "match"},
        BadJob{"bad_scenario", [](Json& j) { j["verify"] = {{"scenarios", {{{"duration", -1.0}}}}}; },
               "verify.scenarios[0].duration"}),
    [](const auto& info) { return info.param.name; });

TEST(RunCli, RefusesAHugeGridUnlessForced) {
  const std::string job = sys_h_job_with(
      [](Json& j) {
        j["search"]["position_step"] = 0.0001;
        j["search"]["max_points"] = 1e6;
      },
      "huge");
  const std::string dir = run_dir("huge");
  const auto r = run_cli("run " + job + " --out " + dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("max_points"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir));
}

// Once found only after search, refinement and verification (exit 1): an
// unusable --out is refused before any work, exit 2, nothing written.
TEST(RunCli, UnusableOutIsRefusedBeforeTheSearch) {
  const std::string job = source_path("problems/sys_h_kinematic.json");
  const std::string file = test::write_temp("out_is_a_file", "keep me");
  auto r = run_cli("run " + job + " --out " + file + " --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(file + ": exists and is not a directory"), std::string::npos) << r.err;
  EXPECT_EQ(test::read_file(file), "keep me");
  r = run_cli("run " + job + " --out /proc/limbmatch_results --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/proc/limbmatch_results: cannot be written in /proc"), std::string::npos)
      << r.err;
  // Refused in the validate phase: no search ran, so no progress or timing.
  EXPECT_EQ(r.err.find("solutions"), std::string::npos) << r.err;
}

// Once left for good: a run killed (SIGKILL) while writing leaves its
// `NAME.tmp.PID`; the next run into the directory removes it, and keeps a
// temporary whose writer still runs.
TEST(RunCli, StaleTemporariesOfAKilledRunAreRemovedByTheNext) {
  const std::string dir = run_dir("stale");
  fs::create_directories(dir);
  // A pid no process has: the largest kill() says does not exist.
  int dead = 4194000;
  while (::kill(dead, 0) == 0 || errno != ESRCH) --dead;
  const std::string stale = dir + "/results.json.tmp." + std::to_string(dead);
  const std::string live = dir + "/designs.csv.tmp." + std::to_string(::getpid());
  std::ofstream(stale) << "half a document";
  std::ofstream(live) << "being written";
  const auto r = run_cli("run " + source_path("problems/sys_h_full.json") + " --out " + dir +
                         " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(dir + "/results.json"));
}

// Starts `limbmatch ARGS` (stderr to `log`), sends SIGINT after `delay` and
// waits at most 10 s for it to exit (then kills it). Returns the wait status
// and the seconds from the signal to the exit (negative if it was killed).
struct Interrupted {
  int status = 0;
  double seconds = -1.0;
};

// Starts `limbmatch ARGS`, its stderr to `log` and stdout to `log`.out.
pid_t start_cli(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    std::freopen((log + ".out").c_str(), "w", stdout);
    std::vector<char*> argv{const_cast<char*>(LIMBMATCH_CLI)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(LIMBMATCH_CLI, argv.data());
    std::_Exit(127);
  }
  return pid;
}

// Waits (at most 10 s) until `pid` catches SIGINT, read from the kernel's
// /proc/PID/status: a SIGINT sent while the program still loads, before it
// installs its handler, kills it by the default action, which says nothing
// of the program (it happened under AddressSanitizer on a loaded machine).
void wait_until_catching_sigint(pid_t pid) {
  const std::string status = "/proc/" + std::to_string(pid) + "/status";
  for (int i = 0; i < 10000; ++i) {
    std::ifstream in(status);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("State:", 0) == 0 && line.find('Z') != std::string::npos) return;  // exited
      if (line.rfind("SigCgt:", 0) == 0 &&
          (std::stoull(line.substr(7), nullptr, 16) & (1ull << (SIGINT - 1))) != 0)
        return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

// The delay counts from the moment the program catches SIGINT.
Interrupted interrupt_after(const std::vector<std::string>& args, std::chrono::milliseconds delay,
                            const std::string& log) {
  const pid_t pid = start_cli(args, log);
  if (pid < 0) return {};
  wait_until_catching_sigint(pid);
  std::this_thread::sleep_for(delay);
  const auto sent = std::chrono::steady_clock::now();
  ::kill(pid, SIGINT);
  Interrupted r;
  for (int i = 0; i < 2000; ++i) {  // up to 10 s
    if (::waitpid(pid, &r.status, WNOHANG) == pid) {
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &r.status, 0);
  return r;
}

// Ctrl-C stops a run within a fraction of a second whatever it is doing
// (the library's target is 0.1 s of work; the bound leaves room for a
// loaded machine and the process's exit), exits 1, says what finished and
// writes nothing.
void expect_prompt_interrupt(const std::string& name, const std::vector<std::string>& args,
                             std::chrono::milliseconds delay, const std::string& finished) {
  const std::string log = run_dir(name) + ".log";
  const Interrupted r = interrupt_after(args, delay, log);
  ASSERT_GE(r.seconds, 0.0) << name << ": did not stop within 10 s of SIGINT";
  std::printf("[ latency  ] SIGINT to exit, %-12s %.3f s\n", name.c_str(), r.seconds);
  EXPECT_LT(r.seconds, 2.0) << name;
  ASSERT_TRUE(WIFEXITED(r.status)) << name;
  EXPECT_EQ(WEXITSTATUS(r.status), 1) << name;
  const std::string err = test::read_file(log);
  EXPECT_NE(err.find("interrupted; finished: " + finished), std::string::npos) << err;
  EXPECT_EQ(test::read_file(log + ".out"), "") << name;
}

TEST(RunCli, InterruptedRunExitsNonZeroAndWritesNothing) {
  // Thousands of designs to verify on long swings (tens of seconds of work):
  // interrupted after a second, during the verification.
  const std::string job = sys_h_job_with(
      [](Json& j) {
        j["search"] = {{"method", "eliminate"}, {"position_step", 0.01}, {"sample", 5000}};
        j["refine"] = {{"enabled", false}};
        Json swing = {{"initial", {{"hip", -0.349066}, {"knee", 0.698132}, {"hip_rate", 0.5}}},
                      {"duration", 30.0}};
        j["verify"] = {{"max_sample", 5000}, {"scenarios", {swing, swing}}};
      },
      "long");
  const std::string dir = run_dir("long");
  expect_prompt_interrupt("verification", {"run", job, "--out", dir, "--quiet"},
                          std::chrono::milliseconds(1000), "search; no results written");
  EXPECT_FALSE(fs::exists(dir));
}

TEST(RunCli, InterruptedSearchPhaseExitsPromptly) {
  // A grid far too fine to finish: interrupted while it is planned.
  const std::string job = sys_h_job_with(
      [](Json& j) {
        j["search"] = {{"method", "grid"}, {"position_step", 0.0005}, {"mass_step", 0.1}};
      },
      "endless");
  const std::string dir = run_dir("endless");
  expect_prompt_interrupt("search", {"run", job, "--out", dir, "--quiet", "--force"},
                          std::chrono::milliseconds(500), "nothing; no results written");
  EXPECT_FALSE(fs::exists(dir));
  // `limbmatch search` stops the same way and prints nothing.
  expect_prompt_interrupt("search-cmd", {"search", job, "--force"}, std::chrono::milliseconds(500),
                          "nothing; nothing printed");
}

// Under AddressSanitizer the signal trials below take fewer samples of the
// moments (test::kSanitized).
using test::kSanitized;

// A design job whose write phase is a good part of its run: fine-sampled
// trajectories of every objective's best design.
std::string job_with_large_trajectories() {
  return sys_h_job_with(
      [](Json& j) {
        Json swing = {{"initial", {{"hip", -0.349066}, {"knee", 0.698132}, {"hip_rate", 0.5}}},
                      {"duration", 1.0},
                      {"sample_interval", 2e-4}};
        j["verify"] = {{"scenarios", {swing, swing}}};
      },
      "large_trajectories");
}

std::string staging_left(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(".limbmatch-staging.", 0) == 0 || n.find(".tmp.") != std::string::npos) return n;
  }
  return "";
}

// SIGKILL at moments spread over a run, most in its write phase: the
// directory holds either a whole set (the previous run's or the new one's,
// its manifest checking) or, killed while publishing, no manifest at all:
// never a manifest over files of two runs. The next run cleans up.
TEST(RunCli, KilledAnyTimeNeverLeavesTwoRunsFilesAsOneSet) {
  const std::string job = job_with_large_trajectories();
  const std::string dir = run_dir("killed");
  const auto first = run_cli("run " + job + " --out " + dir + " --quiet");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  std::string previous;
  ASSERT_TRUE(check_output_set(dir, &previous).empty());
  // How long a run takes here, to spread the kills over it.
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_cli("run " + job + " --out " + dir + " --quiet").exit_code, 0);
  const double run_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(check_output_set(dir, &previous).empty());
  int whole_previous = 0, whole_new = 0, no_manifest = 0;
  constexpr int kTrials = kSanitized ? 4 : 12;
  for (int i = 0; i < kTrials; ++i) {
    const pid_t pid = start_cli({"run", job, "--out", dir, "--quiet"}, dir + ".log");
    ASSERT_GT(pid, 0);
    const double at = run_seconds * (0.3 + 0.75 * i / (kTrials - 1));
    std::this_thread::sleep_for(std::chrono::duration<double>(at));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    std::string id;
    const auto problems = check_output_set(dir, &id);
    if (!fs::exists(dir + "/manifest.json")) {
      ++no_manifest;
    } else {
      EXPECT_TRUE(problems.empty()) << "kill at " << at << " s: " << problems.front();
      if (id == previous) ++whole_previous;
      else ++whole_new;
      previous = id;
    }
  }
  std::printf("[ kills    ] %d SIGKILLs over a %.2f s run: %d previous set whole, %d new set whole, "
              "%d no manifest\n",
              kTrials, run_seconds, whole_previous, whole_new, no_manifest);
  const auto last = run_cli("run " + job + " --out " + dir + " --quiet");
  ASSERT_EQ(last.exit_code, 0) << last.err;
  EXPECT_TRUE(check_output_set(dir).empty());
  EXPECT_EQ(staging_left(dir), "");
}

// SIGINT at moments spread over a run: exit 1 and the previous set whole,
// or (the signal came while publishing, or after) exit 0 and the new set
// whole, with a word on stderr when it came while publishing.
TEST(RunCli, InterruptedWhileWritingCompletesTheSetOrKeepsThePreviousOne) {
  const std::string job = job_with_large_trajectories();
  const std::string dir = run_dir("interrupted_writing");
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_cli("run " + job + " --out " + dir + " --quiet").exit_code, 0);
  const double run_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int kept = 0, completed = 0;
  constexpr int kTrials = kSanitized ? 4 : 10;
  for (int i = 0; i < kTrials; ++i) {
    std::string previous;
    ASSERT_TRUE(check_output_set(dir, &previous).empty());
    const double at = run_seconds * (0.3 + 0.75 * i / (kTrials - 1));
    const Interrupted r = interrupt_after({"run", job, "--out", dir, "--quiet"},
                                          std::chrono::milliseconds(int(1000 * at)), dir + ".log");
    ASSERT_GE(r.seconds, 0.0) << "did not stop within 10 s of SIGINT";
    ASSERT_TRUE(WIFEXITED(r.status));
    std::string id;
    EXPECT_TRUE(check_output_set(dir, &id).empty());
    EXPECT_EQ(staging_left(dir), "");
    if (WEXITSTATUS(r.status) == 1) {
      ++kept;
      EXPECT_EQ(id, previous);
      EXPECT_NE(test::read_file(dir + ".log").find("keeps what it held"), std::string::npos);
    } else {
      ++completed;
      EXPECT_EQ(WEXITSTATUS(r.status), 0);
      EXPECT_NE(id, previous);
    }
  }
  std::printf("[ SIGINTs  ] %d over a %.2f s run: %d kept the previous set, %d completed the new one\n",
              kTrials, run_seconds, kept, completed);
}

}  // namespace
}  // namespace limbmatch
