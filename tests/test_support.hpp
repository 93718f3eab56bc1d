// Shared fixtures of the test suite: the papers' limbs, random states, and a
// runner for the command-line program.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "limbmatch/model/limb.hpp"

namespace limbmatch::test {

// Whether this test program runs under AddressSanitizer, where a run is
// ten to twenty times slower: tests of processes, signals and services
// then take fewer or smaller cases (the sanitizers do not change what they test).
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

// An empty path under the test temporary directory, unique to this process:
// TMP/limbmatch_<kind>_<pid>_<name> (removed if a previous run left it).
inline std::string fresh_dir(const std::string& kind, const std::string& name) {
  const std::string dir = ::testing::TempDir() + "limbmatch_" + kind + "_" +
                          std::to_string(::getpid()) + "_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

inline std::string source_path(const std::string& relative) {
  return std::string(LIMBMATCH_SOURCE_DIR) + "/" + relative;
}

// Dantchev et al. 2025, Table 1 (inertia about the proximal joint).
inline Limb dantchev_table1() {
  Limb limb;
  limb.thigh = {0.51, {}, {segment_from_proximal_inertia(11.0, 0.211, 0.632142)}};
  limb.shank = {0.372, {}, {segment_from_proximal_inertia(3.3, 0.166, 0.11243)}};
  return limb;
}


struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `limbmatch ARGS` through the shell, capturing stdout and stderr.
inline CommandResult run_cli(const std::string& args) {
  static int counter = 0;
  const std::string base = ::testing::TempDir() + "limbmatch_cli_" +
                           std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string cmd = std::string(LIMBMATCH_CLI) + " " + args + " >" + base + ".out 2>" +
                          base + ".err </dev/null";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(base + ".out");
  r.err = read_file(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

// Writes `text` to a fresh temporary file and returns its path.
inline std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

}  // namespace limbmatch::test

#include "limbmatch/model/coefficients.hpp"

namespace limbmatch::test {

// Two point masses at r1 < r2 with first moment S and second moment J:
// m1 r1 + m2 r2 = S, m1 r1^2 + m2 r2^2 = J.
inline std::vector<PointMass> two_masses(double S, double J, double r1, double r2) {
  const double m2 = (J - S * r1) / (r2 * (r2 - r1));
  const double m1 = (S - m2 * r2) / r1;
  return {{m1, r1}, {m2, r2}};
}

// A two-masses-per-link limb with the kinematic coefficients (a, b, d, e, f, h)
// of `target` and link lengths l1, l2, its masses at the given positions.
// (Masses may come out negative for unlucky positions: check before use.)
inline Limb kinematic_twin(const Coefficients& target, double l1, double l2, double t1,
                           double t2, double s1, double s2) {
  Limb limb;
  limb.shank = {l2, two_masses(target.d, target.a, s1, s2), {}};
  const double M2 = limb.shank.masses[0].mass + limb.shank.masses[1].mass;
  limb.thigh = {l1, two_masses(target.e - M2 * l1, target.f - M2 * l1 * l1, t1, t2), {}};
  return limb;
}

}  // namespace limbmatch::test

#include "limbmatch/io/search_json.hpp"

namespace limbmatch::test {

// The search part of a shipped design job (path relative to the source tree).
inline SearchJob load_search_job(const std::string& relative) {
  Diagnostics diag;
  SearchJob job = parse_search_job(load_json_file(source_path(relative)), diag);
  diag.throw_if_any(relative);
  return job;
}

}  // namespace limbmatch::test

#include "limbmatch/io/job.hpp"
#include "limbmatch/verify/verify.hpp"

namespace limbmatch::test {

// problems/sys_h_kinematic.json as a run's job, verified on the default
// scenarios with the search's threads.
inline Job sys_h_job() {
  Job job;
  job.source = "sys_h_kinematic.json";
  job.search = load_search_job("problems/sys_h_kinematic.json");
  job.verify.scenarios = default_verify_scenarios();
  job.verify.threads = job.search.options.threads;
  return job;
}

}  // namespace limbmatch::test

#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/io/simulation_json.hpp"

namespace limbmatch::test {

// Rasouli & Reed 2021, Table 1, as shipped (problems/sys_h.json).
inline Limb sys_h() { return load_limb_file(source_path("problems/sys_h.json")); }

// Sys H's swing from toe-off with the inelastic wall at 0.3 m, as shipped
// (problems/sys_h_swing.json); tests change what they study from there.
inline Scenario toe_off_scenario() {
  return load_simulation_file(source_path("problems/sys_h_swing.json")).scenario;
}

}  // namespace limbmatch::test

#include "limbmatch/core/input_error.hpp"

namespace limbmatch::test {

// Problems one per line, for failure messages.
inline std::string text(const std::vector<InputProblem>& ps) {
  std::string s;
  for (const auto& p : ps) s += p.path + ": " + p.reason + "\n";
  return s;
}

// Exactly one problem, at `path`, whose reason holds `words`.
inline ::testing::AssertionResult one_problem(const std::vector<InputProblem>& ps,
                                              const std::string& path, const std::string& words) {
  if (ps.size() == 1 && ps[0].path == path && ps[0].reason.find(words) != std::string::npos)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "expected one problem at " << path << " with \""
                                       << words << "\", got:\n" << text(ps);
}

}  // namespace limbmatch::test

#include "limbmatch/search/design_space.hpp"

namespace limbmatch::test {

// The problems an InputError carries, or a failure if none was thrown (or it
// named another source).
template <class F>
std::vector<InputProblem> refused(F call, const std::string& source) {
  try {
    call();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), source) << e.what();
    return e.problems();
  }
  ADD_FAILURE() << source << " accepted invalid input";
  return {};
}

// Paper 2's Sys H design space (problems/sys_h_kinematic.json), built in C++:
// two free masses per link, the second placed from the first.
inline DesignSpace sys_h_space() {
  DesignSpace s;
  s.thigh.length = s.thigh.fixed.length = 0.6;
  s.shank.length = s.shank.fixed.length = 0.5;
  s.thigh.free = {{"m1a", {0, 8}, {0, 0.4}, PositionAnchor::joint},
                  {"m1b", {0, 7}, {0, 0.4}, PositionAnchor::previous}};
  s.shank.free = {{"m2a", {0, 4}, {0, 0.2}, PositionAnchor::joint},
                  {"m2b", {0, 3}, {0, 0.4}, PositionAnchor::previous}};
  return s;
}

// Sys H's coefficients: the target of the searches on that space.
inline const Coefficients kTarget = coefficients(sys_h());

}  // namespace limbmatch::test

#include <algorithm>

#include "limbmatch/io/json_input.hpp"

namespace limbmatch::test {

// The shipped design jobs (problems/*.json that have a design), by file
// name, sorted. With `smallest_when_sanitized`, under AddressSanitizer only
// the three smallest: tests that run every job end to end take them there,
// since each run is some twenty times slower and the code paths are the same.
inline std::vector<std::string> shipped_jobs(bool smallest_when_sanitized = false) {
  std::vector<std::string> jobs;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("problems"))) {
    if (entry.path().extension() != ".json") continue;
    const Json doc = load_json_file(entry.path().string());
    if (doc.is_object() && doc.contains("design")) jobs.push_back(entry.path().filename().string());
  }
  std::sort(jobs.begin(), jobs.end());
  if (smallest_when_sanitized && kSanitized)
    std::erase_if(jobs, [](const std::string& name) {
      return name != "sys_h_full.json" && name != "sys_h_kinematic.json" &&
             name != "sys_h_kinematic_grid.json";
    });
  return jobs;
}

}  // namespace limbmatch::test
