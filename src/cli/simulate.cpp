// `limbmatch simulate FILE [--csv OUT.csv] [--path coefficients|bodies]`: the
// hybrid swing of a limb under a scenario, samples and event log as JSON.
// Ctrl-C stops it (exit 1, nothing printed or written).
#include <iostream>

#include "commands.hpp"
#include "interrupt.hpp"
#include "limbmatch/io/simulation_json.hpp"
#include "limbmatch/sim/simulate.hpp"

namespace limbmatch::cli {

void add_simulate(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "simulate",
      "Simulate a limb's hybrid swing (knee lock, foot contacts); print samples and events as "
      "JSON");
  auto file = std::make_shared<std::string>();
  auto csv = std::make_shared<std::string>();
  auto path = std::make_shared<std::string>("bodies");
  cmd->footer(help_footer(
      "limbmatch simulate problems/sys_h_swing.json --csv swing.csv",
      "a simulation file (JSON): {\"limb\": <limb object, as in limb files>, \"scenario\": "
      "{initial state, duration, sample_interval, gravity, ...}} (README \"Simulating a swing\").",
      "0 success; 1 the integration failed, ran out of steps or was interrupted (Ctrl-C); 2 bad "
      "input (named by JSON path on stderr) or a bad command line"));
  cmd->add_option("FILE", *file, "JSON file {\"limb\": <limb object>, \"scenario\": {...}}")
      ->required();
  cmd->add_option("--csv", *csv, "also write the samples as CSV (with a header row) to this file");
  cmd->add_option("--path", *path,
                  "dynamics path: bodies (default: assembled from the limb's own masses and "
                  "segments) or coefficients (from a, b, d, e, f)")
      ->check(CLI::IsMember({"coefficients", "bodies"}));
  cmd->callback([&action, file, csv, path] {
    action = [file, csv, path] {
      const SimulationFile input = load_simulation_file(*file);
      const DynamicsPath dp =
          *path == "coefficients" ? DynamicsPath::coefficients : DynamicsPath::bodies;
      Cancellation cancel;
      SimResult res;
      {
        const InterruptScope interrupts(cancel);
        res = simulate(input.limb, input.scenario, dp, &cancel);
      }
      if (res.status == SimStatus::cancelled) {
        std::cerr << "limbmatch: interrupted; nothing printed\n";
        return 1;
      }
      if (!csv->empty()) write_samples_csv(*csv, res.samples);
      write_simulation_json(std::cout, res, input.scenario, dp, 1);
      std::cout << '\n';
      return res.status == SimStatus::step_failure || res.status == SimStatus::step_budget ? 1 : 0;
    };
  });
}

}  // namespace limbmatch::cli
