// Ipopt adapter: the design problem as a TNLP with dense exact first and
// second derivatives (the problems have at most a few tens of variables).
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include "limbmatch/search/refine.hpp"
#include "refine_backends.hpp"

namespace limbmatch {

namespace {

using Ipopt::Index;
using Ipopt::Number;

class DesignTnlp : public Ipopt::TNLP {
 public:
  DesignTnlp(const DesignProblem& p, const std::vector<double>& x0, const Cancellation* cancel)
      : p_(p), x0_(x0), x_(x0), c_(p.constraint_count()), jac_(p.constraint_count() * p.variable_count),
        hess_(p.variable_count * p.variable_count), cancel_(cancel) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = static_cast<Index>(p_.variable_count);
    m = static_cast<Index>(p_.constraint_count());
    nnz_jac = n * m;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    std::copy(p_.lower.begin(), p_.lower.begin() + n, xl);
    std::copy(p_.upper.begin(), p_.upper.begin() + n, xu);
    const std::size_t meq = p_.equalities.size();
    for (std::size_t i = 0; i < static_cast<std::size_t>(m); ++i) {
      if (i < meq) {
        gl[i] = gu[i] = 0.0;
      } else {
        // Ipopt takes |bound| >= 1e19 as no bound.
        const LinkInequality& g = p_.inequalities[i - meq];
        gl[i] = std::isfinite(g.lo) ? g.lo / g.length : -1e20;
        gu[i] = std::isfinite(g.hi) ? g.hi / g.length : 1e20;
      }
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;  // only a primal start is offered
    if (init_x) std::copy(x0_.begin(), x0_.begin() + n, x);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = problem_objective(p_, x);
    ++evaluations_;
    return std::isfinite(obj);
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    problem_objective_gradient(p_, x, grad);
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    problem_constraints(p_, x, c_.data());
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
    problem_jacobian(p_, x, values);  // dense row-major, the structure above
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
    problem_lagrangian_hessian(p_, x, sigma, lambda, hess_.data());
    for (Index i = 0, k = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j, ++k) values[k] = hess_[static_cast<std::size_t>(i * n + j)];
    return true;
  }

  // Once per iteration: false stops Ipopt (User_Requested_Stop).
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !cancelled(cancel_);
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
  }

  const std::vector<double>& x() const { return x_; }
  int evaluations() const { return evaluations_; }

 private:
  const DesignProblem& p_;
  std::vector<double> x0_, x_, c_, jac_, hess_;
  const Cancellation* cancel_;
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

RefineStatus map_status(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level: return RefineStatus::converged;
    case Ipopt::Infeasible_Problem_Detected: return RefineStatus::infeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded: return RefineStatus::max_iterations;
    default: return RefineStatus::failed;
  }
}

}  // namespace

SolverOutcome solve_ipopt(const DesignProblem& problem, const std::vector<double>& x0,
                          const RefineOptions& options, const Cancellation* cancel) {
  SolverOutcome out;
  out.x = x0;
  try {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    Ipopt::OptionsList& o = *app->Options();
    o.SetIntegerValue("print_level", 0);
    o.SetStringValue("sb", "yes");  // no banner
    o.SetNumericValue("tol", std::max(options.objective_tolerance, 1e-10));
    o.SetNumericValue("constr_viol_tol", options.equality_tolerance);
    // Keep the bounds exact: Ipopt relaxes them by 1e-8 by default, and
    // projecting back afterwards would break the equalities at that level.
    o.SetNumericValue("bound_relax_factor", 0.0);
    o.SetIntegerValue("max_iter", options.max_iterations);
    // MUMPS over-allocates 1000 % by default; the systems here are tiny.
    o.SetIntegerValue("mumps_mem_percent", 100);
    o.SetStringValue("hessian_approximation", "exact");
    if (app->Initialize("") != Ipopt::Solve_Succeeded) {
      out.message = "Ipopt initialisation failed";
      return out;
    }
    Ipopt::SmartPtr<DesignTnlp> nlp = new DesignTnlp(problem, x0, cancel);
    const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    out.status = s == Ipopt::User_Requested_Stop ? RefineStatus::cancelled : map_status(s);
    out.message = status_name(s);
    if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); Ipopt::IsValid(stats))
      out.iterations = stats->IterationCount();
    out.evaluations = nlp->evaluations();
    if (nlp->x().size() == problem.variable_count) out.x = nlp->x();
  } catch (const std::exception& e) {
    out.status = RefineStatus::failed;
    out.message = std::string("Ipopt: ") + e.what();
  } catch (...) {
    // Ipopt::IpoptException does not derive from std::exception.
    out.status = RefineStatus::failed;
    out.message = "Ipopt raised an exception";
  }
  return out;
}

}  // namespace limbmatch
