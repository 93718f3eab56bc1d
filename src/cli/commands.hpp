// The limbmatch subcommands. Each add_* registers one subcommand whose action
// returns the process exit code: 0 success, 1 a run that failed, 2 bad input.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace limbmatch::cli {

using Action = std::function<int()>;

// Sets `action` when the subcommand is chosen on the command line.
void add_coeffs(CLI::App& app, Action& action);
void add_modes(CLI::App& app, Action& action);
void add_simulate(CLI::App& app, Action& action);  // src/cli/simulate.cpp
void add_search(CLI::App& app, Action& action);    // src/cli/search.cpp
void add_run(CLI::App& app, Action& action);       // src/cli/run.cpp: run, validate

}  // namespace limbmatch::cli
