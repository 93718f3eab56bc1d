// The limbmatch subcommands. Each add_* registers one subcommand whose action
// returns the process exit code: 0 success, 1 a run that failed or was
// interrupted, 2 bad input.
#pragma once

#include <functional>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "limbmatch/app/run.hpp"
#include "limbmatch/core/input_error.hpp"

namespace limbmatch::cli {

using Action = std::function<int()>;

// Sets `action` when the subcommand is chosen on the command line.
void add_coeffs(CLI::App& app, Action& action);
void add_modes(CLI::App& app, Action& action);
void add_simulate(CLI::App& app, Action& action);  // src/cli/simulate.cpp
void add_search(CLI::App& app, Action& action);    // src/cli/search.cpp
void add_run(CLI::App& app, Action& action);       // src/cli/run.cpp: run, validate
// `limbmatch serve` is the program limbmatch-serve beside limbmatch, so that
// no other command loads the service's libraries (HTTP, SQLite, TLS):
// add_serve() lists it in the help, run_serve() replaces this process with
// limbmatch-serve and its arguments (src/cli/serve_exec.cpp), and
// configure_serve() gives limbmatch-serve its options and action
// (src/cli/serve.cpp).
void add_serve(CLI::App& app);
int run_serve(int argc, char** argv);
void configure_serve(CLI::App& cmd, Action& action);
void add_report(CLI::App& app, Action& action);    // src/cli/report.cpp

// Parses the command line into `app` and runs the chosen action: the exit
// code of both programs' main() (2 for bad arguments or input, 1 for a
// failure, the action's code otherwise).
inline int parse_and_run(CLI::App& app, const Action& action, int argc, char** argv) {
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

// The --help footer of a subcommand: an example, the input it reads and the
// exit codes (src/cli/run.cpp).
std::string help_footer(const std::string& example, const std::string& input,
                        const std::string& exit_codes);
// The exit codes of a command that reads a file and runs something.
extern const char* const kExitCodes;

// Shared by `run` and `search` (src/cli/run.cpp).
// The --threads option: absent (-1) = the job's search.threads, 0 = all cores.
void add_threads_option(CLI::App& cmd, int& threads);
std::optional<int> threads_override(int threads);
// Progress on stderr. The --progress option: "terminal" (a line redrawn in
// place, "\rsearch    42.0%  ETA 1m05s", only when stderr is a terminal),
// "json" (one JSON object per line, always: README "Progress") or "none".
using ProgressSink = std::function<void(const std::string& phase, double fraction)>;
void add_progress_option(CLI::App& cmd, std::string& mode);
// The sink for a mode (empty for "none", and for "terminal" off a
// terminal). Lines are throttled to 10 a second besides each phase's first
// and last; fractions never go backwards.
ProgressSink progress_sink(const std::string& mode, std::ostream& out = std::cerr);
// finish_progress() clears the terminal's line.
void finish_progress(const std::string& mode);
// "search, refine", or "nothing".
std::string finished_phases(const RunReport& report);
// One line per objective: the answer's masses, its saving against the
// healthy leg, its label and the grid's best when refinement beat it.
std::vector<std::string> answer_lines(const Job& job, const RunReport& report);

}  // namespace limbmatch::cli
