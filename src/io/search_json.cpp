#include "limbmatch/io/search_json.hpp"

#include <algorithm>
#include <cmath>

#include "limbmatch/search/search_options.hpp"
#include "limbmatch/io/limb_json.hpp"

namespace limbmatch {

namespace {

// [lo, hi] as a two-number array, 0 <= lo <= hi.
Range parse_range(ObjectReader& r, std::string_view key, const char* unit) {
  Range out;
  const Json* j = r.member(key, false);
  if (!j) return out;
  const std::string path = r.path(key);
  if (!j->is_array() || j->size() != 2 || !(*j)[0].is_number() || !(*j)[1].is_number()) {
    r.diagnostics().add(path, std::string("must be a range [lo, hi] of two numbers [") + unit +
                                  "]; got " + j->dump());
    return out;
  }
  out = {(*j)[0].get<double>(), (*j)[1].get<double>()};
  if (!(out.lo >= 0.0))
    r.diagnostics().add(path, "lower end must be >= 0; got " + format_number(out.lo));
  else if (!(out.hi >= out.lo))
    r.diagnostics().add(path, "empty or inverted range [" + format_number(out.lo) + ", " +
                                  format_number(out.hi) + "]");
  return out;
}

FreeMass parse_free(const Json& j, const std::string& path, const std::string& fallback_name,
                    double length, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  FreeMass fm;
  fm.name = r.string("name", fallback_name);
  if (!r.has("mass")) r.member("mass", true);
  fm.mass = parse_range(r, "mass", "kg");
  const bool has_pos = r.has("position"), has_off = r.has("offset");
  if (r.is_object() && has_pos == has_off)
    diag.add(path, "give exactly one of `position` (from the joint) and `offset` (from the "
                   "previous free mass)");
  if (has_off) {
    fm.anchor = PositionAnchor::previous;
    fm.position = parse_range(r, "offset", "m");
  } else {
    fm.position = parse_range(r, "position", "m");
  }
  const char* key = has_off ? "offset" : "position";
  if (length > 0.0 && fm.position.lo > length)
    r.require(key, false,
              "starts beyond the link (length " + format_number(length) + " m): no mass can be on it");
  r.finish();
  return fm;
}

std::string default_name(const char* prefix, std::size_t i) {
  std::string name(prefix);
  name.push_back(static_cast<char>('a' + (i % 26)));
  return name;
}

DesignLink parse_design_link(const Json& j, const std::string& path, const Link& reference,
                             const char* prefix, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  DesignLink link;
  link.length = r.number("length", reference.length);
  r.require("length", link.length > 0.0, "must be > 0 m; got " + format_number(link.length));
  if (const Json* fixed = r.member("fixed", false)) {
    if (fixed->is_object()) {
      Json copy = *fixed;
      copy["length"] = link.length;
      link.fixed = parse_link(copy, r.path("fixed"), diag);
    } else {
      diag.add(r.path("fixed"), "must be an object; got " + type_name(*fixed));
    }
  }
  link.fixed.length = link.length;
  if (const Json* free = r.array("free", true))
    for (std::size_t i = 0; i < free->size(); ++i)
      link.free.push_back(parse_free((*free)[i], index_path(r.path("free"), i),
                                     default_name(prefix, i),
                                     link.length, diag));
  r.finish();
  return link;
}

MatchSpec parse_match(const Json* j, const std::string& path, Diagnostics& diag) {
  MatchSpec m;
  if (!j) return m;
  auto level_of = [&](const std::string& s) {
    if (s == "kinematic") return MatchLevel::kinematic;
    if (s == "full") return MatchLevel::full;
    if (s == "similar") return MatchLevel::similar;
    diag.add(path, "must be \"kinematic\", \"full\" or \"similar\"; got \"" + s + "\"");
    return MatchLevel::kinematic;
  };
  if (j->is_string()) {
    m.level = level_of(j->get<std::string>());
    if (m.level == MatchLevel::similar) m.lambda = {0.1, 1.0};
    return m;
  }
  ObjectReader r(*j, path, diag);
  if (!r.is_object()) {
    diag.add(path, "must be a level name or {\"level\": ..., \"lambda\": [lo, hi]}");
    return m;
  }
  m.level = level_of(r.string("level", "kinematic"));
  if (r.has("lambda")) {
    m.lambda = parse_range(r, "lambda", "1");
    r.require("lambda", m.level == MatchLevel::similar, "applies to the similar level only");
    r.require("lambda", m.lambda.hi > 0.0, "must contain a positive factor");
  } else if (m.level == MatchLevel::similar) {
    m.lambda = {0.1, 1.0};
  }
  r.finish();
  return m;
}

SearchOptions parse_options(const Json* j, const std::string& path, Diagnostics& diag) {
  SearchOptions o;
  if (!j) return o;
  ObjectReader r(*j, path, diag);
  o.method = r.choice("method", {"eliminate", "grid"}, "eliminate") == "grid" ? SearchMethod::grid
                                                                               : SearchMethod::eliminate;
  o.solve = r.choice("solve", {"masses", "positions"}, "masses") == "positions" ? SolveFor::positions
                                                                                 : SolveFor::masses;
  o.position_step = r.number("position_step", o.position_step);
  o.mass_step = r.number("mass_step", o.mass_step);
  o.tolerance = r.number("tolerance", o.tolerance);
  const long long sample = r.integer("sample", 20);
  const long long threads = r.integer("threads", 0);
  o.max_points = r.number("max_points", o.max_points);
  r.require("position_step", o.position_step > 0.0,
            "must be > 0 m; got " + format_number(o.position_step));
  r.require("mass_step", o.mass_step > 0.0, "must be > 0 kg; got " + format_number(o.mass_step));
  r.require("tolerance", o.tolerance > 0.0, "must be > 0; got " + format_number(o.tolerance));
  r.require("sample", sample >= 0, "must be >= 0");
  r.require("threads", threads >= 0, "must be >= 0 (0 = all cores)");
  r.require("max_points", o.max_points > 0.0, "must be > 0");
  o.sample = static_cast<std::size_t>(std::max(0LL, sample));
  o.threads = static_cast<int>(std::clamp(threads, 0LL, 4096LL));
  r.finish();
  return o;
}

std::vector<Objective> parse_objectives(const Json* j, const std::string& path,
                                        std::size_t variables, Diagnostics& diag) {
  std::vector<Objective> out;
  if (!j) {
    for (auto k : {ObjectiveKind::min_mass, ObjectiveKind::max_mass, ObjectiveKind::min_ratio,
                   ObjectiveKind::max_ratio})
      out.push_back({k, {}});
    return out;
  }
  if (!j->is_array()) {
    diag.add(path, "must be an array; got " + type_name(*j));
    return out;
  }
  for (std::size_t i = 0; i < j->size(); ++i) {
    const Json& o = (*j)[i];
    const std::string p = index_path(path, i);
    if (o.is_string()) {
      const std::string s = o.get<std::string>();
      if (s == "min_mass") out.push_back({ObjectiveKind::min_mass, {}});
      else if (s == "max_mass") out.push_back({ObjectiveKind::max_mass, {}});
      else if (s == "min_ratio") out.push_back({ObjectiveKind::min_ratio, {}});
      else if (s == "max_ratio") out.push_back({ObjectiveKind::max_ratio, {}});
      else
        diag.add(p, "must be \"min_mass\", \"max_mass\", \"min_ratio\", \"max_ratio\" or "
                    "{\"closest\": [...]}; got \"" + s + "\"");
    } else if (o.is_object() && o.size() == 1 && o.contains("closest")) {
      const Json& t = o["closest"];
      Objective obj{ObjectiveKind::closest, {}};
      if (!t.is_array() || t.size() != variables ||
          !std::all_of(t.begin(), t.end(), [](const Json& v) { return v.is_number(); }))
        diag.add(join_path(p, "closest"), "must be an array of " + std::to_string(variables) +
                                              " numbers (mass, position variable per free mass)");
      else
        for (const auto& v : t) obj.target.push_back(v.get<double>());
      out.push_back(obj);
    } else {
      diag.add(p, "must be an objective name or {\"closest\": [...]}");
    }
  }
  return out;
}

void parse_refine(const Json* j, const std::string& path, SearchJob& job, Diagnostics& diag) {
  if (!j) return;
  ObjectReader r(*j, path, diag);
  job.refine_enabled = r.boolean("enabled", true);
  if (const Json* s = r.array("solvers", false)) {
    job.refine.solvers.clear();
    for (std::size_t i = 0; i < s->size(); ++i) {
      const std::string name = (*s)[i].is_string() ? (*s)[i].get<std::string>() : "";
      if (name == "nlopt_slsqp") job.refine.solvers.push_back(Solver::nlopt_slsqp);
      else if (name == "nlopt_cobyla") job.refine.solvers.push_back(Solver::nlopt_cobyla);
      else if (name == "ipopt") job.refine.solvers.push_back(Solver::ipopt);
      else
        diag.add(index_path(r.path("solvers"), i),
                 "must be \"nlopt_slsqp\", \"nlopt_cobyla\" or \"ipopt\"");
    }
  }
  const long long starts = r.integer("starts", static_cast<long long>(job.refine.starts));
  r.require("starts", starts >= 1, "must be >= 1");
  job.refine.starts = static_cast<std::size_t>(std::max(1LL, starts));
  r.finish();
}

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

void check_reachable(const SearchJob& job, Diagnostics& diag) {
  const MomentBounds t = link_bounds(job.space.thigh), s = link_bounds(job.space.shank);
  const double l1 = job.space.thigh.length;
  const Coefficients& c = job.target;
  struct Item {
    const char* name;
    Range reach;
    double target;
    bool scaled;
    const char* unit;
  };
  const std::vector<Item> items = {
      {"a", s.J, c.a, true, "kg m^2"},
      {"d", s.S, c.d, true, "kg m"},
      {"e", {t.S.lo + s.M.lo * l1, t.S.hi + s.M.hi * l1}, c.e, true, "kg m"},
      {"f", {t.J.lo + s.M.lo * l1 * l1, t.J.hi + s.M.hi * l1 * l1}, c.f, true, "kg m^2"},
      {"k", {t.M.lo + s.M.lo, t.M.hi + s.M.hi}, c.k, false, "kg"},
      {"s", s.M, c.s, false, "kg"},
  };
  const MatchLevel level = job.match.level;
  for (const Item& it : items) {
    const bool mass = it.name[0] == 'k' || it.name[0] == 's';
    if (mass && level != MatchLevel::full) continue;
    Range want{it.target, it.target};
    if (level == MatchLevel::similar && it.scaled)
      want = {it.target * job.match.lambda.lo, it.target * job.match.lambda.hi};
    const double slack = 1e-9 * (std::abs(it.target) + 1e-12);
    if (it.reach.hi < want.lo - slack || it.reach.lo > want.hi + slack) {
      std::string msg = "cannot reach ";
      msg += it.name;
      msg += " = ";
      if (want.lo == want.hi) {
        msg += format_number(want.lo);
      } else {
        msg += '[';
        msg += format_number(want.lo);
        msg += ", ";
        msg += format_number(want.hi);
        msg += ']';
      }
      msg += " ";
      msg += it.unit;
      msg += ": the design space gives [" + format_number(it.reach.lo) + ", " +
             format_number(it.reach.hi) + "] ";
      msg += it.unit;
      diag.add("design", msg);
    }
  }
}

void check_supported(const SearchJob& job, Diagnostics& diag) {
  const SearchOptions& o = job.options;
  for (const auto& [link, key] : {std::pair{&job.space.thigh, "design.thigh.free"},
                                  std::pair{&job.space.shank, "design.shank.free"}}) {
    const std::size_t n = link->free.size();
    if (o.method == SearchMethod::eliminate && n != 2)
      diag.add(key, "method \"eliminate\" needs exactly 2 free masses on each link (got " +
                        std::to_string(n) + "); use method \"grid\"");
    if (o.method == SearchMethod::grid && (n < 1 || n > kMaxFreePerLink))
      diag.add(key, "method \"grid\" needs 1 to " + std::to_string(kMaxFreePerLink) +
                        " free masses on each link (got " + std::to_string(n) + ")");
  }
  if (o.method == SearchMethod::eliminate && o.solve == SolveFor::positions &&
      job.match.level == MatchLevel::similar)
    diag.add("search.solve", "the similar level is searched with solve = \"masses\" only");
  if (o.method == SearchMethod::grid && job.match.level == MatchLevel::similar)
    diag.add("search.method", "the similar level is searched by method \"eliminate\" only");
}

}  // namespace

SearchJob parse_search_job(const Json& doc, Diagnostics& diag) {
  SearchJob job;
  ObjectReader r(doc, "", diag);
  if (!r.is_object()) {
    diag.add("", "a design job must be a JSON object");
    return job;
  }
  const long long version = r.integer("limbmatch", 1);
  r.require("limbmatch", version == 1, "unsupported format version " + std::to_string(version));
  job.description = r.string("description", "");
  const std::size_t before = diag.problems().size();
  if (const Json* ref = r.member("reference", true)) job.reference = parse_reference(*ref, "reference", diag);
  const bool reference_ok = diag.problems().size() == before;
  if (reference_ok) job.target = coefficients(job.reference);
  job.match = parse_match(r.member("match", false), "match", diag);
  if (const Json* design = r.member("design", true)) {
    ObjectReader d(*design, "design", diag);
    if (const Json* t = d.member("thigh", true))
      job.space.thigh = parse_design_link(*t, "design.thigh", job.reference.thigh, "m1", diag);
    if (const Json* s = d.member("shank", true))
      job.space.shank = parse_design_link(*s, "design.shank", job.reference.shank, "m2", diag);
    d.finish();
  }
  job.options = parse_options(r.member("search", false), "search", diag);
  job.objectives =
      parse_objectives(r.member("objectives", false), "objectives", job.space.variable_count(), diag);
  parse_refine(r.member("refine", false), "refine", job, diag);
  r.member("verify", false);  // read by the job layer
  r.member("output", false);
  r.finish();
  if (!diag.empty() || !reference_ok) return job;
  // b = d l1 and h = l1 + l2 force equal link lengths at every level.
  for (const auto& [len, ref, path] :
       {std::tuple{job.space.thigh.length, job.reference.thigh.length, "design.thigh.length"},
        std::tuple{job.space.shank.length, job.reference.shank.length, "design.shank.length"}})
    if (std::abs(len - ref) > 1e-12 * ref)
      diag.add(path, "infeasible job: " + std::string(to_string(job.match.level)) +
                         " equivalence needs the reference's link length " + format_number(ref) +
                         " m (b = d l1 and h = l1 + l2 force equal lengths); got " +
                         format_number(len) + " m");
  if (!diag.empty()) return job;
  check_supported(job, diag);
  check_reachable(job, diag);
  return job;
}

}  // namespace limbmatch
