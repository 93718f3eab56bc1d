// limbmatch-serve: the solver service as a program of its own (what
// `limbmatch serve` runs), so that the service's libraries load only here.
#include <iostream>

#include "commands.hpp"
#include "limbmatch/core/input_error.hpp"
#include "limbmatch/core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"limbmatch serve: the solver service, design jobs and small calls over HTTP "
               "(README \"Service\")"};
  app.name("limbmatch serve");
  app.set_version_flag("--version", LIMBMATCH_VERSION);
  limbmatch::cli::Action action;
  limbmatch::cli::configure_serve(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    return action ? action() : 2;
  } catch (const limbmatch::InputError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "limbmatch: " << e.what() << '\n';
    return 1;
  }
}
