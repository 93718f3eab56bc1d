// One cancellation token through every long computation: a request from
// another thread stops the search (planning and visiting), the count, a
// simulation, the verification, the refinement and a whole run, each
// returning promptly and saying it was cancelled.
//
// The design target is a return within 0.1 s of work after the request. The
// machine the suite runs on is shared and noisy, so the assertion is a
// generous 0.5 s of wall time; the medians are printed (and recorded as test
// properties) so the target itself can be read off a quiet run.
#include "limbmatch/core/cancellation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "limbmatch/app/run.hpp"
#include "limbmatch/search/count.hpp"
#include "limbmatch/search/multistart.hpp"
#include "limbmatch/search/search.hpp"
#include "limbmatch/sim/simulate.hpp"
#include "limbmatch/verify/verify.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kTargetSeconds = 0.1;  // the design target, documented
constexpr double kBoundSeconds = 0.5;   // what a noisy machine must still meet
constexpr int kRepetitions = 5;
// How many times slower than Release a build runs: a request timed to land in
// a later phase waits that much longer (AddressSanitizer, build-sanitize/).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LIMBMATCH_TEST_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(LIMBMATCH_TEST_SANITIZED)
constexpr int kSlowdown = 10;
#else
constexpr int kSlowdown = 1;
#endif

// Seconds from the request to the return of `run`, the request made by
// another thread `delay` after `run` started. `run` returns whether it says
// it was cancelled (it must: the work is far longer than the delay).
double latency(std::chrono::milliseconds delay,
               const std::function<bool(const Cancellation&)>& run) {
  Cancellation token;
  std::atomic<Clock::rep> requested_at{0};
  std::thread requester([&] {
    std::this_thread::sleep_for(delay);
    requested_at = Clock::now().time_since_epoch().count();
    token.request();
  });
  const bool said_cancelled = run(token);
  const auto returned_at = Clock::now().time_since_epoch().count();
  requester.join();
  EXPECT_TRUE(said_cancelled) << "the work finished before the request: make it longer";
  return std::chrono::duration<double>(Clock::duration(returned_at - requested_at.load())).count();
}

// Median and maximum of kRepetitions latencies; checks the bound.
void expect_prompt(const std::string& what, std::chrono::milliseconds delay,
                   const std::function<bool(const Cancellation&)>& run) {
  std::vector<double> t;
  for (int i = 0; i < kRepetitions; ++i) t.push_back(latency(delay, run));
  std::sort(t.begin(), t.end());
  const double median = t[t.size() / 2], worst = t.back();
  std::printf("[ latency  ] %-28s median %.4f s, max %.4f s (target %.1f s, bound %.1f s)\n",
              what.c_str(), median, worst, kTargetSeconds, kBoundSeconds);
  ::testing::Test::RecordProperty(what + "_median_ms", static_cast<int>(1000.0 * median + 0.5));
  EXPECT_LT(worst, kBoundSeconds) << what;
}

TEST(Cancellation, TokenBasics) {
  Cancellation token;
  EXPECT_FALSE(cancelled(&token));
  EXPECT_FALSE(cancelled(nullptr));  // no token: never cancelled
  token.request();
  token.request();  // idempotent
  EXPECT_TRUE(cancelled(&token));
  token.reset();
  EXPECT_FALSE(token.requested());
}

// The grid method on a grid far too fine to plan: the request lands in the
// planning phase.
TEST(Cancellation, SearchPlanningStopsPromptly) {
  SearchJob job = test::load_search_job("problems/sys_h_kinematic.json");
  job.options.method = SearchMethod::grid;
  job.options.position_step = 0.0005;
  job.options.mass_step = 0.1;  // 1.5e18 points: endless, yet within a 64-bit index
  job.options.threads = 2;
  expect_prompt("search (planning)", std::chrono::milliseconds(100), [&](const Cancellation& c) {
    const SearchSummary s =
        search(job.space, job.target, job.match, job.options, job.objectives, nullptr, &c);
    return s.cancelled;
  });
}

// Eliminate on a 3 mm grid: planned in a few milliseconds, then about 4 s of
// visiting 2.5e7 solutions; the request lands while they are visited.
TEST(Cancellation, SearchVisitStopsPromptly) {
  SearchJob job = test::load_search_job("problems/sys_h_kinematic.json");
  job.options.position_step = 0.003;
  job.options.threads = 2;
  double progress_at_request = 0.0;
  std::atomic<double> progress{0.0};
  ProgressCallback sink = [&](double f) { progress = f; };
  expect_prompt("search (visiting)", std::chrono::milliseconds(300), [&](const Cancellation& c) {
    const SearchSummary s =
        search(job.space, job.target, job.match, job.options, job.objectives, &sink, &c);
    progress_at_request = std::max(progress_at_request, progress.load());
    return s.cancelled;
  });
  // Past the planning, whose share of the work (search_work) is small here.
  const SearchWork w = search_work(job.space, job.match, job.options);
  EXPECT_GT(progress_at_request, w.plan / (w.plan + w.visit));
}

TEST(Cancellation, CountStopsPromptly) {
  SearchJob job = test::load_search_job("problems/sys_h_kinematic.json");
  job.options.method = SearchMethod::grid;
  job.options.position_step = 0.0005;
  job.options.mass_step = 0.1;  // 1.5e18 points: endless, yet within a 64-bit index
  job.options.threads = 2;
  expect_prompt("count", std::chrono::milliseconds(100), [&](const Cancellation& c) {
    return count_solutions(job.space, job.target, job.match, job.options, &c).cancelled;
  });
}

// A free double pendulum for 10^5 s (millions of steps): cut short, status
// cancelled, the samples up to where it stopped.
TEST(Cancellation, SimulationStopsPromptly) {
  Scenario sc;
  sc.initial = {1.0, 0.5, 0.0, 0.0};
  sc.knee_lock = false;
  sc.duration = 1e5;
  sc.sample_interval = 10.0;
  SimResult last;
  expect_prompt("simulation", std::chrono::milliseconds(100), [&](const Cancellation& c) {
    last = simulate(test::sys_h(), sc, DynamicsPath::bodies, &c);
    return last.status == SimStatus::cancelled;
  });
  EXPECT_GT(last.end_time, 0.0);
  EXPECT_LT(last.end_time, sc.duration);
  EXPECT_NE(last.message.find("cancelled"), std::string::npos) << last.message;
  EXPECT_FALSE(last.samples.empty());
}

// Many designs on long swings: the designs not done say they were not
// verified because of the cancellation.
TEST(Cancellation, VerificationStopsPromptly) {
  const Limb ref = test::sys_h();
  VerifyOptions options;
  Scenario swing = default_verify_scenarios()[0];
  swing.duration = 30.0;
  options.scenarios = {swing};
  options.threads = 2;
  const auto runs = simulate_reference(ref, options);
  const std::vector<Limb> designs(2000, ref);
  std::vector<Verification> last;
  expect_prompt("verification", std::chrono::milliseconds(100), [&](const Cancellation& c) {
    last = verify_designs(designs, runs, MatchLevel::full, options, &c);
    return std::any_of(last.begin(), last.end(), [](const Verification& v) {
      return v.reason.find("cancelled") != std::string::npos;
    });
  });
  EXPECT_TRUE(std::none_of(last.begin(), last.end(), [](const Verification& v) {
    return !v.verified && v.reason.find("cancelled") == std::string::npos;
  }));
}

// A token requested before a solve: no solve runs, for every solver.
TEST(Cancellation, RefineReportsCancelled) {
  const SearchJob job = test::load_search_job("problems/sys_h_kinematic.json");
  const DesignVector start = design_space_centre(job.space);
  Cancellation token;
  token.request();
  for (Solver solver : {Solver::nlopt_slsqp, Solver::nlopt_cobyla, Solver::ipopt}) {
    const RefineReport r = refine(job.space, job.target, job.match, job.objectives[0], start,
                                  solver, job.refine, &token);
    EXPECT_EQ(r.status, RefineStatus::cancelled) << to_string(solver);
    EXPECT_EQ(to_string(r.status), "cancelled");
  }
}

// Requests landing at random moments inside solves: each solver is stopped
// from inside its callbacks (NLopt's forced stop, Ipopt's intermediate
// callback) at least once, and a stopped solve reports `cancelled`.
TEST(Cancellation, RefineStopsInsideTheSolver) {
  const SearchJob job = test::load_search_job("problems/sys_h_kinematic.json");
  const DesignVector start = design_space_centre(job.space);
  RefineOptions options = job.refine;
  options.max_evaluations_derivative_free = 200000;
  for (Solver solver : {Solver::nlopt_slsqp, Solver::nlopt_cobyla, Solver::ipopt}) {
    // How long an undisturbed (warm) solve takes, to aim the requests inside it.
    RefineReport free;
    auto span = std::chrono::microseconds::max();
    for (int i = 0; i < 5; ++i) {
      const auto t0 = Clock::now();
      free = refine(job.space, job.target, job.match, job.objectives[1], start, solver, options);
      span = std::min(span,
                      std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0));
    }
    // Under load the requester may lose its core for a while: attempts go on
    // (with delays across the solve) until one lands inside, for up to 5 s.
    bool inside = false;
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    for (int attempt = 0; !inside && Clock::now() < deadline; ++attempt) {
      // The requester spins rather than sleeps: a solve lasts a fraction of a
      // millisecond, below a sleep's granularity.
      Cancellation token;
      std::atomic<bool> ready{false}, go{false};
      const auto after = span * (attempt * 7 % 20) / 10;
      std::thread requester([&] {
        ready = true;
        while (!go) {
        }
        const auto t = Clock::now();
        while (Clock::now() - t < after) {
        }
        token.request();
      });
      while (!ready) std::this_thread::yield();
      go = true;
      const RefineReport r = refine(job.space, job.target, job.match, job.objectives[1], start,
                                    solver, options, &token);
      requester.join();
      if (r.status == RefineStatus::cancelled && r.message != "cancelled before the solve")
        inside = true;
      else
        EXPECT_TRUE(r.status == free.status || r.status == RefineStatus::cancelled)
            << to_string(solver) << ": " << to_string(r.status) << " " << r.message;
    }
    EXPECT_TRUE(inside) << to_string(solver) << " was never stopped inside a solve ("
                        << span.count() << " us per solve)";
  }
}

using test::sys_h_job;

// A run cancelled during its verification: search and refinement finished,
// nothing written.
TEST(Cancellation, RunStopsPromptlyAndWritesNothing) {
  Job job = sys_h_job();
  job.search.options.position_step = 0.01;
  job.search.options.sample = 5000;
  job.search.refine_enabled = false;
  Scenario swing = default_verify_scenarios()[0];
  swing.duration = 30.0;
  job.verify.scenarios = {swing, swing};
  job.verify.max_sample = 5000;
  const std::string dir = ::testing::TempDir() + "cancelled_run_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  RunReport last;
  expect_prompt("run (verification)", std::chrono::milliseconds(600 * kSlowdown),
                [&](const Cancellation& c) {
    RunOptions options;
    options.threads = 2;
    options.output_dir = dir;
    options.cancel = &c;
    last = run_job(job, options);
    return last.cancelled;
  });
  EXPECT_EQ(last.finished, (std::vector<std::string>{"search"}));
  EXPECT_TRUE(last.files.empty());
  EXPECT_FALSE(std::filesystem::exists(dir));
}

// The progress sink only listens; a token requested from it (here, after the
// first refinement solve) stops the run between solves.
TEST(Cancellation, RunStopsBetweenRefinementSolves) {
  Job job = sys_h_job();
  Cancellation token;
  RunOptions options;
  options.threads = 2;
  options.cancel = &token;
  options.progress = [&](const std::string& phase, double f) {
    if (phase == "refine" && f > 0.0) token.request();  // not at the phase's start (0)
  };
  const RunReport r = run_job(job, options);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.finished, (std::vector<std::string>{"search"}));
  std::size_t solves = 0;
  for (const auto& o : r.refinements) solves += o.solves.size();
  EXPECT_EQ(solves, 1u);
}

}  // namespace
}  // namespace limbmatch
