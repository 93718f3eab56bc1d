#include "limbmatch/app/results.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "limbmatch/io/design_json.hpp"
#include "limbmatch/io/output_files.hpp"
#include "limbmatch/core/version.hpp"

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

Json results_json(const Job& job, const RunReport& report) {
  const SearchJob& s = job.search;
  Json j;
  j["limbmatch_results"] = kResultsFormatVersion;
  j["limbmatch_version"] = LIMBMATCH_VERSION;
  j["job"] = resolved_job_json(job);
  j["source"] = job.source;
  j["threads"] = report.threads;
  j["interrupted"] = report.interrupted;
  j["finished"] = report.finished;
  Json phases = Json::object();
  for (const PhaseTime& p : report.phases) phases[p.phase] = p.seconds;
  j["seconds"] = phases;
  const auto target = to_array(s.target);
  Json coeffs = Json::object();
  for (std::size_t i = 0; i < kCoefficientCount; ++i) coeffs[std::string(kCoefficientNames[i])] = target[i];
  j["reference_coefficients"] = coeffs;
  j["search"] = search_summary_json(s.space, s.target, s.match, report.summary);
  j["designs"] = Json::array();
  for (const ReportedDesign& d : report.designs) {
    Json dj = design_json(s.space, s.target, s.match, d.design);
    dj["label"] = d.label;
    dj["origin"] = d.origin;
    if (d.refine) {
      dj.erase("index");  // a refined design is off the grid
      dj["solver"] = refine_report_json(s.space, *d.refine);
    }
    if (d.verification) dj["verification"] = verification_json(*d.verification, s.match.level);
    j["designs"].push_back(std::move(dj));
  }
  j["unconverged_refinements"] = Json::array();
  for (const auto& [label, r] : report.unconverged) {
    Json u = refine_report_json(s.space, r);
    u["label"] = label;
    j["unconverged_refinements"].push_back(std::move(u));
  }
  return j;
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

std::string samples_csv(const std::vector<Sample>& samples) {
  std::ostringstream out;
  out << "t,hip,knee,shank,hip_rate,knee_rate,shank_rate,hip_acc,knee_acc,shank_acc,energy,"
         "hip_force_x,hip_force_y,knee_force_x,knee_force_y,hip_force_radial,"
         "hip_force_tangential,knee_force_radial,knee_force_tangential,foot_x,foot_y,locked\n";
  for (const Sample& s : samples) {
    for (double x : {s.t, s.state.theta1, s.state.knee(), s.state.phi, s.state.theta1_rate,
                     s.state.knee_rate(), s.state.phi_rate, s.theta1_acc, s.knee_acc(), s.phi_acc,
                     s.energy, s.forces.hip.x(), s.forces.hip.y(), s.forces.knee.x(),
                     s.forces.knee.y(), s.forces.hip_link.x(), s.forces.hip_link.y(),
                     s.forces.knee_link.x(), s.forces.knee_link.y(), s.foot.x(), s.foot.y()})
      out << csv_number(x) << ',';
    out << (s.locked ? 1 : 0) << '\n';
  }
  return out.str();
}

std::vector<std::string> write_results(const Job& job, const RunReport& report,
                                       const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  std::vector<std::string> written;
  auto put = [&](const std::string& name, const std::string& content) {
    const std::string path = (fs::path(dir) / name).string();
    write_file_atomically(path, content);
    written.push_back(path);
  };
  if (job.output.designs_csv) put("designs.csv", designs_csv(job, report));
  if (job.output.trajectories && !report.reference_runs.empty()) {
    const SearchJob& s = job.search;
    for (std::size_t k = 0; k < job.verify.scenarios.size(); ++k) {
      const std::string suffix = "_scenario" + std::to_string(k) + ".csv";
      put("trajectory_reference" + suffix, samples_csv(report.reference_runs[k].samples));
      for (const ReportedDesign& d : report.designs) {
        if (d.label.rfind("best:", 0) != 0) continue;
        const SimResult r =
            simulate(realize(s.space, d.design.x), job.verify.scenarios[k], job.verify.path);
        put("trajectory_" + d.label.substr(5) + suffix, samples_csv(r.samples));
      }
    }
  }
  // results.json last: its presence says the run's files are complete.
  put("results.json", results_json(job, report).dump(2) + "\n");
  // Trajectories an earlier run left (other objectives, more scenarios) would
  // pass for this run's: remove them. Nothing else in the directory is touched.
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const bool ours = name.rfind("trajectory_", 0) == 0 && name.size() > 4 &&
                      name.compare(name.size() - 4, 4, ".csv") == 0;
    const bool this_run = std::any_of(written.begin(), written.end(), [&](const std::string& w) {
      return fs::path(w).filename() == entry.path().filename();
    });
    if (ours && !this_run) fs::remove(entry.path());
  }
  return written;
}

}  // namespace limbmatch
