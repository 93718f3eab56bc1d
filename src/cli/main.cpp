// limbmatch: design search for biomechanically equivalent prosthetic limbs.
#include <iostream>
#include <string_view>

#include "commands.hpp"
#include "limbmatch/io/json_input.hpp"
#include "limbmatch/core/version.hpp"

int main(int argc, char** argv) {
  if (argc >= 2 && std::string_view(argv[1]) == "serve")
    return limbmatch::cli::run_serve(argc - 2, argv + 2);
  // The documents go to std::cout alone (C stdio writes only to stderr): its
  // own buffer, not a stdio call per piece (a swing's 150 kB answer was a
  // tenth of `limbmatch simulate`'s CPU in stdio).
  std::ios::sync_with_stdio(false);
  CLI::App app{"limbmatch: find prosthesis designs that swing like a healthy limb"};
  app.require_subcommand(1);
  app.set_version_flag("--version", LIMBMATCH_VERSION);
  limbmatch::cli::Action action;
  limbmatch::cli::add_coeffs(app, action);
  limbmatch::cli::add_modes(app, action);
  limbmatch::cli::add_simulate(app, action);
  limbmatch::cli::add_search(app, action);
  limbmatch::cli::add_run(app, action);
  limbmatch::cli::add_serve(app);
  limbmatch::cli::add_report(app, action);
  return limbmatch::cli::parse_and_run(app, action, argc, argv);
}
