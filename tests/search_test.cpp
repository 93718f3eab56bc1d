// Pinned solution counts of every search job shipped under problems/, each
// also recomputed by the brute force where its size allows. A new job under
// problems/ fails here until its count is pinned.
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "brute_force.hpp"
#include "limbmatch/search/count.hpp"
#include "limbmatch/search/search.hpp"
#include "limbmatch/io/search_json.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

struct Pinned {
  std::uint64_t solutions;
  std::uint64_t points;
};

// Counted once, checked by the brute force below (kinematic) and by the
// on-grid subset test in enumerate_test (full).
const std::map<std::string, Pinned> kPinned = {
    {"sys_h_kinematic.json", {469, 3645}},
    {"sys_h_full.json", {24, 45}},
    {"sys_h_kinematic_grid.json", {3721, 26643204045}},
    {"sys_h_similar_socket.json", {13531, 275625}},
    {"sys_h_nearest_socket.json", {13531, 275625}},  // searched as similar, lambda in [0.3, 1]
    {"transfemoral_winter.json", {3335, 234256}},
    {"transfemoral_amputation.json", {2926, 182505}},
    {"dantchev_two_mass_prosthesis.json", {154250, 3904576}},
    {"dantchev_cone_socket.json", {7438, 244036}},  // cones fixed on the thigh
};

// Under AddressSanitizer the three smallest jobs: the code paths are the
// same, and the largest would take minutes there.
TEST(SearchRegression, EveryShippedJobHasItsPinnedCount) {
  const auto jobs = test::shipped_jobs(true);
  ASSERT_GE(jobs.size(), 2u);
  for (const std::string& name : jobs) {
    const std::filesystem::path path = test::source_path("problems/" + name);
    Diagnostics diag;
    const SearchJob job = parse_search_job(load_json_file(path.string()), diag);
    ASSERT_TRUE(diag.empty()) << name;
    const auto it = kPinned.find(name);
    ASSERT_NE(it, kPinned.end()) << name << " has no pinned count";
    SearchOptions one = job.options, two = job.options;
    one.threads = 1;
    two.threads = 2;
    const SearchSummary s1 = search(job.space, job.target, job.match, one, job.objectives);
    const SearchSummary s2 = search(job.space, job.target, job.match, two, job.objectives);
    EXPECT_EQ(s1.solutions, it->second.solutions) << name;
    EXPECT_EQ(s2.solutions, it->second.solutions) << name;
    EXPECT_EQ(s1.points, it->second.points) << name;
    EXPECT_EQ(count_solutions(job.space, job.target, job.match, job.options).solutions,
              it->second.solutions)
        << name;
    const bool brute_feasible = job.options.method == SearchMethod::eliminate &&
                                job.match.level != MatchLevel::full && s1.points <= 300000;
    if (brute_feasible) {
      const auto brute = test::brute_force_eliminate(job.space, job.target, job.match,
                                                     job.options.position_step);
      EXPECT_EQ(brute.size(), it->second.solutions) << name;
    }
  }
}

}  // namespace
}  // namespace limbmatch
