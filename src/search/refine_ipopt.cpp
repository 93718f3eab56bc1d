// Ipopt adapter, built as the module limbmatch_ipopt.so (loaded on first use
// by ipopt_module.cpp): the dense NLP of ipopt_module.hpp as a TNLP with
// exact first and second derivatives (the design problems have at most a few
// tens of variables). It links Ipopt and nothing of limbmatch.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <string>
#include <vector>

#include "ipopt_module.hpp"

namespace limbmatch {

namespace {

using Ipopt::Index;
using Ipopt::Number;

class DesignTnlp : public Ipopt::TNLP {
 public:
  explicit DesignTnlp(const limbmatch_nlp& p)
      : p_(p), x_(p.x0, p.x0 + p.n), c_(p.m), hess_(p.n * p.n) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = static_cast<Index>(p_.n);
    m = static_cast<Index>(p_.m);
    nnz_jac = n * m;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    std::copy(p_.x_lower, p_.x_lower + n, xl);
    std::copy(p_.x_upper, p_.x_upper + n, xu);
    std::copy(p_.g_lower, p_.g_lower + m, gl);
    std::copy(p_.g_upper, p_.g_upper + m, gu);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;  // only a primal start is offered
    if (init_x) std::copy(p_.x0, p_.x0 + n, x);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = p_.objective(p_.context, x);
    ++evaluations_;
    return std::isfinite(obj);
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    p_.gradient(p_.context, x, grad);
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    p_.constraints(p_.context, x, c_.data());
    std::copy(c_.begin(), c_.begin() + m, g);
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (!values) {
      for (Index i = 0, k = 0; i < m; ++i)
        for (Index j = 0; j < n; ++j, ++k) {
          rows[k] = i;
          cols[k] = j;
        }
      return true;
    }
    p_.jacobian(p_.context, x, values);  // dense row-major, the structure above
    return true;
  }

  bool eval_h(Index n, const Number* x, bool, Number sigma, Index, const Number* lambda, bool,
              Index, Index* rows, Index* cols, Number* values) override {
    if (!values) {
      for (Index i = 0, k = 0; i < n; ++i)
        for (Index j = 0; j <= i; ++j, ++k) {
          rows[k] = i;
          cols[k] = j;
        }
      return true;
    }
    p_.hessian(p_.context, x, sigma, lambda, hess_.data());
    for (Index i = 0, k = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j, ++k) values[k] = hess_[static_cast<std::size_t>(i * n + j)];
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !(p_.should_stop && p_.should_stop(p_.context));
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
  }

  const std::vector<double>& x() const { return x_; }
  int evaluations() const { return evaluations_; }

 private:
  const limbmatch_nlp& p_;
  std::vector<double> x_, c_, hess_;
  int evaluations_ = 0;
};

// Ipopt's ApplicationReturnStatus names (IpReturnCodes_inc.h).
std::string status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Ipopt status " + std::to_string(static_cast<int>(s));
}

limbmatch_nlp_status map_status(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level: return LIMBMATCH_NLP_CONVERGED;
    case Ipopt::Infeasible_Problem_Detected: return LIMBMATCH_NLP_INFEASIBLE;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded: return LIMBMATCH_NLP_MAX_ITERATIONS;
    case Ipopt::User_Requested_Stop: return LIMBMATCH_NLP_CANCELLED;
    default: return LIMBMATCH_NLP_FAILED;
  }
}

void set_message(limbmatch_nlp_outcome& out, const std::string& text) {
  const std::size_t n = std::min(text.size(), sizeof out.message - 1);
  std::copy(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(n), out.message);
  out.message[n] = '\0';
}

// One application for every solve of the process: its options' registration
// and journalist are made once, not per solve (about 0.3 ms a solve:
// problems/sys_h_kinematic.json's refine phase 19.1 -> 17.6 ms, the same
// bits). The solves are serialised (the mutex below; the loader serialises
// them too, for MUMPS's sake), and each sets every option that differs
// between solves.
Ipopt::IpoptApplication* application() {
  static Ipopt::SmartPtr<Ipopt::IpoptApplication> app = [] {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> a = IpoptApplicationFactory();
    Ipopt::OptionsList& o = *a->Options();
    o.SetIntegerValue("print_level", 0);
    o.SetStringValue("sb", "yes");  // no banner
    // Keep the bounds exact: Ipopt relaxes them by 1e-8 by default, and
    // projecting back afterwards would break the equalities at that level.
    o.SetNumericValue("bound_relax_factor", 0.0);
    // MUMPS over-allocates 1000 % by default; the systems here are tiny.
    o.SetIntegerValue("mumps_mem_percent", 100);
    o.SetStringValue("hessian_approximation", "exact");
    // A backsolve is refined only when its residual asks for it (above
    // residual_ratio_max), not at least once: a system this small is solved
    // accurately by its factorisation. On problems/sys_h_kinematic.json the
    // certificates take the same 53 iterations and reach the same optima
    // (objectives to 2e-15), in ~18 % less time.
    o.SetIntegerValue("min_refinement_steps", 0);
    if (a->Initialize("") != Ipopt::Solve_Succeeded) a = nullptr;
    return a;
  }();
  return Ipopt::IsValid(app) ? Ipopt::GetRawPtr(app) : nullptr;
}

void solve(const limbmatch_nlp& nlp, const limbmatch_ipopt_settings& settings,
           limbmatch_nlp_outcome& out) {
  static std::mutex one_at_a_time;
  const std::lock_guard lock(one_at_a_time);
  Ipopt::IpoptApplication* app = application();
  if (app == nullptr) {
    set_message(out, "Ipopt initialisation failed");
    return;
  }
  Ipopt::OptionsList& o = *app->Options();
  o.SetNumericValue("tol", settings.tol);
  o.SetNumericValue("constr_viol_tol", settings.constr_viol_tol);
  o.SetIntegerValue("max_iter", settings.max_iter);
  // x0 is another solver's optimum when warm_start is set. By default Ipopt
  // moves it 1e-2 inside its bounds with the barrier parameter at 0.1 and
  // walks back; begin at it instead, the barrier small and the bound
  // multipliers consistent with it. On problems/sys_h_kinematic.json's five
  // certificates: 53 iterations instead of 82 (mu_init 1e-4 to 1e-9 gave
  // 53-90), each optimum the same to 2e-11. Otherwise Ipopt's defaults.
  const bool warm = settings.warm_start != 0;
  o.SetNumericValue("bound_push", warm ? 1e-10 : 1e-2);
  o.SetNumericValue("bound_frac", warm ? 1e-10 : 1e-2);
  o.SetNumericValue("mu_init", warm ? 1e-7 : 0.1);
  o.SetStringValue("bound_mult_init_method", warm ? "mu-based" : "constant");
  Ipopt::SmartPtr<DesignTnlp> tnlp = new DesignTnlp(nlp);
  const Ipopt::ApplicationReturnStatus s =
      app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
  out.status = map_status(s);
  set_message(out, status_name(s));
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); Ipopt::IsValid(stats))
    out.iterations = stats->IterationCount();
  out.evaluations = tnlp->evaluations();
  if (tnlp->x().size() == nlp.n) std::copy(tnlp->x().begin(), tnlp->x().end(), out.x);
}

}  // namespace

}  // namespace limbmatch

// The module's one exported symbol (every other is hidden).
extern "C" __attribute__((visibility("default"))) int limbmatch_ipopt_solve(
    int abi, const limbmatch_nlp* nlp, const limbmatch_ipopt_settings* settings,
    limbmatch_nlp_outcome* out) {
  if (abi != LIMBMATCH_IPOPT_ABI) return 0;
  if (!nlp) return 1;  // the loader's probe
  out->status = LIMBMATCH_NLP_FAILED;
  out->iterations = out->evaluations = 0;
  out->message[0] = '\0';
  std::copy(nlp->x0, nlp->x0 + nlp->n, out->x);
  try {
    limbmatch::solve(*nlp, *settings, *out);
  } catch (const std::exception& e) {
    out->status = LIMBMATCH_NLP_FAILED;
    limbmatch::set_message(*out, std::string("Ipopt: ") + e.what());
  } catch (...) {
    // Ipopt::IpoptException does not derive from std::exception.
    out->status = LIMBMATCH_NLP_FAILED;
    limbmatch::set_message(*out, "Ipopt raised an exception");
  }
  return 1;
}
