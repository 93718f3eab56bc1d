// The Ipopt backend behind refine(): the module limbmatch_ipopt.so, found and
// loaded (dlopen) on the first call that needs it, so that a process that
// never refines with Ipopt never loads Ipopt, MUMPS, LAPACK or gfortran.
//
// Where the module is looked for, in order:
//   1. $LIMBMATCH_IPOPT_MODULE, if set (then nothing else);
//   2. beside the program, as installed: <program dir>/LIMBMATCH_IPOPT_RELATIVE
//      (bin/../lib/limbmatch/limbmatch_ipopt.so), wherever the prefix was moved;
//   3. the build tree that compiled this file (build/lib/limbmatch/);
//   4. the install prefix configured for that build (CMAKE_INSTALL_PREFIX).
#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

#include "ipopt_module.hpp"
#include "refine_backends.hpp"

// LIMBMATCH_WITH_IPOPT and the module's locations LIMBMATCH_IPOPT_RELATIVE,
// _BUILD and _INSTALL come from the build (src/CMakeLists.txt).
#ifndef LIMBMATCH_WITH_IPOPT
#define LIMBMATCH_WITH_IPOPT 0
#endif

namespace limbmatch {

namespace {

namespace fs = std::filesystem;

struct Module {
  limbmatch_ipopt_solve_fn solve = nullptr;
  std::string detail;  // loaded: its path; otherwise why not
};

#if LIMBMATCH_WITH_IPOPT
// The file holding this code, links resolved: the program, or the shared
// object it was linked into. dladdr names the main program by its argv[0], so
// anything but an absolute path falls back on /proc/self/exe.
fs::path this_binary() {
  Dl_info info{};
  static const int anchor = 0;
  std::error_code ec;
  if (dladdr(&anchor, &info) != 0 && info.dli_fname && info.dli_fname[0] == '/')
    if (fs::path p = fs::canonical(info.dli_fname, ec); !ec) return p;
  return fs::read_symlink("/proc/self/exe", ec);
}
#endif

// Loads one candidate; `why` gets the reason if it cannot be used.
limbmatch_ipopt_solve_fn open_module(const std::string& path, std::string& why) {
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = dlerror();
    why = e ? e : "dlopen failed";
    return nullptr;
  }
  auto solve = reinterpret_cast<limbmatch_ipopt_solve_fn>(dlsym(handle, LIMBMATCH_IPOPT_ENTRY));
  if (!solve) {
    why = path + ": no entry point " LIMBMATCH_IPOPT_ENTRY;
  } else if (solve(LIMBMATCH_IPOPT_ABI, nullptr, nullptr, nullptr) != 1) {
    why = path + ": a module of another limbmatch version (interface " +
          std::to_string(LIMBMATCH_IPOPT_ABI) + " wanted)";
  } else {
    return solve;  // kept loaded for the life of the process
  }
  dlclose(handle);
  return nullptr;
}

Module load_module() {
  Module m;
  if (const char* env = std::getenv("LIMBMATCH_IPOPT_MODULE"); env && *env) {
    std::string why;
    m.solve = open_module(env, why);
    m.detail = m.solve ? std::string(env)
                       : "LIMBMATCH_IPOPT_MODULE=" + std::string(env) + ": " + why;
    return m;
  }
#if LIMBMATCH_WITH_IPOPT
  std::vector<std::string> candidates;
  if (const fs::path self = this_binary(); !self.empty())
    candidates.push_back((self.parent_path() / LIMBMATCH_IPOPT_RELATIVE).lexically_normal());
  candidates.push_back(LIMBMATCH_IPOPT_BUILD);
  candidates.push_back(LIMBMATCH_IPOPT_INSTALL);
  std::string tried, failures;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const std::string& path = candidates[i];
    if (std::find(candidates.begin(), candidates.begin() + i, path) != candidates.begin() + i)
      continue;
    tried += (tried.empty() ? "" : ", ") + path;
    std::error_code ec;
    if (!fs::exists(path, ec)) continue;
    std::string why;
    if ((m.solve = open_module(path, why))) {
      m.detail = path;
      return m;
    }
    failures += "; " + why;
  }
  m.detail = "the Ipopt module could not be loaded (looked for " + tried + failures +
             "); set LIMBMATCH_IPOPT_MODULE to its path";
#else
  m.detail = "this limbmatch was built without Ipopt (LIMBMATCH_WITH_IPOPT=OFF or Ipopt not "
             "found); LIMBMATCH_IPOPT_MODULE may name a module built elsewhere";
#endif
  return m;
}

const Module& ipopt_module() {
  static const Module m = load_module();  // once, thread-safe
  return m;
}

// The design problem's callbacks, as the module's C interface takes them.
struct Context {
  const DesignProblem* problem;
  const Cancellation* cancel;
};
const DesignProblem& problem_of(const void* c) { return *static_cast<const Context*>(c)->problem; }
int should_stop_cb(const void* c) { return cancelled(static_cast<const Context*>(c)->cancel); }
double objective_cb(const void* c, const double* x) { return problem_objective(problem_of(c), x); }
void gradient_cb(const void* c, const double* x, double* g) {
  problem_objective_gradient(problem_of(c), x, g);
}
void constraints_cb(const void* c, const double* x, double* g) {
  problem_constraints(problem_of(c), x, g);
}
void jacobian_cb(const void* c, const double* x, double* j) {
  problem_jacobian(problem_of(c), x, j);
}
void hessian_cb(const void* c, const double* x, double sigma, const double* mult, double* h) {
  problem_lagrangian_hessian(problem_of(c), x, sigma, mult, h);
}

}  // namespace

SolverAvailability ipopt_availability() {
  const Module& m = ipopt_module();
  return {m.solve != nullptr, m.detail};
}

SolverOutcome solve_ipopt(const DesignProblem& problem, const std::vector<double>& x0,
                          const RefineOptions& options, const Cancellation* cancel) {
  SolverOutcome out;
  out.x = x0;
  const Module& module = ipopt_module();
  if (!module.solve) {
    out.message = "Ipopt is not available: " + module.detail;
    return out;
  }
  // Equalities are = 0; the link inequalities scaled by their link's length
  // (Ipopt takes |bound| >= 1e19 as no bound).
  const std::size_t meq = problem.equalities.size();
  std::vector<double> gl(problem.constraint_count(), 0.0), gu(problem.constraint_count(), 0.0);
  for (std::size_t i = meq; i < gl.size(); ++i) {
    const LinkInequality& g = problem.inequalities[i - meq];
    gl[i] = std::isfinite(g.lo) ? g.lo / g.length : -1e20;
    gu[i] = std::isfinite(g.hi) ? g.hi / g.length : 1e20;
  }
  const Context context{&problem, cancel};
  const limbmatch_nlp nlp{problem.variable_count, problem.constraint_count(),
                          problem.lower.data(),   problem.upper.data(),
                          gl.data(),              gu.data(),
                          x0.data(),              &context,
                          objective_cb,           gradient_cb,
                          constraints_cb,         jacobian_cb,
                          hessian_cb,             should_stop_cb};
  const limbmatch_ipopt_settings settings{std::max(options.objective_tolerance, 1e-10),
                                          options.equality_tolerance, options.max_iterations,
                                          options.start_is_optimum ? 1 : 0};
  limbmatch_nlp_outcome result{};
  result.x = out.x.data();
  {
    // One Ipopt solve at a time in the process: its linear solver (Debian's
    // sequential MUMPS) keeps global state and crashes when two threads
    // factorise at once (two jobs of `limbmatch serve`). A waiting solve
    // still honours its cancellation token.
    static std::timed_mutex solve_mutex;
    std::unique_lock lock(solve_mutex, std::defer_lock);
    while (!lock.try_lock_for(std::chrono::milliseconds(10)))
      if (cancelled(cancel)) {
        out.status = RefineStatus::cancelled;
        out.message = "cancelled before the solve began";
        return out;
      }
    module.solve(LIMBMATCH_IPOPT_ABI, &nlp, &settings, &result);
  }
  result.message[sizeof result.message - 1] = '\0';
  switch (result.status) {
    case LIMBMATCH_NLP_CONVERGED: out.status = RefineStatus::converged; break;
    case LIMBMATCH_NLP_INFEASIBLE: out.status = RefineStatus::infeasible; break;
    case LIMBMATCH_NLP_MAX_ITERATIONS: out.status = RefineStatus::max_iterations; break;
    case LIMBMATCH_NLP_CANCELLED: out.status = RefineStatus::cancelled; break;
    default: out.status = RefineStatus::failed; break;
  }
  out.message = result.message;
  out.iterations = result.iterations;
  out.evaluations = result.evaluations;
  return out;
}

}  // namespace limbmatch
