// `limbmatch coeffs FILE` and `limbmatch modes FILE`: a limb's coefficients
// and its small-oscillation normal modes.
#include <cmath>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "limbmatch/io/coefficients_json.hpp"
#include "limbmatch/io/limb_json.hpp"

namespace limbmatch::cli {

void add_coeffs(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "coeffs", "Print a limb's coefficients a b d e f h k s (SI units) as JSON");
  auto file = std::make_shared<std::string>();
  cmd->footer(help_footer(
      "limbmatch coeffs problems/sys_h.json",
      "a limb file (JSON: {\"thigh\": {\"length\", \"masses\", \"segments\", \"cones\"}, "
      "\"shank\": {...}}) or a design job (its reference limb).",
      "0 success; 2 bad input (named by JSON path on stderr) or a bad command line"));
  cmd->add_option("FILE", *file, "limb file, or a design job (its reference limb)")->required();
  cmd->callback([&action, file] {
    action = [file] {
      const Limb limb = load_limb_file(*file);
      std::cout << coefficients_json(coefficients(limb)).dump(2) << '\n';
      return 0;
    };
  });
}

void add_modes(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "modes", "Print the small-oscillation normal modes of a limb (knee free) as JSON");
  auto file = std::make_shared<std::string>();
  auto gravity = std::make_shared<double>(9.81);
  cmd->footer(help_footer(
      "limbmatch modes problems/sys_h.json --gravity 9.81",
      "a limb file (JSON, as for coeffs) or a design job (its reference limb).",
      "0 success; 2 bad input (named by JSON path on stderr) or a bad command line"));
  cmd->add_option("FILE", *file, "limb file, or a design job (its reference limb)")->required();
  cmd->add_option("--gravity", *gravity, "gravitational acceleration [m/s^2]")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& text) {
            double g = 0.0;
            try {
              g = std::stod(text);
            } catch (const std::exception&) {
              return std::string("must be a number; got ") + text;
            }
            return gravity_problem(g).empty()
                       ? std::string()
                       : "must be a finite number > 0 m/s^2; got " + text;
          },
          "G > 0", "finite positive gravity"));
  cmd->callback([&action, file, gravity] {
    action = [file, gravity] {
      const Limb limb = load_limb_file(*file);
      std::cout << modes_json(coefficients(limb), *gravity).dump(2) << '\n';
      return 0;
    };
  });
}

}  // namespace limbmatch::cli
