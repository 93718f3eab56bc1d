// The one pipeline (run_job): the grid-size check and its message, one
// meaning of the thread count, the multi-start refinement (converged solves
// are designs, the others listed; the centre of the space when the grid
// finds nothing), verification on or off, and the documents it writes.
#include "limbmatch/app/run.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "limbmatch/app/results.hpp"
#include "limbmatch/io/design_json.hpp"
#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/io/output_files.hpp"
#include "test_support.hpp"

namespace limbmatch {
namespace {

using test::sys_h_job;

TEST(RunJob, RefusesALargeGridWithOneMessageUnlessForced) {
  Job job = sys_h_job();
  job.search.options.max_points = 1000;
  job.search.refine_enabled = false;
  job.verify.enabled = false;
  const GridSize g = grid_size(job);
  EXPECT_EQ(g.points, 3645u);
  EXPECT_FALSE(g.within);
  for (const char* words : {"3645 points", "roughly", "max_points = 1000", "(RunOptions::force)"})
    EXPECT_NE(g.message.find(words), std::string::npos) << words << " in " << g.message;
  try {
    run_job(job, {});
    ADD_FAILURE() << "not refused";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].path, "search.max_points");
    EXPECT_EQ(e.problems()[0].reason, g.message);
    EXPECT_EQ(e.source(), job.source);
  }
  RunOptions forced;
  forced.force = true;
  EXPECT_EQ(run_job(job, forced).summary.solutions, 469u);
}

TEST(RunJob, OneThreadCount) {
  Job job = sys_h_job();
  job.search.refine_enabled = false;
  job.verify.enabled = false;
  RunOptions options;
  job.search.options.threads = 1;  // absent option: the job's
  RunReport r = run_job(job, options);
  EXPECT_EQ(r.threads.requested, 1);
  EXPECT_EQ(r.threads.used, 1);
  EXPECT_EQ(r.summary.threads, 1);
  options.threads = 0;  // all cores
  r = run_job(job, options);
  EXPECT_EQ(r.threads.requested, 0);
  EXPECT_EQ(r.threads.used, available_threads());
  EXPECT_TRUE(r.threads.note.empty());
  options.threads = 100000;  // absurd: clamped, and said so
  r = run_job(job, options);
  EXPECT_EQ(r.threads.requested, 100000);
  EXPECT_EQ(r.threads.used, available_threads());
  EXPECT_EQ(r.summary.threads, available_threads());
  EXPECT_NE(r.threads.note.find("more than the"), std::string::npos) << r.threads.note;
}

// Only converged solves are designs; every solve is listed per objective, the
// unconverged ones in results.json's unconverged_refinements.
TEST(RunJob, ConvergedSolvesAreDesignsTheOthersListed) {
  Job job = sys_h_job();
  job.search.refine.solvers = {Solver::nlopt_slsqp, Solver::nlopt_cobyla, Solver::ipopt};
  job.search.refine.starts = 2;
  job.search.refine.certify = RefineCertify::every_start;
  job.search.refine.max_evaluations_derivative_free = 50;  // COBYLA cannot converge in 50
  job.verify.enabled = false;
  const RunReport r = run_job(job, {});
  ASSERT_EQ(r.refinements.size(), job.search.objectives.size());
  std::size_t converged = 0, others = 0;
  for (const ObjectiveRefinement& o : r.refinements) {
    EXPECT_EQ(o.solves.size(), 2u * 3u) << o.objective.name();
    for (const RefineSolve& s : o.solves) {
      EXPECT_TRUE(s.grid_index.has_value());
      const std::string label = refinement_label(o.objective, s);
      const bool reported = std::any_of(r.designs.begin(), r.designs.end(),
                                        [&](const ReportedDesign& d) { return d.label == label; });
      EXPECT_EQ(reported, s.report.status == RefineStatus::converged) << label;
      (s.report.status == RefineStatus::converged ? converged : others) += 1;
    }
  }
  EXPECT_GT(converged, 0u);
  EXPECT_GT(others, 0u);
  const Json j = results_json(job, r);
  EXPECT_EQ(j["unconverged_refinements"].size(), others);
  for (const auto& d : j["designs"]) {
    if (d["origin"] == "refine") {
      EXPECT_EQ(d["solver"]["status"], "converged");
    }
  }
}

// certify = best: the first solver from every start, each other solver once
// from its best optimum, and the same answers as every solver from every start.
TEST(RunJob, SecondSolverCertifiesTheFirstSolversBestOptimum) {
  if (!solver_available(Solver::ipopt)) GTEST_SKIP() << "no Ipopt module";
  Job job = sys_h_job();
  job.search.refine.solvers = {Solver::nlopt_slsqp, Solver::ipopt};
  job.search.refine.starts = 4;
  job.verify.enabled = false;
  const RunReport best = run_job(job, {});
  job.search.refine.certify = RefineCertify::every_start;
  const RunReport every = run_job(job, {});
  ASSERT_EQ(best.refinements.size(), job.search.objectives.size());
  for (std::size_t o = 0; o < best.refinements.size(); ++o) {
    const ObjectiveRefinement& r = best.refinements[o];
    const std::string name = r.objective.name();
    ASSERT_EQ(r.solves.size(), 4u + 1u) << name;
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(r.solves[i].report.solver, Solver::nlopt_slsqp);
    ASSERT_NE(r.certified, ObjectiveRefinement::none) << name;
    const RefineSolve& optimum = r.solves[r.certified];
    const RefineSolve& cert = r.solves[4];
    EXPECT_EQ(cert.report.solver, Solver::ipopt);
    EXPECT_EQ(cert.start, optimum.start);
    EXPECT_EQ(cert.report.start, optimum.report.x);
    for (std::size_t i = 0; i < 4; ++i) {
      if (r.solves[i].report.status == RefineStatus::converged) {
        EXPECT_GE(r.solves[i].report.objective, optimum.report.objective) << name;
      }
    }
    EXPECT_EQ(r.certificates_converged, 1u) << name;
    EXPECT_LT(r.certificate_difference, 1e-8) << name;
    EXPECT_EQ(every.refinements[o].solves.size(), 4u * 2u) << name;
    // The answer is the same either way.
    ASSERT_NE(best.headlines[o].best, Headline::none);
    EXPECT_NEAR(best.headlines[o].value, every.headlines[o].value,
                1e-9 * std::max(1.0, std::abs(every.headlines[o].value)))
        << name;
  }
  const Json j = results_json(job, best);
  EXPECT_EQ(j["best"][0]["certificate"]["by"].size(), 1u);
}

// A grid with no solution: each objective is refined from the centre of the
// design space (no grid index), and what converges is reported.
TEST(RunJob, RefinesFromTheCentreWhenTheGridFindsNothing) {
  Job job = sys_h_job();
  job.search.options.position_step = 0.21;  // 8 grid points, no solution
  job.search.refine.starts = 3;
  job.verify.enabled = false;
  const RunReport r = run_job(job, {});
  ASSERT_EQ(r.summary.solutions, 0u);
  ASSERT_EQ(r.refinements.size(), job.search.objectives.size());
  bool any_converged = false;
  for (const ObjectiveRefinement& o : r.refinements) {
    EXPECT_FALSE(o.grid_found);
    ASSERT_EQ(o.solves.size(), job.search.refine.solvers.size());  // one start: the centre
    EXPECT_EQ(o.solves[0].report.start, design_space_centre(job.search.space));
    for (const RefineSolve& s : o.solves) {
      EXPECT_FALSE(s.grid_index.has_value());
      any_converged |= s.report.status == RefineStatus::converged;
    }
    // The second solver certifies the first's optimum, or (none) tries the centre too.
    const DesignVector& second = o.solves[1].report.start;
    if (o.certified == ObjectiveRefinement::none) {
      EXPECT_EQ(second, design_space_centre(job.search.space));
    } else {
      EXPECT_EQ(second, o.solves[0].report.x);
    }
  }
  EXPECT_TRUE(any_converged);
  EXPECT_EQ(r.finished, (std::vector<std::string>{"search", "refine"}));
}

TEST(RunJob, VerifiesOnlyWhenAsked) {
  Job job = sys_h_job();
  job.search.refine_enabled = false;
  RunOptions options;
  options.verify = false;
  RunReport r = run_job(job, options);
  EXPECT_EQ(r.finished, (std::vector<std::string>{"search"}));
  for (const auto& d : r.designs) EXPECT_FALSE(d.verification.has_value());
  options.verify = true;
  r = run_job(job, options);
  EXPECT_EQ(r.finished, (std::vector<std::string>{"search", "verify"}));
  for (const auto& d : r.designs) EXPECT_TRUE(d.verification.has_value());
}

// results.json streamed design by design is the text of the whole document.
TEST(RunJob, StreamedResultsAreTheWholeDocument) {
  Job job = sys_h_job();
  job.search.refine.starts = 1;
  const RunReport r = run_job(job, {});
  ASSERT_GT(r.summary.pareto.size(), 1u);
  std::ostringstream streamed;
  write_results_json(streamed, job, r);
  const Json whole = results_json(job, r);
  EXPECT_EQ(streamed.str(), whole.dump(2) + "\n");
  EXPECT_EQ(whole["threads_used"], r.threads.used);
  EXPECT_EQ(whole["threads_requested"], r.threads.requested);
  EXPECT_FALSE(whole.contains("threads"));
  EXPECT_FALSE(whole["search"].contains("threads"));
  EXPECT_EQ(whole["search"]["pareto"].size(), r.summary.pareto.size());
}

// The results.json a run writes is write_results_json's text, byte for byte
// (the run writes it from the document it also gives the report).
TEST(RunJob, WrittenResultsAreTheStreamedDocument) {
  Job job = sys_h_job();
  job.search.refine.starts = 1;
  job.output.trajectories = false;
  const std::string dir = test::fresh_dir("run_job", "written");
  RunOptions options;
  options.output_dir = dir;
  const RunReport r = run_job(job, options);
  ASSERT_FALSE(r.cancelled);
  // The file was written before the write phase finished.
  RunReport at_write = r;
  ASSERT_EQ(at_write.finished.back(), "write");
  at_write.finished.pop_back();
  std::ostringstream streamed;
  write_results_json(streamed, job, at_write);
  EXPECT_EQ(test::read_file(dir + "/results.json"), streamed.str());
  std::filesystem::remove_all(dir);
}

// The search document: the summary with its Pareto set streamed, `threads`,
// and `refine` per objective.
TEST(RunJob, SearchDocumentIsTheSummaryAndTheSolves) {
  Job job = sys_h_job();
  job.search.refine.starts = 2;
  RunOptions options;
  options.verify = false;
  const RunReport r = run_job(job, options);
  std::ostringstream out;
  write_search_json(out, job, r);
  const Json j = Json::parse(out.str());
  Json expected = search_summary_json(job.search.space, job.search.target, job.search.match,
                                      r.summary, total_mass(job.search.reference));
  Json without_refine = j;
  without_refine.erase("refine");
  EXPECT_EQ(without_refine, expected);
  ASSERT_EQ(j["refine"].size(), job.search.objectives.size());
  for (const auto& o : j["refine"]) {
    // Two starts for the first solver, then one certificate per other solver.
    EXPECT_EQ(o["solves"].size(), 2u + (job.search.refine.solvers.size() - 1)) << o.dump();
    for (const auto& s : o["solves"]) EXPECT_TRUE(s["start_index"].is_number());
  }
}

// The answer per objective: a converged refinement that beats the grid
// (Sys H kinematic: 9.835 kg against the grid's 9.875 kg), the grid's best
// beside it; the trajectories are the answer's.
TEST(RunJob, TheAnswerIsTheBestRefinedDesignWithTheGridsBeside) {
  Job job = sys_h_job();
  job.verify.enabled = false;
  const RunReport r = run_job(job, {});
  ASSERT_EQ(r.headlines.size(), job.search.objectives.size());
  const Headline& h = r.headlines[0];
  ASSERT_EQ(h.objective.kind, ObjectiveKind::min_mass);
  ASSERT_NE(h.best, Headline::none);
  ASSERT_NE(h.grid, Headline::none);
  EXPECT_EQ(r.designs[h.grid].label, "best:min_mass");
  EXPECT_EQ(r.designs[h.best].origin, "refine");
  EXPECT_LT(h.value, h.grid_value - 1e-3);
  // No reported design of the objective is better than the answer.
  for (const ReportedDesign& d : r.designs)
    EXPECT_GE(objective_value(job.search.space, h.objective, d.design.x), h.value - 1e-12) << d.label;
  const Json j = results_json(job, r);
  ASSERT_EQ(j["best"].size(), job.search.objectives.size());
  EXPECT_EQ(j["best"][0]["label"], r.designs[h.best].label);
  EXPECT_EQ(j["best"][0]["grid"]["label"], "best:min_mass");
  const double healthy = total_mass(job.search.reference);
  EXPECT_DOUBLE_EQ(j["best"][0]["saving"]["kg"].get<double>(),
                   healthy - r.designs[h.best].design.total_mass);
}

// Fixed parts carry roles: the prosthesis's mass is the total less the
// residual limb's; the design's limb object lists the fixed parts with their
// roles and reads back as a limb with the design's coefficients.
TEST(RunJob, ProsthesisMassLeavesTheResidualLimbOut) {
  Job job;
  job.source = "transfemoral_winter.json";
  job.search = test::load_search_job("problems/transfemoral_winter.json");
  ASSERT_EQ(job.search.space.thigh.segment_roles.size(), 1u);
  EXPECT_EQ(job.search.space.thigh.segment_roles[0], PartRole::residual_limb);
  EXPECT_EQ(residual_limb_mass(job.search.space.thigh), 3.0);
  EXPECT_EQ(residual_limb_mass(job.search.space.shank), 0.0);
  job.verify.enabled = false;
  job.search.refine_enabled = false;
  const RunReport r = run_job(job, {});
  ASSERT_FALSE(r.designs.empty());
  const ReportedDesign& d = r.designs[0];
  EXPECT_DOUBLE_EQ(design_prosthesis_mass(job.search.space, d.design.x), d.design.total_mass - 3.0);
  const Json dj = design_json(job.search.space, job.search.target, job.search.match, d.design,
                              total_mass(job.search.reference));
  EXPECT_DOUBLE_EQ(dj["prosthesis_mass"].get<double>(), d.design.total_mass - 3.0);
  EXPECT_EQ(dj["limb"]["thigh"]["segments"][0]["role"], "residual_limb");
  EXPECT_FALSE(dj["limb"]["thigh"]["masses"][0].contains("role"));  // the socket: prosthesis
  Diagnostics diag;
  const Limb back = parse_limb(dj["limb"], "", diag);
  ASSERT_TRUE(diag.problems().empty());
  const auto want = to_array(coefficients(realize(job.search.space, d.design.x)));
  const auto got = to_array(coefficients(back));
  for (std::size_t k = 0; k < want.size(); ++k) EXPECT_DOUBLE_EQ(got[k], want[k]) << k;
}

// A cancellation while the results are written, at each file: the run
// reports itself cancelled and the directory keeps the previous set.
TEST(RunJob, CancelledWhileWritingKeepsThePreviousResults) {
  Job job = sys_h_job();
  job.search.refine_enabled = false;
  const std::string dir = ::testing::TempDir() + "limbmatch_run_write_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  RunOptions options;
  options.output_dir = dir;
  const RunReport first = run_job(job, options);
  ASSERT_FALSE(first.cancelled);
  ASSERT_FALSE(first.files.empty());
  std::string id;
  ASSERT_TRUE(check_output_set(dir, &id).empty());
  EXPECT_EQ(id, first.run_id);
  std::size_t calls = 0;
  for (std::size_t at = 0;; ++at) {
    Cancellation cancel;
    std::size_t heard = 0;
    options.cancel = &cancel;
    options.progress = [&](const std::string& phase, double) {
      if (phase == "write" && heard++ == at) cancel.request();
    };
    const RunReport r = run_job(job, options);
    if (heard <= at) {  // every file written before the request could come
      EXPECT_FALSE(r.cancelled);
      break;
    }
    ++calls;
    EXPECT_TRUE(r.cancelled) << at;
    EXPECT_TRUE(r.files.empty()) << at;
    EXPECT_EQ(std::count(r.finished.begin(), r.finished.end(), "verify"), 1) << at;
    std::string now;
    EXPECT_TRUE(check_output_set(dir, &now).empty()) << at;
    EXPECT_EQ(now, first.run_id) << at;
  }
  EXPECT_GE(calls, 3u);  // designs.csv, trajectories, results.json
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace limbmatch
