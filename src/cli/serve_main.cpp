// limbmatch-serve: the solver service as a program of its own (what
// `limbmatch serve` runs), so that the service's libraries load only here.

#include "commands.hpp"
#include "limbmatch/core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"limbmatch serve: the solver service, design jobs and small calls over HTTP "
               "(README \"Service\")"};
  app.name("limbmatch serve");
  app.set_version_flag("--version", LIMBMATCH_VERSION);
  limbmatch::cli::Action action;
  limbmatch::cli::configure_serve(app, action);
  return limbmatch::cli::parse_and_run(app, action, argc, argv);
}
