// How a design search grids and solves its space, and how it reports
// progress: the options shared by the enumeration, the count and the search.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace limbmatch {

// Free masses per link the grid method supports.
inline constexpr std::size_t kMaxFreePerLink = 4;

enum class SearchMethod {
  eliminate,  // grid some variables, solve the others exactly (no tolerance)
  grid,       // grid every variable, keep points within a relative tolerance
};

enum class SolveFor {
  masses,     // eliminate: grid the position variables, solve the masses
  positions,  // eliminate: grid the masses, solve the positions (closed form)
};

std::string to_string(SearchMethod m);
std::string to_string(SolveFor s);

struct SearchOptions {
  SearchMethod method = SearchMethod::eliminate;
  SolveFor solve = SolveFor::masses;
  double position_step = 0.05;  // grid step of every position/offset variable [m], > 0
  double mass_step = 0.1;       // grid step of every mass variable [kg], > 0 (grid method)
  double tolerance = 1e-3;      // grid method: max relative coefficient residual, > 0
  std::size_t sample = 20;      // size of the deterministic sample of solutions kept
  std::size_t max_pareto = 200; // Pareto designs reported, >= 1: a larger non-dominated set is
                                // thinned evenly along total mass (search.hpp)
  int threads = 0;              // worker threads, 0 = all cores (at most the cores, threads.hpp)
  double max_points = 1e11;     // a larger grid is refused (the CLI's --force overrides)
};

// A progress sink: called with the fraction done, in [0, 1], from any thread
// (serialised). It only listens; to stop a computation, request its
// Cancellation (core/cancellation.hpp).
using ProgressCallback = std::function<void(double fraction)>;

}  // namespace limbmatch
