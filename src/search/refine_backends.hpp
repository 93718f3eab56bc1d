// The solver backends behind refine() (refine_nlopt.cpp; ipopt_module.cpp,
// which loads the Ipopt module built from refine_ipopt.cpp): internal to the
// search layer.
#pragma once

#include <string>
#include <vector>

#include "limbmatch/search/design_problem.hpp"
#include "limbmatch/search/refine.hpp"

namespace limbmatch {

// The backends' own view of a solve;
// refine() turns it into a RefineReport by re-evaluating the result.
struct SolverOutcome {
  RefineStatus status = RefineStatus::failed;  // converged = the backend claims success
  std::string message;                         // the backend's status name
  int iterations = 0;                          // as RefineReport::iterations
  int evaluations = 0;
  std::vector<double> x;  // all problem variables (with lambda), variable_count entries
};

// x0 must lie within the problem's bounds. `cancel` (may be null) stops the
// solve from inside its callbacks: status cancelled.
SolverOutcome solve_nlopt(const DesignProblem& problem, const std::vector<double>& x0,
                          Solver solver, const RefineOptions& options,
                          const Cancellation* cancel);
// Loads the Ipopt module on first use; `failed` with the reason if it cannot.
SolverOutcome solve_ipopt(const DesignProblem& problem, const std::vector<double>& x0,
                          const RefineOptions& options, const Cancellation* cancel);
SolverAvailability ipopt_availability();

}  // namespace limbmatch
