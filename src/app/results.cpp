#include "limbmatch/app/results.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include <unistd.h>

#include "limbmatch/app/report.hpp"
#include "limbmatch/io/design_json.hpp"
#include "limbmatch/core/version.hpp"
#include "limbmatch/io/json_writer.hpp"
#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/io/output_files.hpp"
#include "limbmatch/io/simulation_json.hpp"

namespace limbmatch {

namespace {

// Shortest text that reads back to the same double.
std::string csv_number(double x) { return format_number(x); }

Json number_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

}  // namespace

Json verification_json(const Verification& v, MatchLevel level) {
  Json j;
  j["verified"] = v.verified;
  j["forces_required"] = v.forces_required;
  if (!v.forces_required)
    j["note"] = level == MatchLevel::similar
                    ? "similar match: joint forces scale with lambda and are reported, not required "
                      "to agree; see the force ratios"
                    : "kinematic match: joint forces are reported, not required to agree";
  if (!v.reason.empty()) j["reason"] = v.reason;
  j["scenarios"] = Json::array();
  for (const ScenarioComparison& c : v.scenarios)
    j["scenarios"].push_back({{"status", std::string(to_string(c.status))},
                              {"events", c.events},
                              {"same_events", c.same_events},
                              {"max_event_time_difference", number_or_null(c.event_time)},
                              {"max_hip_angle_difference", number_or_null(c.hip_angle)},
                              {"max_knee_angle_difference", number_or_null(c.knee_angle)},
                              {"max_hip_force_difference", c.hip_force},
                              {"max_knee_force_difference", c.knee_force},
                              {"reference_peak_hip_force", c.hip_force_peak},
                              {"reference_peak_knee_force", c.knee_force_peak},
                              {"hip_force_ratio", c.hip_force_ratio},
                              {"knee_force_ratio", c.knee_force_ratio}});
  return j;
}

namespace {

// The answer per objective: the best design's label and figures, the grid's
// best beside it.
Json headlines_json(const Job& job, const RunReport& report) {
  const SearchJob& s = job.search;
  const double healthy = total_mass(s.reference);
  Json out = Json::array();
  for (const Headline& h : report.headlines) {
    Json j;
    j["objective"] = h.objective.name();
    j["found"] = h.best != Headline::none;
    if (h.best != Headline::none) {
      const ReportedDesign& d = report.designs[h.best];
      j["label"] = d.label;
      j["origin"] = d.origin;
      j["value"] = h.value;
      j["total_mass"] = d.design.total_mass;
      j["prosthesis_mass"] = design_prosthesis_mass(s.space, d.design.x);
      if (healthy > 0.0)
        j["saving"] = saving_json(healthy, d.design.total_mass);
      if (d.verification) j["verified"] = d.verification->verified;
    }
    if (h.grid != Headline::none)
      j["grid"] = {{"label", report.designs[h.grid].label}, {"value", h.grid_value},
                   {"total_mass", report.designs[h.grid].design.total_mass}};
    // The second solvers' check of the first solver's best optimum.
    for (const ObjectiveRefinement& o : report.refinements) {
      if (o.objective.name() != h.objective.name() || o.certified == ObjectiveRefinement::none)
        continue;
      Json c;
      c["optimum"] = refinement_label(o.objective, o.solves[o.certified]);
      c["by"] = Json::array();
      const Solver first = o.solves[o.certified].report.solver;
      for (const RefineSolve& solve : o.solves)
        if (solve.report.solver != first) c["by"].push_back(refinement_label(o.objective, solve));
      c["converged"] = o.certificates_converged;
      c["difference"] = o.certificate_difference;
      j["certificate"] = std::move(c);
    }
    out.push_back(std::move(j));
  }
  return out;
}

// The reference's swing in each verify scenario: how it ended and its events
// (what a report marks on the trajectories' time axes).
Json reference_swings_json(const RunReport& report) {
  Json out = Json::array();
  for (const SimResult& r : report.reference_runs) {
    Json events = Json::array();
    for (const Event& e : r.events) events.push_back({{"kind", std::string(to_string(e.kind))}, {"t", e.t}});
    out.push_back({{"status", std::string(to_string(r.status))}, {"end_time", r.end_time},
                   {"events", std::move(events)}});
  }
  return out;
}

Json reported_design_json(const SearchJob& s, const ReportedDesign& d, double healthy_mass) {
  Json dj = design_json(s.space, s.target, s.match, d.design, healthy_mass);
  dj["label"] = d.label;
  dj["origin"] = d.origin;
  if (d.refine) {
    dj.erase("index");  // a refined design is off the grid
    dj["solver"] = refine_report_json(s.space, *d.refine);
  }
  if (d.verification) dj["verification"] = verification_json(*d.verification, s.match.level);
  return dj;
}

// The search summary as one document, its Pareto set left out (`pareto`
// empty): the large array, streamed by the writers below.
Json summary_without_pareto(const SearchJob& s, const SearchSummary& summary) {
  SearchSummary head = summary;
  head.pareto.clear();
  return search_summary_json(s.space, s.target, s.match, head, total_mass(s.reference));
}

// Why the search found no design: the message and the feasible common
// factors it rests on (feasibility.hpp).
Json no_solution_json(const NoSolution& none) {
  const ScaleRange& r = none.range;
  Json j;
  j["message"] = none.message;
  j["feasible_lambda"] = r.found ? Json::array({r.lo, r.hi}) : Json();
  j["lambda_bounds"] = Json::array({r.bound_lo, r.bound_hi});
  j["solves"] = r.solves;
  j["accepted"] = r.accepted;
  return j;
}

// A deviation in the units a user reads it in: degrees and milliseconds.
Json deviation_json(const SwingDeviation& d) {
  constexpr double deg = 180.0 / 3.14159265358979323846;
  Json j;
  j["value"] = d.value;  // the job's measure [rad]
  j["same_events"] = d.same_events;
  j["max_hip_angle_deg"] = d.hip_max * deg;
  j["max_knee_angle_deg"] = d.knee_max * deg;
  j["rms_hip_angle_deg"] = d.hip_rms * deg;
  j["rms_knee_angle_deg"] = d.knee_rms * deg;
  j["max_event_time_ms"] = d.event_time * 1e3;
  j["max_hip_force_difference_N"] = d.hip_force;
  j["max_knee_force_difference_N"] = d.knee_force;
  return j;
}

// The nearest level's front, one entry per budget, and how it was found.
Json nearest_json(const Job& job, const NearestReport& n) {
  const SearchJob& s = job.search;
  const NearestResult& r = n.result;
  Json j;
  j["budget_kind"] = to_string(s.nearest->kind);
  j["measure"] = to_string(s.nearest->deviation.measure);
  j["event_weight"] = s.nearest->deviation.event_weight;
  j["similar_found"] = r.similar_found;
  j["similar_budget"] = r.similar_found ? Json(r.similar_budget) : Json();
  j["similar_lambda"] = r.similar_found ? Json(r.similar_lambda) : Json();
  j["similar_solve"] = refine_report_json(s.space, r.similar_solve);
  Json w = Json::array();
  for (double x : r.sensitivity.weights) w.push_back(x);
  j["surrogate_weights"] = {{"ratios", {"a", "d", "e", "f"}}, {"matrix", w}};
  j["swings"] = r.swings;
  j["evaluations"] = r.evaluations;
  j["seconds"] = r.seconds;
  j["path_difference"] = n.path_difference;
  j["front"] = Json::array();
  for (std::size_t i = 0; i < r.front.size(); ++i) {
    const NearestDesign& d = r.front[i];
    Json f;
    f["budget"] = d.budget;
    f["found"] = d.found;
    f["similar"] = d.similar;
    f["label"] = d.found ? Json("nearest:" + std::to_string(i)) : Json();
    if (d.found) {
      Json vars = Json::object();  // named as in `designs`: m1a, l1a, ...
      std::size_t v = 0;
      for (const DesignLink* link : {&s.space.thigh, &s.space.shank})
        for (const FreeMass& fm : link->free) {
          vars[fm.name] = d.x[v++];
          vars[position_variable_name(fm)] = d.x[v++];
        }
      f["variables"] = vars;
      f["lambda"] = d.lambda;
      f["total_mass"] = d.total_mass;
      f["prosthesis_mass"] = d.prosthesis_mass;
      f["free_mass"] = d.free_mass;
      f["log_ratios"] = {{"a", d.rho[0]}, {"d", d.rho[1]}, {"e", d.rho[2]}, {"f", d.rho[3]}};
      f["surrogate"] = d.surrogate;
      f["deviation"] = deviation_json(d.deviation);
      f["deviation_bodies"] = deviation_json(n.bodies[i]);
    }
    f["surrogate_solve"] = refine_report_json(s.space, d.surrogate_solve);
    if (!d.similar) f["truth_solve"] = refine_report_json(s.space, d.truth_solve);
    f["surrogate_solves"] = d.surrogate_solves;
    f["truth_solves"] = d.truth_solves;
    f["evaluations"] = d.evaluations;
    f["swings"] = d.swings;
    f["seconds"] = d.seconds;
    j["front"].push_back(std::move(f));
  }
  return j;
}

// results.json without its large arrays (`designs` and `search.pareto`
// empty), in dump()'s key order.
Json results_head(const Job& job, const RunReport& report) {
  const SearchJob& s = job.search;
  Json j;
  j["limbmatch_results"] = kResultsFormatVersion;
  j["limbmatch_version"] = LIMBMATCH_VERSION;
  j["run_id"] = report.run_id;  // the same as in the directory's manifest.json
  j["job"] = resolved_job_json(job);
  j["source"] = job.source;
  if (!s.notes.empty()) j["notes"] = s.notes;
  // The run's one thread count: what was asked (the command's or the job's,
  // 0 = all cores) and what ran.
  j["threads_requested"] = report.threads.requested;
  j["threads_used"] = report.threads.used;
  j["interrupted"] = report.cancelled;
  j["finished"] = report.finished;
  Json phases = Json::object();
  for (const PhaseTime& p : report.phases) phases[p.phase] = p.seconds;
  j["seconds"] = phases;
  const auto target = to_array(s.target);
  Json coeffs = Json::object();
  for (std::size_t i = 0; i < kCoefficientCount; ++i) coeffs[std::string(kCoefficientNames[i])] = target[i];
  j["reference_coefficients"] = coeffs;
  j["reference_limb"] = limb_to_json(s.reference, s.reference_cones);  // an anthropometric preset resolved
  j["reference_swings"] = reference_swings_json(report);
  j["best"] = headlines_json(job, report);
  if (report.no_solution) j["no_solution"] = no_solution_json(*report.no_solution);
  if (report.nearest && job.search.nearest) j["nearest"] = nearest_json(job, *report.nearest);
  j["search"] = summary_without_pareto(s, report.summary);
  j["search"].erase("threads");  // threads_used
  j["designs"] = Json::array();
  j["unconverged_refinements"] = Json::array();
  for (const ObjectiveRefinement& o : report.refinements)
    for (const RefineSolve& solve : o.solves) {
      if (solve.report.status == RefineStatus::converged) continue;
      Json u = refine_report_json(s.space, solve.report);
      u["label"] = refinement_label(o.objective, solve);
      j["unconverged_refinements"].push_back(std::move(u));
    }
  return j;
}

void write_pareto(JsonWriter& w, const SearchJob& s, const SearchSummary& summary) {
  w.begin_array();
  const double healthy = total_mass(s.reference);
  for (const KeptDesign& d : summary.pareto)
    w.value(design_json(s.space, s.target, s.match, d, healthy));
  w.end_array();
}

// An object's members, the array under `array_key` written by `write_array`.
template <class WriteArray>
void write_members(JsonWriter& w, const Json& head, const std::string& array_key,
                   WriteArray write_array) {
  w.begin_object();
  for (const auto& [k, v] : head.items()) {
    w.key(k);
    if (k == array_key)
      write_array();
    else
      w.value(v);
  }
  w.end_object();
}

}  // namespace

Json results_json(const Job& job, const RunReport& report) {
  const SearchJob& s = job.search;
  Json j = results_head(job, report);
  const double healthy = total_mass(s.reference);
  for (const KeptDesign& d : report.summary.pareto)
    j["search"]["pareto"].push_back(design_json(s.space, s.target, s.match, d, healthy));
  for (const ReportedDesign& d : report.designs) j["designs"].push_back(reported_design_json(s, d, healthy));
  return j;
}

void write_results_json(std::ostream& os, const Job& job, const RunReport& report) {
  const SearchJob& s = job.search;
  const Json head = results_head(job, report);
  JsonWriter w(os, 2);
  w.begin_object();
  for (const auto& [k, v] : head.items()) {
    w.key(k);
    if (k == "designs") {
      w.begin_array();
      const double healthy = total_mass(s.reference);
      for (const ReportedDesign& d : report.designs) w.value(reported_design_json(s, d, healthy));
      w.end_array();
    } else if (k == "search") {
      write_members(w, v, "pareto", [&] { write_pareto(w, s, report.summary); });
    } else {
      w.value(v);
    }
  }
  w.end_object();
  os << '\n';
}

void write_search_json(std::ostream& os, const Job& job, const RunReport& report) {
  const SearchJob& s = job.search;
  Json head = summary_without_pareto(s, report.summary);
  if (report.no_solution) head["no_solution"] = no_solution_json(*report.no_solution);
  if (s.refine_enabled) {
    head["refine"] = Json::array();
    for (const ObjectiveRefinement& o : report.refinements) {
      Json oj;
      oj["objective"] = o.objective.name();
      oj["grid_best"] = o.grid_found ? Json(o.grid_best) : Json();
      oj["solves"] = Json::array();
      for (const RefineSolve& solve : o.solves) {
        Json r = refine_report_json(s.space, solve.report);
        r["start_index"] = solve.grid_index ? Json(*solve.grid_index) : Json();
        oj["solves"].push_back(std::move(r));
      }
      head["refine"].push_back(std::move(oj));
    }
  }
  JsonWriter w(os, 2);
  write_members(w, head, "pareto", [&] { write_pareto(w, s, report.summary); });
  os << '\n';
}

std::string designs_csv(const Job& job, const RunReport& report) {
  const SearchJob& s = job.search;
  std::ostringstream out;
  out << "label,origin";
  for (const DesignLink* link : {&s.space.thigh, &s.space.shank})
    for (const FreeMass& fm : link->free) out << ',' << fm.name << ',' << position_variable_name(fm);
  out << ",total_mass,mass_ratio,lambda";
  for (auto name : kCoefficientNames) out << ',' << name;
  out << ",max_residual,verified,max_angle_difference,max_force_difference\n";
  for (const ReportedDesign& d : report.designs) {
    out << d.label << ',' << d.origin;
    for (double x : d.design.x) out << ',' << csv_number(x);
    out << ',' << csv_number(d.design.total_mass) << ',' << csv_number(d.design.mass_ratio) << ','
        << csv_number(d.design.lambda);
    const Coefficients c = coefficients(realize(s.space, d.design.x));
    for (double x : to_array(c)) out << ',' << csv_number(x);
    out << ',' << csv_number(max_relative_residual(c, s.target, s.match.level, d.design.lambda));
    if (d.verification) {
      double angle = 0.0, force = 0.0;
      for (const auto& sc : d.verification->scenarios) {
        angle = std::max({angle, sc.hip_angle, sc.knee_angle});
        force = std::max({force, sc.hip_force, sc.knee_force});
      }
      out << ',' << (d.verification->verified ? "true" : "false") << ',' << csv_number(angle) << ','
          << csv_number(force);
    } else {
      out << ",,,";
    }
    out << '\n';
  }
  return out.str();
}

std::vector<InputProblem> check_output_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(dir), ec);
  if (ec) return {{"", "cannot be resolved: " + ec.message()}};
  if (fs::exists(p, ec) && !fs::is_directory(p, ec))
    return {{"", "exists and is not a directory (the results go into a directory)"}};
  // The directory, or the nearest parent that exists: the one written into.
  while (!fs::exists(p, ec) && p.has_parent_path() && p != p.parent_path()) p = p.parent_path();
  if (!fs::is_directory(p, ec)) return {{"", p.string() + " is not a directory"}};
  // Writable in fact, not by its mode bits (root, read-only mounts, /proc):
  // a probe directory made and removed at once.
  std::string probe = (p / ".limbmatch-probe-XXXXXX").string();
  if (::mkdtemp(probe.data()) == nullptr)
    return {{"", "cannot be written in " + p.string() + ": " + std::strerror(errno)}};
  ::rmdir(probe.c_str());
  return {};
}

std::vector<std::string> write_results(const Job& job, const RunReport& report,
                                       const std::string& dir, const Cancellation* cancel,
                                       const ProgressCallback* progress) {
  OutputSet set(dir, report.run_id.empty() ? new_run_id() : report.run_id, cancel);
  const bool trajectories = job.output.trajectories && !report.reference_runs.empty();
  std::size_t best = 0;
  for (const Headline& h : report.headlines) best += h.best != Headline::none ? 1 : 0;
  // Progress in files staged (the trajectories' simulations are most of the work).
  const double files = (job.output.designs_csv ? 1.0 : 0.0) + 2.0 +
                       (trajectories ? double(job.verify.scenarios.size() * (1 + best)) : 0.0);
  double staged = 0.0;
  auto step = [&] {
    staged += 1.0;
    if (progress && *progress) (*progress)(staged / files);
  };
  if (progress && *progress) (*progress)(0.0);
  if (job.output.designs_csv) {
    set.add("designs.csv", designs_csv(job, report));
    step();
  }
  // The answers' swings go into their files and into the report.
  std::vector<ReportTrajectory> swings;
  if (trajectories) {
    const SearchJob& s = job.search;
    for (std::size_t k = 0; k < job.verify.scenarios.size(); ++k) {
      const std::string suffix = "_scenario" + std::to_string(k) + ".csv";
      const auto& reference = report.reference_runs[k].samples;
      set.add("trajectory_reference" + suffix,
              [&](std::ostream& os) { write_samples_csv(os, reference); });
      swings.push_back({"reference", k, reference});
      step();
      // Each objective's answer (refined when refinement beat the grid).
      for (const Headline& h : report.headlines) {
        if (h.best == Headline::none) continue;
        const ReportedDesign& d = report.designs[h.best];
        SimResult r = simulate(realize(s.space, d.design.x), job.verify.scenarios[k],
                               job.verify.path, cancel);
        if (r.status == SimStatus::cancelled) throw WriteCancelled();
        set.add("trajectory_" + h.objective.name() + suffix,
                [&](std::ostream& os) { write_samples_csv(os, r.samples); });
        swings.push_back({h.objective.name(), k, std::move(r.samples)});
        step();
      }
    }
  }
  // One document, both for results.json and the report (which reads it as
  // `limbmatch report` reads the file): built once, and written from the
  // tree by nlohmann's stream serializer, which gives dump(2)'s text (the
  // same as write_results_json, tests/run_test.cpp) without a second copy.
  const Json results = results_json(job, report);
  set.add("results.json", [&](std::ostream& os) { os << std::setw(2) << results << '\n'; });
  step();
  set.add(kReportName, report_html(results, swings));
  step();
  // Trajectories of an earlier run that had no manifest (other objectives,
  // more scenarios) would pass for this run's: they go too. Nothing else in
  // the directory is touched.
  return set.publish([](const std::string& name) {
    return name.rfind("trajectory_", 0) == 0 && name.size() > 4 &&
           name.compare(name.size() - 4, 4, ".csv") == 0;
  });
}

}  // namespace limbmatch
