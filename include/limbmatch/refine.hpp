// Continuous refinement of a design: optimise an objective subject to the
// coefficient equalities of the match level, the variables' bounds and the
// link constraints, with NLopt or Ipopt behind one problem/report pair.
#pragma once

#include <string>
#include <vector>

#include "limbmatch/design_space.hpp"

namespace limbmatch {

enum class Solver {
  nlopt_slsqp,   // NLopt SLSQP, analytic gradients
  nlopt_cobyla,  // NLopt COBYLA, derivative-free
  ipopt,         // Ipopt (TNLP), exact first and second derivatives
};

std::string to_string(Solver s);

struct RefineOptions {
  std::vector<Solver> solvers{Solver::nlopt_slsqp, Solver::ipopt};
  std::size_t starts = 4;              // best grid designs used as starts, per objective
  double equality_tolerance = 1e-12;   // relative, on each matched coefficient
  double objective_tolerance = 1e-12;  // relative change that stops the solver
  int max_iterations = 500;
};

enum class RefineStatus {
  converged,       // solver reports success and the result is feasible
  infeasible,      // finished, but equalities or bounds are violated beyond tolerance
  max_iterations,  // stopped by the iteration limit
  failed,          // the solver reported an error
};

std::string to_string(RefineStatus s);

struct RefineReport {
  Solver solver = Solver::nlopt_slsqp;
  RefineStatus status = RefineStatus::failed;
  std::string message;          // the backend's own status, verbatim
  int iterations = 0;
  double seconds = 0.0;
  DesignVector start;
  DesignVector x;               // the refined design
  double lambda = 1.0;          // similar level: the common factor found
  double objective = 0.0;       // objective_value(space, objective, x)
  double max_residual = 0.0;    // max relative residual over the matched coefficients
  double max_violation = 0.0;   // largest bound or constraint violation [SI]
};

// Refines one start with one solver.
RefineReport refine(const DesignSpace& space, const Coefficients& target, const MatchSpec& match,
                    const Objective& objective, const DesignVector& start, Solver solver,
                    const RefineOptions& options);

}  // namespace limbmatch
