// A run's files published as one set: staged, renamed into place with the
// manifest last; a cancellation or a write error while staging leaves the
// previous set untouched; what killed writers left is removed by the next.
#include "limbmatch/io/output_files.hpp"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "limbmatch/io/json_input.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

namespace fs = std::filesystem;

std::string set_dir(const std::string& name) { return test::fresh_dir("set", name); }

std::string publish_set(const std::string& dir, const std::string& tag,
                        const std::vector<std::string>& names) {
  OutputSet set(dir, new_run_id());
  for (const std::string& n : names) set.add(n, tag + " " + n + "\n");
  set.publish();
  return set.run_id();
}

bool has_staging(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(".limbmatch-staging.", 0) == 0) return true;
  return false;
}

TEST(OutputSet, PublishesEveryFileAndAManifestThatChecks) {
  const std::string dir = set_dir("publish");
  const std::string id = publish_set(dir, "first", {"a.csv", "results.json"});
  std::string read_id;
  EXPECT_TRUE(check_output_set(dir, &read_id).empty());
  EXPECT_EQ(read_id, id);
  EXPECT_EQ(test::read_file(dir + "/a.csv"), "first a.csv\n");
  const Json m = load_json_file(dir + "/manifest.json");
  ASSERT_EQ(m["files"].size(), 2u);
  EXPECT_EQ(m["files"][0]["name"], "a.csv");
  EXPECT_EQ(m["files"][0]["bytes"], 12);
  // CRC-32 as zlib computes it: crc32(b"first a.csv\n").
  EXPECT_EQ(m["files"][0]["crc32"], "10db5f69");
  EXPECT_FALSE(has_staging(dir));
  EXPECT_EQ(new_run_id().size(), 36u);
  EXPECT_NE(new_run_id(), new_run_id());
}

TEST(OutputSet, AFileOfAnotherRunIsFound) {
  const std::string dir = set_dir("mixed");
  publish_set(dir, "first", {"a.csv", "results.json"});
  std::ofstream(dir + "/a.csv") << "second a.csv\n";
  const auto problems = check_output_set(dir);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("a.csv: differs from the manifest"), std::string::npos);
  fs::remove(dir + "/manifest.json");
  ASSERT_EQ(check_output_set(dir).size(), 1u);
  EXPECT_NE(check_output_set(dir)[0].find("no readable manifest.json"), std::string::npos);
}

TEST(OutputSet, ReplacesThePreviousSetsFilesAndKeepsOthers) {
  const std::string dir = set_dir("replace");
  publish_set(dir, "first", {"a.csv", "old_only.csv", "results.json"});
  std::ofstream(dir + "/notes.txt") << "mine\n";
  std::ofstream(dir + "/stale_trajectory.csv") << "t\n";
  OutputSet set(dir, new_run_id());
  set.add("a.csv", std::string("second\n"));
  set.add("results.json", std::string("{}\n"));
  const auto files = set.publish([](const std::string& n) { return n.rfind("stale_", 0) == 0; });
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(fs::path(files.back()).filename(), "manifest.json");
  EXPECT_TRUE(check_output_set(dir).empty());
  EXPECT_FALSE(fs::exists(dir + "/old_only.csv"));         // the previous manifest's
  EXPECT_FALSE(fs::exists(dir + "/stale_trajectory.csv"));  // the caller's rule
  EXPECT_EQ(test::read_file(dir + "/notes.txt"), "mine\n");
}

// A cancellation while staging, at any point: the previous set stays whole
// and nothing of the new one is left.
TEST(OutputSet, CancelledWhileStagingKeepsThePreviousSet) {
  const std::string dir = set_dir("cancel");
  const std::string first = publish_set(dir, "first", {"a.csv", "results.json"});
  for (int when : {0, 1, 2, 3}) {
    Cancellation cancel;
    {
      OutputSet set(dir, new_run_id(), &cancel);
      try {
        if (when == 0) cancel.request();
        set.add("a.csv", [&](std::ostream& os) {
          // Past the 1 MiB poll: the request stops the file midway.
          for (int i = 0; i < 40000; ++i) {
            if (when == 1 && i == 1000) cancel.request();
            os << "0123456789012345678901234567890123456789\n";
          }
        });
        if (when == 2) cancel.request();
        set.add("results.json", std::string("{}\n"));
        if (when == 3) cancel.request();
        set.publish();
        ADD_FAILURE() << "published despite the request (" << when << ")";
      } catch (const WriteCancelled&) {
      }
    }
    std::string id;
    EXPECT_TRUE(check_output_set(dir, &id).empty()) << when;
    EXPECT_EQ(id, first) << when;
    EXPECT_EQ(test::read_file(dir + "/a.csv"), "first a.csv\n") << when;
    EXPECT_FALSE(has_staging(dir)) << when;
  }
}

// A write that fails (here a file-size limit, as a full disk would) throws
// with the reason, and the previous set stays whole.
TEST(OutputSet, AFailedWriteKeepsThePreviousSet) {
  const std::string dir = set_dir("full");
  const std::string first = publish_set(dir, "first", {"a.csv", "results.json"});
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{1 << 16, 1 << 16};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      OutputSet set(dir, new_run_id());
      set.add("a.csv", std::string(1 << 20, 'x'));
      set.publish();
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      std::_Exit(what.find("cannot write") != std::string::npos &&
                         what.find("File too large") != std::string::npos
                     ? 3
                     : 4);
    }
    std::_Exit(5);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  std::string id;
  EXPECT_TRUE(check_output_set(dir, &id).empty());
  EXPECT_EQ(id, first);
  EXPECT_FALSE(has_staging(dir));
}

// What a killed writer left (a temporary, a staging directory) goes with the
// next set; a living writer's stays.
TEST(OutputSet, RemovesWhatKilledWritersLeft) {
  const std::string dir = set_dir("stale");
  fs::create_directories(dir);
  int dead = 4194000;  // a pid no process has
  while (::kill(dead, 0) == 0 || errno != ESRCH) --dead;
  const std::string staging = dir + "/.limbmatch-staging." + std::to_string(dead);
  fs::create_directories(staging);
  std::ofstream(staging + "/results.json") << "half";
  std::ofstream(dir + "/designs.csv.tmp." + std::to_string(dead)) << "half";
  const std::string living = dir + "/.limbmatch-staging.1";  // init runs
  fs::create_directories(living);
  publish_set(dir, "next", {"results.json"});
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_FALSE(fs::exists(dir + "/designs.csv.tmp." + std::to_string(dead)));
  EXPECT_TRUE(fs::exists(living));
  EXPECT_TRUE(check_output_set(dir).empty());
}

}  // namespace
}  // namespace limbmatch
