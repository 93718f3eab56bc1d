// The limbmatch subcommands. Each add_* registers one subcommand whose action
// returns the process exit code: 0 success, 1 a run that failed or was
// interrupted, 2 bad input.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "limbmatch/app/run.hpp"

namespace limbmatch::cli {

using Action = std::function<int()>;

// Sets `action` when the subcommand is chosen on the command line.
void add_coeffs(CLI::App& app, Action& action);
void add_modes(CLI::App& app, Action& action);
void add_simulate(CLI::App& app, Action& action);  // src/cli/simulate.cpp
void add_search(CLI::App& app, Action& action);    // src/cli/search.cpp
void add_run(CLI::App& app, Action& action);       // src/cli/run.cpp: run, validate
void add_serve(CLI::App& app, Action& action);     // src/cli/serve.cpp

// Shared by `run` and `search` (src/cli/run.cpp).
// The --threads option: absent (-1) = the job's search.threads, 0 = all cores.
void add_threads_option(CLI::App& cmd, int& threads);
std::optional<int> threads_override(int threads);
// Progress on stderr ("\rsearch    42.0%"), only when stderr is a terminal and
// not `quiet`; finish_progress() clears the line.
std::function<void(const std::string&, double)> terminal_progress(bool quiet);
void finish_progress(bool quiet);
// "search, refine", or "nothing".
std::string finished_phases(const RunReport& report);
// One line per objective: the answer's masses, its saving against the
// healthy leg, its label and the grid's best when refinement beat it.
std::vector<std::string> answer_lines(const Job& job, const RunReport& report);

}  // namespace limbmatch::cli
