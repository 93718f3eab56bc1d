#include "limbmatch/search/validate.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <string>
#include <tuple>

#include "limbmatch/core/checks.hpp"
#include "limbmatch/core/format.hpp"
#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/model/validate.hpp"
#include "limbmatch/search/search.hpp"

namespace limbmatch {

namespace {

std::string range_text(Range r) {
  std::string s = "[";  // (appended, not "[" + ...: GCC 12 warns falsely on that)
  s += format_number(r.lo);
  s += ", ";
  s += format_number(r.hi);
  return s += ']';
}

// "" for a range [lo, hi] with 0 <= lo <= hi, both finite.
std::string check_range(Range r) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) return "must be finite; got " + range_text(r);
  if (!(r.lo >= 0.0)) return "lower end must be >= 0; got " + format_number(r.lo);
  if (!(r.hi >= r.lo)) return "empty or inverted range " + range_text(r);
  return {};
}

// The JSON key of a free mass's position variable.
const char* position_key(const FreeMass& fm) {
  return fm.anchor == PositionAnchor::previous ? "offset" : "position";
}

void validate_link(const DesignLink& link, std::vector<InputProblem>& out) {
  add_problem(out, check_positive(link.length, "m"), "length");
  append_problems(out, "fixed", validate_parts(link.fixed, link.length));
  for (std::size_t i = 0; i < link.free.size(); ++i) {
    const FreeMass& fm = link.free[i];
    add_problem(out, check_range(fm.mass), "free", i, "mass");
    std::string why = check_range(fm.position);
    if (why.empty() && std::isfinite(link.length) && link.length > 0.0) {
      // An error, not clipped: part of the range names positions no mass
      // can take, which is a mistake in the job more often than an intent.
      if (fm.position.lo > link.length)
        why = "starts beyond the link (length " + format_number(link.length) +
              " m): no mass can be on it";
      else if (fm.position.hi > link.length)
        why = "reaches past the end of the link: " + range_text(fm.position) +
              " on a link of length " + format_number(link.length) + " m; end it at " +
              format_number(link.length) + " or less";
    }
    add_problem(out, std::move(why), "free", i, position_key(fm));
  }
}

std::string check_count(long long n, long long lo) {
  return n >= lo ? std::string() : "must be >= " + std::to_string(lo) + "; got " + std::to_string(n);
}

}  // namespace

std::vector<InputProblem> validate(const DesignSpace& space) {
  std::vector<InputProblem> out, link;
  validate_link(space.thigh, link);
  append_problems(out, "thigh", link);
  link.clear();
  validate_link(space.shank, link);
  append_problems(out, "shank", link);
  // Reports key designs' variables by name: each must be one variable's.
  std::vector<std::pair<std::string, std::string>> seen;  // name, where
  for (const auto& [key, dl] : {std::pair{"thigh", &space.thigh}, std::pair{"shank", &space.shank}})
    for (std::size_t i = 0; i < dl->free.size(); ++i) {
      const FreeMass& fm = dl->free[i];
      const std::string at = index_path(std::string(key) + ".free", i) + ".name";
      if (fm.name.empty()) {
        out.push_back({at, "must not be empty"});
        continue;
      }
      for (const std::string& name : {fm.name, position_variable_name(fm)}) {
        const auto clash = std::find_if(seen.begin(), seen.end(),
                                        [&](const auto& s) { return s.first == name; });
        if (clash != seen.end()) {  // one problem per mass
          out.push_back({at, "\"" + fm.name + "\" gives the variable name \"" + name +
                                 "\", which " + clash->second + " already has"});
          break;
        }
        seen.emplace_back(name, at);
      }
    }
  return out;
}

std::vector<InputProblem> validate(const MatchSpec& match) {
  std::vector<InputProblem> out;
  if (match.level != MatchLevel::similar) return out;  // lambda is not used
  std::string why = check_range(match.lambda);
  if (why.empty() && !(match.lambda.hi > 0.0)) why = "must contain a positive factor";
  add_problem(out, std::move(why), "lambda");
  return out;
}

std::vector<InputProblem> validate(const SearchOptions& o) {
  std::vector<InputProblem> out;
  add_problem(out, check_positive(o.position_step, "m"), "position_step");
  add_problem(out, check_positive(o.mass_step, "kg"), "mass_step");
  add_problem(out, check_positive(o.tolerance, ""), "tolerance");
  if (o.threads < 0)
    out.push_back({"threads", "must be >= 0 (0 = all cores); got " + std::to_string(o.threads)});
  if (o.max_pareto < 1) out.push_back({"max_pareto", "must be >= 1; got 0"});
  if (!(o.max_points > 0.0))
    out.push_back({"max_points", "must be > 0; got " + format_number(o.max_points)});
  return out;
}

std::vector<InputProblem> validate(const RefineOptions& o) {
  std::vector<InputProblem> out;
  for (std::size_t i = 0; i < o.solvers.size(); ++i) {
    const Solver s = o.solvers[i];
    if (s != Solver::nlopt_slsqp && s != Solver::nlopt_cobyla && s != Solver::ipopt)
      add_problem(out, "must be \"nlopt_slsqp\", \"nlopt_cobyla\" or \"ipopt\"", "solvers", i, "");
  }
  if (o.starts < 1) out.push_back({"starts", "must be >= 1; got 0"});
  add_problem(out, check_positive(o.equality_tolerance, ""), "equality_tolerance");
  add_problem(out, check_positive(o.acceptance_tolerance, ""), "acceptance_tolerance");
  add_problem(out, check_positive(o.objective_tolerance, ""), "objective_tolerance");
  add_problem(out, check_count(o.max_iterations, 1), "max_iterations");
  add_problem(out, check_count(o.max_evaluations_derivative_free, 1),
              "max_evaluations_derivative_free");
  return out;
}

std::vector<InputProblem> validate(const Objective& objective, const DesignSpace& space) {
  std::vector<InputProblem> out;
  if (objective.kind != ObjectiveKind::closest) return out;
  const std::size_t n = space.variable_count();
  if (objective.target.size() != n) {
    out.push_back({"closest", "must be an array of " + std::to_string(n) +
                                  " numbers (mass, position variable per free mass); got " +
                                  std::to_string(objective.target.size())});
    return out;
  }
  for (std::size_t i = 0; i < n; ++i)
    add_problem(out, check_finite(objective.target[i]), "closest", i, "");
  return out;
}

std::vector<InputProblem> validate_search(const DesignSpace& space, const MatchSpec& match,
                                          const SearchOptions& o,
                                          const std::vector<Objective>& objectives) {
  std::vector<InputProblem> out;
  append_problems(out, "design", validate(space));
  append_problems(out, "match", validate(match));
  append_problems(out, "search", validate(o));
  for (std::size_t i = 0; i < objectives.size(); ++i)
    append_problems(out, index_path("objectives", i), validate(objectives[i], space));
  // The enumeration holds a link's variables in arrays of kMaxFreePerLink
  // masses, and the eliminations solve exactly two per link.
  for (const auto& [link, key] : {std::pair{&space.thigh, "design.thigh.free"},
                                  std::pair{&space.shank, "design.shank.free"}}) {
    const std::size_t n = link->free.size();
    if (o.method == SearchMethod::eliminate && n != 2)
      out.push_back({key, "method \"eliminate\" needs exactly 2 free masses on each link (got " +
                              std::to_string(n) + "); use method \"grid\""});
    if (o.method == SearchMethod::grid && (n < 1 || n > kMaxFreePerLink))
      out.push_back({key, "method \"grid\" needs 1 to " + std::to_string(kMaxFreePerLink) +
                              " free masses on each link (got " + std::to_string(n) + ")"});
  }
  if (o.method == SearchMethod::eliminate && o.solve == SolveFor::positions &&
      match.level == MatchLevel::similar)
    out.push_back({"search.solve", "the similar level is searched with solve = \"masses\" only"});
  if (o.method == SearchMethod::grid && match.level == MatchLevel::similar)
    out.push_back({"search.method", "the similar level is searched by method \"eliminate\" only"});
  // A design's grid index is 64 bits: a grid it cannot number is refused
  // even when forced (grid_points saturates there).
  if (out.empty() && grid_points(space, match, o) == UINT64_MAX)
    out.push_back({"search.position_step",
                   "with mass_step, gives a grid of 2^64 points or more, beyond what a 64-bit "
                   "design index can number; coarsen the steps"});
  return out;
}

std::vector<InputProblem> validate_refine(const DesignSpace& space, const MatchSpec& match,
                                          const Objective& objective,
                                          const RefineOptions& options) {
  std::vector<InputProblem> out;
  append_problems(out, "design", validate(space));
  append_problems(out, "match", validate(match));
  append_problems(out, "objective", validate(objective, space));
  append_problems(out, "refine", validate(options));
  return out;
}

namespace {

// Interval bounds of a link's (M, S, J) over its design space.
struct MomentBounds {
  Range M, S, J;
};

MomentBounds link_bounds(const DesignLink& link) {
  const LinkMoments f = moments(link.fixed);
  MomentBounds b{{f.mass, f.mass}, {f.first, f.first}, {f.second, f.second}};
  double rlo = 0.0, rhi = 0.0;
  for (const FreeMass& fm : link.free) {
    const bool prev = fm.anchor == PositionAnchor::previous;
    rlo = std::min(link.length, (prev ? rlo : 0.0) + fm.position.lo);
    rhi = std::min(link.length, (prev ? rhi : 0.0) + fm.position.hi);
    b.M.lo += fm.mass.lo;
    b.M.hi += fm.mass.hi;
    b.S.lo += fm.mass.lo * rlo;
    b.S.hi += fm.mass.hi * rhi;
    b.J.lo += fm.mass.lo * rlo * rlo;
    b.J.hi += fm.mass.hi * rhi * rhi;
  }
  return b;
}

}  // namespace

std::vector<InputProblem> validate_reachable(const Limb& reference, const DesignSpace& space,
                                             const MatchSpec& match) {
  std::vector<InputProblem> out;
  // b = d l1 and h = l1 + l2 force equal link lengths at every level.
  for (const auto& [len, ref, path] :
       {std::tuple{space.thigh.length, reference.thigh.length, "design.thigh.length"},
        std::tuple{space.shank.length, reference.shank.length, "design.shank.length"}})
    if (std::abs(len - ref) > 1e-12 * ref)
      out.push_back({path, "infeasible job: " + std::string(to_string(match.level)) +
                               " equivalence needs the reference's link length " +
                               format_number(ref) +
                               " m (b = d l1 and h = l1 + l2 force equal lengths); got " +
                               format_number(len) + " m"});
  if (!out.empty()) return out;

  const MomentBounds t = link_bounds(space.thigh), s = link_bounds(space.shank);
  const double l1 = space.thigh.length;
  const Coefficients c = coefficients(reference);
  struct Item {
    const char* name;
    Range reach;
    double target;
    bool scaled;
    const char* unit;
  };
  const Item items[] = {
      {"a", s.J, c.a, true, "kg m^2"},
      {"d", s.S, c.d, true, "kg m"},
      {"e", {t.S.lo + s.M.lo * l1, t.S.hi + s.M.hi * l1}, c.e, true, "kg m"},
      {"f", {t.J.lo + s.M.lo * l1 * l1, t.J.hi + s.M.hi * l1 * l1}, c.f, true, "kg m^2"},
      {"k", {t.M.lo + s.M.lo, t.M.hi + s.M.hi}, c.k, false, "kg"},
      {"s", s.M, c.s, false, "kg"},
  };
  for (const Item& it : items) {
    const bool mass = it.name[0] == 'k' || it.name[0] == 's';
    if (mass && match.level != MatchLevel::full) continue;
    Range want{it.target, it.target};
    if (match.level == MatchLevel::similar && it.scaled)
      want = {it.target * match.lambda.lo, it.target * match.lambda.hi};
    const double slack = 1e-9 * (std::abs(it.target) + 1e-12);
    if (it.reach.hi < want.lo - slack || it.reach.lo > want.hi + slack) {
      const std::string wanted =
          want.lo == want.hi ? format_number(want.lo) : range_text(want);
      out.push_back({"design", std::string("cannot reach ") + it.name + " = " + wanted + " " +
                                   it.unit + ": the design space gives " + range_text(it.reach) +
                                   " " + it.unit});
    }
  }
  return out;
}

}  // namespace limbmatch
