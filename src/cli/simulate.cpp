// `limbmatch simulate FILE [--csv OUT.csv] [--path coefficients|bodies]`: the
// hybrid swing of a limb under a scenario, samples and event log as JSON.
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/io/output_files.hpp"
#include "limbmatch/app/results.hpp"
#include "limbmatch/io/scenario_json.hpp"
#include "limbmatch/sim/simulate.hpp"

namespace limbmatch::cli {

namespace {

Json pair_json(const Vec2& v) { return Json::array({v.x(), v.y()}); }

Json state_json(const SwingState& s, bool locked) {
  return {{"hip", s.theta1},          {"knee", s.knee()},          {"shank", s.phi},
          {"hip_rate", s.theta1_rate}, {"knee_rate", s.knee_rate()}, {"shank_rate", s.phi_rate},
          {"locked", locked}};
}

Json sample_json(const Sample& s) {
  return {{"t", s.t},
          {"hip", s.state.theta1},
          {"knee", s.state.knee()},
          {"shank", s.state.phi},
          {"hip_rate", s.state.theta1_rate},
          {"knee_rate", s.state.knee_rate()},
          {"shank_rate", s.state.phi_rate},
          {"hip_acc", s.theta1_acc},
          {"knee_acc", s.knee_acc()},
          {"shank_acc", s.phi_acc},
          {"energy", s.energy},
          {"hip_force", pair_json(s.forces.hip)},
          {"knee_force", pair_json(s.forces.knee)},
          {"hip_force_link", pair_json(s.forces.hip_link)},
          {"knee_force_link", pair_json(s.forces.knee_link)},
          {"foot", pair_json(s.foot)},
          {"locked", s.locked}};
}

Json event_json(const Event& e) {
  Json j = {{"kind", to_string(e.kind)},
            {"t", e.t},
            {"before", state_json(e.before, e.locked_before)},
            {"after", state_json(e.after, e.locked_after)},
            {"energy_before", e.energy_before},
            {"energy_after", e.energy_after},
            {"energy_lost", e.energy_lost()}};
  if (e.surface >= 0) j["surface"] = e.surface;
  return j;
}

void write_csv(const std::string& filename, const std::vector<Sample>& samples) {
  try {
    write_file_atomically(filename, samples_csv(samples));
  } catch (const std::runtime_error&) {
    throw InputError(filename, {{"", "cannot write the file"}});
  }
}

}  // namespace

void add_simulate(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "simulate",
      "Simulate a limb's hybrid swing (knee lock, foot contacts); print samples and events as "
      "JSON");
  auto file = std::make_shared<std::string>();
  auto csv = std::make_shared<std::string>();
  auto path = std::make_shared<std::string>("bodies");
  cmd->add_option("FILE", *file, "JSON file {\"limb\": <limb object>, \"scenario\": {...}}")
      ->required();
  cmd->add_option("--csv", *csv, "also write the samples as CSV (with a header row) to this file");
  cmd->add_option("--path", *path,
                  "dynamics path: bodies (default: assembled from the limb's own masses and "
                  "segments) or coefficients (from a, b, d, e, f)")
      ->check(CLI::IsMember({"coefficients", "bodies"}));
  cmd->callback([&action, file, csv, path] {
    action = [file, csv, path] {
      const Json doc = load_json_file(*file);
      Diagnostics diag;
      ObjectReader r(doc, "", diag);
      Limb limb;
      Scenario sc;
      r.string("description", "");
      if (const Json* l = r.member("limb", true)) limb = parse_limb(*l, "limb", diag);
      if (const Json* s = r.member("scenario", true)) sc = parse_scenario(*s, "scenario", diag);
      r.finish();
      diag.throw_if_any(*file);
      // The foot must start clear of every surface.
      const SwingModel geometry = swing_model(limb, sc.gravity);
      const SwingState s0 = initial_state(sc.initial);
      const Vec2 foot = foot_position(geometry, {s0.theta1, s0.phi});
      for (std::size_t i = 0; i < sc.surfaces.size(); ++i) {
        const double gap = surface_gap(sc.surfaces[i], foot);
        if (gap < 0.0)
          diag.add(index_path("scenario.surfaces", i),
                   "the foot starts inside this surface, at (" + format_number(foot.x()) + ", " +
                       format_number(foot.y()) + ") m, " + format_number(-gap) + " m deep");
      }
      diag.throw_if_any(*file);

      const DynamicsPath dp =
          *path == "coefficients" ? DynamicsPath::coefficients : DynamicsPath::bodies;
      const SimResult res = simulate(limb, sc, dp);
      Json out;
      out["status"] = to_string(res.status);
      out["message"] = res.message;
      out["path"] = to_string(dp);
      out["end_time"] = res.end_time;
      out["steps"] = res.steps;
      out["rhs_evaluations"] = res.rhs_evaluations;
      out["scenario"] = scenario_to_json(sc);
      out["samples"] = Json::array();
      for (const Sample& s : res.samples) out["samples"].push_back(sample_json(s));
      out["events"] = Json::array();
      for (const Event& e : res.events) out["events"].push_back(event_json(e));
      if (!csv->empty()) write_csv(*csv, res.samples);
      std::cout << out.dump(1) << '\n';
      return res.status == SimStatus::step_failure ? 1 : 0;
    };
  });
}

}  // namespace limbmatch::cli
