#include "limbmatch/io/simulation_json.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <sstream>
#include <stdexcept>

#include "limbmatch/dynamics/dynamics.hpp"
#include "limbmatch/io/json_writer.hpp"
#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/io/output_files.hpp"
#include "limbmatch/io/scenario_json.hpp"

namespace limbmatch {

namespace {

Json pair_json(const Vec2& v) { return Json::array({v.x(), v.y()}); }

Json state_json(const SwingState& s, bool locked) {
  return {{"hip", s.theta1},          {"knee", s.knee()},          {"shank", s.phi},
          {"hip_rate", s.theta1_rate}, {"knee_rate", s.knee_rate()}, {"shank_rate", s.phi_rate},
          {"locked", locked}};
}

// sample_json(s) as the writer's pieces, a Json built for none: a swing's
// samples are most of its document. Keys in nlohmann's (sorted) order, so
// that the text is the dump of sample_json's.
void write_sample(JsonWriter& w, const Sample& s) {
  const auto pair = [&w](const char* key, const Vec2& v) {
    w.key(key);
    w.begin_array();
    w.number(v.x());
    w.number(v.y());
    w.end_array();
  };
  const auto number = [&w](const char* key, double x) {
    w.key(key);
    w.number(x);
  };
  w.begin_object();
  number("energy", s.energy);
  pair("foot", s.foot);
  number("hip", s.state.theta1);
  number("hip_acc", s.theta1_acc);
  pair("hip_force", s.forces.hip);
  pair("hip_force_link", s.forces.hip_link);
  number("hip_rate", s.state.theta1_rate);
  number("knee", s.state.knee());
  number("knee_acc", s.knee_acc());
  pair("knee_force", s.forces.knee);
  pair("knee_force_link", s.forces.knee_link);
  number("knee_rate", s.state.knee_rate());
  w.key("locked");
  w.boolean(s.locked);
  number("shank", s.state.phi);
  number("shank_acc", s.phi_acc);
  number("shank_rate", s.state.phi_rate);
  number("t", s.t);
  w.end_object();
}

}  // namespace

SimulationFile parse_simulation(const Json& doc, Diagnostics& diag) {
  SimulationFile file;
  ObjectReader r(doc, "", diag);
  file.description = r.string("description", "");
  if (const Json* l = r.member("limb", true)) file.limb = parse_limb(*l, "limb", diag);
  if (const Json* s = r.member("scenario", true))
    file.scenario = parse_scenario(*s, "scenario", diag);
  r.finish();
  if (!diag.empty()) return file;
  check_foot_clearance(file.limb, file.scenario, "scenario", diag);
  return file;
}

void check_foot_clearance(const Limb& limb, const Scenario& sc, const std::string& scenario_path,
                          Diagnostics& diag) {
  const SwingModel geometry = swing_model(limb, sc.gravity);
  const SwingState s0 = initial_state(sc.initial);
  const Vec2 foot = foot_position(geometry, {s0.theta1, s0.phi});
  const std::string surfaces = join_path(scenario_path, "surfaces");
  for (std::size_t i = 0; i < sc.surfaces.size(); ++i) {
    const double gap = surface_gap(sc.surfaces[i], foot);
    if (gap < 0.0)
      diag.add(index_path(surfaces, i),
               "the foot starts inside this surface, at (" + format_number(foot.x()) + ", " +
                   format_number(foot.y()) + ") m, " + format_number(-gap) + " m deep");
  }
}

SimulationFile load_simulation_file(const std::string& filename) {
  const Json doc = load_json_file(filename);
  Diagnostics diag;
  SimulationFile file = parse_simulation(doc, diag);
  diag.throw_if_any(filename);
  return file;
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

void write_simulation_json(std::ostream& os, const SimResult& result, const Scenario& sc,
                           DynamicsPath path, int indent) {
  Json head;
  head["status"] = to_string(result.status);
  head["message"] = result.message;
  head["path"] = to_string(path);
  head["end_time"] = result.end_time;
  head["steps"] = result.steps;
  head["rhs_evaluations"] = result.rhs_evaluations;
  head["scenario"] = scenario_to_json(sc);
  head["samples"] = Json::array();  // placeholders: their keys' places in the order
  head["events"] = Json::array();
  JsonWriter w(os, indent);
  w.begin_object();
  for (const auto& [k, v] : head.items()) {
    w.key(k);
    if (k == "samples") {
      w.begin_array();
      for (const Sample& s : result.samples) write_sample(w, s);
      w.end_array();
    } else if (k == "events") {
      w.begin_array();
      for (const Event& e : result.events) w.value(event_json(e));
      w.end_array();
    } else {
      w.value(v);
    }
  }
  w.end_object();
}

void write_samples_csv(std::ostream& out, const std::vector<Sample>& samples) {
  out << "t,hip,knee,shank,hip_rate,knee_rate,shank_rate,hip_acc,knee_acc,shank_acc,energy,"
         "hip_force_x,hip_force_y,knee_force_x,knee_force_y,hip_force_radial,"
         "hip_force_tangential,knee_force_radial,knee_force_tangential,foot_x,foot_y,locked\n";
  // A line at a time into one buffer: format_number's text (the shortest
  // that reads back), without a string and a stream insertion per number.
  char line[22 * 32];
  for (const Sample& s : samples) {
    char* p = line;
    for (double x : {s.t, s.state.theta1, s.state.knee(), s.state.phi, s.state.theta1_rate,
                     s.state.knee_rate(), s.state.phi_rate, s.theta1_acc, s.knee_acc(), s.phi_acc,
                     s.energy, s.forces.hip.x(), s.forces.hip.y(), s.forces.knee.x(),
                     s.forces.knee.y(), s.forces.hip_link.x(), s.forces.hip_link.y(),
                     s.forces.knee_link.x(), s.forces.knee_link.y(), s.foot.x(), s.foot.y()}) {
      p = std::to_chars(p, line + sizeof line, x).ptr;  // at most 24 characters
      *p++ = ',';
    }
    *p++ = s.locked ? '1' : '0';
    *p++ = '\n';
    out.write(line, p - line);
  }
}

std::string samples_csv(const std::vector<Sample>& samples) {
  std::ostringstream out;
  write_samples_csv(out, samples);
  return out.str();
}

void write_samples_csv(const std::string& filename, const std::vector<Sample>& samples) {
  try {
    write_file_atomically(filename, [&](std::ostream& os) { write_samples_csv(os, samples); });
  } catch (const std::runtime_error&) {
    throw InputError(filename, {{"", "cannot write the file"}});
  }
}

namespace {

constexpr std::array<const char*, 20> kSampleColumns = {
    "t",           "hip",         "shank",          "hip_rate",          "shank_rate",
    "hip_acc",     "shank_acc",   "energy",         "hip_force_x",       "hip_force_y",
    "knee_force_x", "knee_force_y", "hip_force_radial", "hip_force_tangential",
    "knee_force_radial", "knee_force_tangential", "foot_x", "foot_y", "locked", "knee"};

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

std::vector<Sample> read_samples_csv(std::istream& in) {
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("line 1: no header row");
  const std::vector<std::string> header = split_csv_line(line);
  // Column of each name in kSampleColumns ("knee" only to check the header).
  std::array<std::size_t, kSampleColumns.size()> column{};
  for (std::size_t k = 0; k < kSampleColumns.size(); ++k) {
    const auto at = std::find(header.begin(), header.end(), kSampleColumns[k]);
    if (at == header.end())
      throw std::runtime_error(std::string("line 1: no column ") + kSampleColumns[k]);
    column[k] = static_cast<std::size_t>(at - header.begin());
  }
  std::vector<Sample> samples;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    std::array<double, kSampleColumns.size()> v{};
    for (std::size_t k = 0; k < v.size(); ++k) {
      const std::string& cell = column[k] < cells.size() ? cells[column[k]] : std::string();
      const char* end = cell.data() + cell.size();
      const auto [ptr, ec] = std::from_chars(cell.data(), end, v[k]);
      if (ec != std::errc() || ptr != end || cell.empty())
        throw std::runtime_error("line " + std::to_string(number) + ": column " +
                                 kSampleColumns[k] + " is not a number");
    }
    Sample s;
    s.t = v[0];
    s.state = {v[1], v[2], v[3], v[4]};
    s.theta1_acc = v[5];
    s.phi_acc = v[6];
    s.energy = v[7];
    s.forces.hip = {v[8], v[9]};
    s.forces.knee = {v[10], v[11]};
    s.forces.hip_link = {v[12], v[13]};
    s.forces.knee_link = {v[14], v[15]};
    s.foot = {v[16], v[17]};
    s.locked = v[18] != 0.0;
    samples.push_back(s);
  }
  return samples;
}

}  // namespace limbmatch
