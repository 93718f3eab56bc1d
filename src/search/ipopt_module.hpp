// The one entry point of the Ipopt backend module (limbmatch_ipopt.so, built
// from refine_ipopt.cpp and loaded on first use by ipopt_module.cpp): plain C
// types only, a dense NLP given by callbacks, and no exception crossing it.
// The module links Ipopt and nothing of limbmatch; the search layer links no
// Ipopt. Internal to the search layer.
#pragma once

#include <stddef.h>

// Raised whenever a struct below or the meaning of a field changes; the module
// refuses a call of another version (and the loader a module of another).
#define LIMBMATCH_IPOPT_ABI 3
#define LIMBMATCH_IPOPT_ENTRY "limbmatch_ipopt_solve"

extern "C" {

// min f(x) subject to x_lower <= x <= x_upper, g_lower <= g(x) <= g_upper
// (|bound| >= 1e19 is no bound). Derivatives are dense and row-major.
struct limbmatch_nlp {
  size_t n;  // variables
  size_t m;  // constraints
  const double* x_lower;  // n entries
  const double* x_upper;  // n
  const double* g_lower;  // m
  const double* g_upper;  // m
  const double* x0;       // n, within the bounds
  const void* context;    // passed to every callback
  double (*objective)(const void* context, const double* x);
  void (*gradient)(const void* context, const double* x, double* grad);   // n
  void (*constraints)(const void* context, const double* x, double* g);   // m
  void (*jacobian)(const void* context, const double* x, double* jac);    // m x n
  // sigma * Hessian(f) + sum_j mult[j] * Hessian(g_j), n x n, symmetric.
  void (*hessian)(const void* context, const double* x, double sigma, const double* mult,
                  double* hess);
  // Polled once per iteration (may be NULL): nonzero stops the solve there,
  // status LIMBMATCH_NLP_CANCELLED.
  int (*should_stop)(const void* context);
};

struct limbmatch_ipopt_settings {
  double tol;              // Ipopt's `tol`
  double constr_viol_tol;  // Ipopt's `constr_viol_tol`
  int max_iter;            // Ipopt's `max_iter`, >= 1
  int warm_start;          // nonzero: x0 is another solver's optimum (begin at it)
};

enum limbmatch_nlp_status {
  LIMBMATCH_NLP_CONVERGED = 0,       // Solve_Succeeded or Solved_To_Acceptable_Level
  LIMBMATCH_NLP_INFEASIBLE = 1,      // Infeasible_Problem_Detected
  LIMBMATCH_NLP_MAX_ITERATIONS = 2,  // iteration or time limit
  LIMBMATCH_NLP_FAILED = 3,          // anything else, or an exception inside Ipopt
  LIMBMATCH_NLP_CANCELLED = 4,       // should_stop asked for it (User_Requested_Stop)
};

struct limbmatch_nlp_outcome {
  int status;        // a limbmatch_nlp_status
  int iterations;    // Ipopt's iteration count
  int evaluations;   // objective evaluations
  double* x;         // n entries owned by the caller: the final point (x0 if none)
  char message[160];  // Ipopt's status name, or why no solve ran; NUL-terminated
};

// Solves `nlp` with Ipopt. Returns 0 (and touches nothing) when `abi` is not
// LIMBMATCH_IPOPT_ABI, 1 otherwise; every failure is reported in `out`. With
// `nlp` NULL it only answers whether it speaks `abi` (the loader's probe).
typedef int (*limbmatch_ipopt_solve_fn)(int abi, const limbmatch_nlp* nlp,
                                        const limbmatch_ipopt_settings* settings,
                                        limbmatch_nlp_outcome* out);
}
