// The simulation file of `limbmatch simulate` (README "Simulating a swing")
// and the documents of a simulation's result.
//
//   { "description": "...", "limb": { limb object }, "scenario": { scenario object } }
//
// Read and checked here (every problem with its JSON path, including a foot
// that starts inside a surface); the result goes out as JSON (samples and
// events streamed one by one) and its samples as CSV.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "limbmatch/io/json_input.hpp"
#include "limbmatch/model/limb.hpp"
#include "limbmatch/sim/scenario.hpp"
#include "limbmatch/sim/simulate.hpp"

namespace limbmatch {

struct SimulationFile {
  std::string description;
  Limb limb;
  Scenario scenario;
};

// Reads a simulation document; every problem goes to `diag`.
SimulationFile parse_simulation(const Json& doc, Diagnostics& diag);
// The foot must start clear of every surface: a problem at
// `<scenario_path>.surfaces[i]` for each it starts inside. For a valid limb
// and scenario; parse_simulation calls it once both read without problems.
void check_foot_clearance(const Limb& limb, const Scenario& sc, const std::string& scenario_path,
                          Diagnostics& diag);
// Reads a simulation file; throws InputError naming the file and every problem.
SimulationFile load_simulation_file(const std::string& filename);

Json sample_json(const Sample& s);
Json event_json(const Event& e);

// The result document: status, message, path, end time, step and evaluation
// counts, the resolved scenario, the samples and the events, with the layout
// of nlohmann's dump(indent).
void write_simulation_json(std::ostream& os, const SimResult& result, const Scenario& sc,
                           DynamicsPath path, int indent = 1);

// Samples as CSV with a header row (t, angles, rates, accelerations, energy,
// forces in the world and link frames, foot, locked).
std::string samples_csv(const std::vector<Sample>& samples);
void write_samples_csv(std::ostream& os, const std::vector<Sample>& samples);  // streamed
// Writes samples_csv atomically; a file that cannot be written is bad input
// (InputError naming it).
void write_samples_csv(const std::string& filename, const std::vector<Sample>& samples);
// The samples of a CSV that write_samples_csv wrote (columns found by their
// header names, so a file with more columns reads too; the knee columns are
// derived and not read). Throws std::runtime_error naming the line and the
// column that does not read.
std::vector<Sample> read_samples_csv(std::istream& in);

}  // namespace limbmatch
