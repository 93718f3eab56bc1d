// Continuous refinement of a design: optimise an objective subject to the
// coefficient equalities of the match level, the variables' bounds and the
// link constraints, with NLopt or Ipopt behind one problem/report pair
// (the problem itself: design_problem.hpp).
//
// The minimum-mass problem is degenerate (each link collapses to one point
// and the split of its mass is not unique): compare solvers by objective
// value and residuals, never by the returned variables.
#pragma once

#include <string>
#include <vector>

#include "limbmatch/core/cancellation.hpp"
#include "limbmatch/search/design_problem.hpp"
#include "limbmatch/search/design_space.hpp"

namespace limbmatch {

enum class Solver {
  nlopt_slsqp,   // NLopt SLSQP, analytic gradients
  nlopt_cobyla,  // NLopt COBYLA, derivative-free; NLopt turns each equality into
                 // two inequalities, so expect residuals far above SLSQP's
  ipopt,         // Ipopt (TNLP), exact first and second derivatives
};

std::string to_string(Solver s);

// Whether a solver can run here, and if not, why. NLopt's solvers always can.
// Ipopt's backend is a separate module (limbmatch_ipopt.so, built with the
// CMake option LIMBMATCH_WITH_IPOPT) loaded on first use: from
// $LIMBMATCH_IPOPT_MODULE if set, else from lib/limbmatch/ beside the program,
// the build tree or the configured install prefix. Asking about Ipopt loads
// it; the answer is then fixed for the process.
struct SolverAvailability {
  bool available = false;
  std::string detail;  // available: where the backend comes from; otherwise why it cannot run
};
SolverAvailability solver_availability(Solver s);
bool solver_available(Solver s);  // solver_availability(s).available

// How refine_multistart uses the solvers after the first.
enum class RefineCertify {
  best,         // each once per objective, from the first solver's best converged
                // optimum: a second solver's certificate of it (every start when the
                // first solver converged nowhere)
  every_start,  // every solver from every start
};

std::string to_string(RefineCertify c);

struct RefineOptions {
  std::vector<Solver> solvers{Solver::nlopt_slsqp, Solver::ipopt};
  RefineCertify certify = RefineCertify::best;  // refine_multistart only
  std::size_t starts = 4;               // best grid designs used as starts, per objective, >= 1
  double equality_tolerance = 1e-12;    // relative, per matched coefficient: the solvers' target
                                        // (SLSQP/COBYLA constraint tolerance, Ipopt constr_viol_tol)
  double acceptance_tolerance = 1e-9;   // relative residual, and bound/constraint violation in
                                        // [kg] / [m] / [-], above which a finished solve is
                                        // reported `infeasible`
  double objective_tolerance = 1e-12;   // relative change of the objective that stops NLopt;
                                        // Ipopt's overall tolerance `tol` is max(this, 1e-10)
  int max_iterations = 500;             // Ipopt iterations; SLSQP function evaluations, >= 1
  int max_evaluations_derivative_free = 20000;  // COBYLA function evaluations, >= 1
  // The start is another solver's optimum (refine_multistart sets it for its
  // certificates): Ipopt then begins at it rather than inside the bounds.
  bool start_is_optimum = false;
};

enum class RefineStatus {
  converged,       // solver reports success and the result is feasible
  infeasible,      // finished, but equalities or bounds are violated beyond tolerance
  max_iterations,  // stopped by the iteration limit
  failed,          // the solver reported an error (or the start was unusable)
  cancelled,       // stopped by the cancellation token (x is where it stopped)
};

std::string to_string(RefineStatus s);

struct RefineReport {
  Solver solver = Solver::nlopt_slsqp;
  RefineStatus status = RefineStatus::failed;
  std::string message;          // the backend's own status verbatim (or why no solve ran)
  int iterations = 0;           // Ipopt: iterations; NLopt (no iteration counter):
                                // function evaluations, as `evaluations`
  int evaluations = 0;          // objective evaluations
  double seconds = 0.0;         // wall time of the solve [s]
  DesignVector start;           // the start as given
  DesignVector x;               // the refined design (the start if no solve ran)
  double lambda = 1.0;          // similar level: the common factor found [-]; 1 otherwise
  double objective = 0.0;       // objective_value(space, objective, x)
  double max_residual = 0.0;    // max relative residual over the matched coefficients
                                // (a, b, d, e, f, h; full: also k, s; similar: vs lambda x target)
  double max_violation = 0.0;   // largest bound or constraint violation [kg] / [m] / [-], >= 0
};

// Refines one start with one solver. Never throws for numerical trouble: a
// start of the wrong size or outside the bounds (beyond kTieTolerance), link
// lengths that cannot match the target, an unavailable solver (`failed`, with
// solver_availability's reason) and every backend failure come back as a
// status with a message; so do arguments that break validate_refine
// (search/validate.hpp): `failed`, "invalid input: " and the problems.
// `cancel` is polled in every objective evaluation (NLopt) or iteration
// (Ipopt): a request stops the solve there, status `cancelled`.
RefineReport refine(const DesignSpace& space, const Coefficients& target, const MatchSpec& match,
                    const Objective& objective, const DesignVector& start, Solver solver,
                    const RefineOptions& options, const Cancellation* cancel = nullptr);

}  // namespace limbmatch
