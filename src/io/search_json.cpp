#include "limbmatch/io/search_json.hpp"

#include <algorithm>
#include <climits>
#include <cstdio>

#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/search/validate.hpp"

namespace limbmatch {

namespace {

// [lo, hi] as a two-number array (its rules: search/validate.hpp).
Range read_range(ObjectReader& r, std::string_view key, const char* unit) {
  Range out;
  const Json* j = r.member(key, false);
  if (!j) return out;
  if (!j->is_array() || j->size() != 2 || !(*j)[0].is_number() || !(*j)[1].is_number()) {
    r.diagnostics().add(r.path(key), std::string("must be a range [lo, hi] of two numbers [") +
                                         unit + "]; got " + j->dump());
    return out;
  }
  return {(*j)[0].get<double>(), (*j)[1].get<double>()};
}

FreeMass read_free(const Json& j, const std::string& path, const std::string& fallback_name,
                   Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  FreeMass fm;
  fm.name = r.string("name", fallback_name);
  if (!r.has("mass")) r.member("mass", true);
  fm.mass = read_range(r, "mass", "kg");
  const bool has_pos = r.has("position"), has_off = r.has("offset");
  if (r.is_object() && has_pos == has_off)
    diag.add_form(path, "give exactly one of `position` (from the joint) and `offset` (from the "
                        "previous free mass)");
  if (has_off) {
    fm.anchor = PositionAnchor::previous;
    fm.position = read_range(r, "offset", "m");
  } else {
    fm.position = read_range(r, "position", "m");
  }
  r.finish();
  return fm;
}

std::string default_name(const char* prefix, std::size_t i) {
  std::string name(prefix);
  name.push_back(static_cast<char>('a' + (i % 26)));
  return name;
}

DesignLink read_design_link(const Json& j, const std::string& path, const Link& reference,
                            const char* prefix, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  DesignLink link;
  link.length = r.number("length", reference.length);
  if (const Json* fixed = r.member("fixed", false)) {
    if (fixed->is_object()) {
      Json copy = *fixed;
      copy["length"] = link.length;
      link.fixed = read_link(copy, r.path("fixed"), diag, &link.mass_roles, &link.segment_roles,
                             &link.segment_cones);
    } else {
      diag.add(r.path("fixed"), "must be an object; got " + type_name(*fixed));
    }
  }
  link.fixed.length = link.length;
  if (const Json* free = r.array("free", true))
    for (std::size_t i = 0; i < free->size(); ++i)
      link.free.push_back(
          read_free((*free)[i], index_path(r.path("free"), i), default_name(prefix, i), diag));
  r.finish();
  return link;
}

// `nearest`'s own keys: `budget` ({"total_mass": kg} or {"prosthesis_mass":
// kg}) or `budgets` ([lo, hi, n] of `budget_kind`), and `deviation`.
NearestSpec read_nearest(ObjectReader& r, Diagnostics& diag) {
  NearestSpec n;
  const bool one = r.has("budget"), sweep = r.has("budgets");
  if (one == sweep)
    diag.add_form(r.path(), "give exactly one of `budget` ({\"total_mass\": kg} or "
                            "{\"prosthesis_mass\": kg}) and `budgets` ([lo, hi, n])");
  if (one) {
    const Json* b = r.member("budget", true);
    ObjectReader br(*b, r.path("budget"), diag);
    if (br.is_object()) {
      const bool total = br.has("total_mass"), prosthesis = br.has("prosthesis_mass");
      if (total == prosthesis)
        diag.add_form(br.path(), "give exactly one of `total_mass` and `prosthesis_mass` [kg]");
      n.kind = prosthesis ? BudgetKind::prosthesis_mass : BudgetKind::total_mass;
      if (total || prosthesis) n.budgets = {br.number(to_string(n.kind))};
      br.finish();
    } else {
      diag.add(br.path(), "must be {\"total_mass\": kg} or {\"prosthesis_mass\": kg}");
    }
  }
  if (r.has("budget_kind"))
    r.require("budget_kind", sweep, "applies to `budgets` only (`budget` names its kind)");
  const std::string kind = r.choice("budget_kind", {"total_mass", "prosthesis_mass"}, "total_mass");
  if (sweep) {
    n.sweep = true;
    n.kind = kind == "prosthesis_mass" ? BudgetKind::prosthesis_mass : BudgetKind::total_mass;
    const Json* b = r.member("budgets", true);
    const bool shape = b->is_array() && b->size() == 3 && (*b)[0].is_number() &&
                       (*b)[1].is_number() && (*b)[2].is_number_integer() &&
                       (*b)[2].get<long long>() >= 1 && (*b)[2].get<long long>() <= 1000;
    if (!shape)
      diag.add(r.path("budgets"), "must be [lo, hi, n]: two masses [kg] and a whole number "
                                  "of budgets 1 <= n <= 1000; got " + b->dump());
    else
      n.budgets = budget_sweep((*b)[0].get<double>(), (*b)[1].get<double>(),
                               static_cast<std::size_t>((*b)[2].get<long long>()));
  }
  if (const Json* d = r.member("deviation", false)) {
    ObjectReader dr(*d, r.path("deviation"), diag);
    n.deviation.measure = dr.choice("measure", {"max_angle", "rms_angle"}, "max_angle") == "rms_angle"
                              ? DeviationMeasure::rms_angle
                              : DeviationMeasure::max_angle;
    n.deviation.event_weight = dr.number("event_weight", n.deviation.event_weight);
    dr.finish();
  }
  return n;
}

MatchSpec read_match(const Json* j, const std::string& path, Diagnostics& diag,
                     std::optional<NearestSpec>& nearest) {
  MatchSpec m;
  if (!j) return m;
  auto level_of = [&](const std::string& s) {
    if (s == "kinematic") return MatchLevel::kinematic;
    if (s == "full") return MatchLevel::full;
    if (s == "similar" || s == "nearest") return MatchLevel::similar;
    diag.add(path, "must be \"kinematic\", \"full\", \"similar\" or \"nearest\"; got \"" + s +
                       "\"");
    return MatchLevel::kinematic;
  };
  if (j->is_string()) {
    m.level = level_of(j->get<std::string>());
    if (m.level == MatchLevel::similar) m.lambda = {0.1, 1.0};
    if (j->get<std::string>() == "nearest")
      diag.add(path, "the nearest level needs a budget: {\"level\": \"nearest\", \"budget\": "
                     "{\"total_mass\": kg}}");
    return m;
  }
  ObjectReader r(*j, path, diag);
  if (!r.is_object()) {
    diag.add(path, "must be a level name or {\"level\": ..., \"lambda\": [lo, hi]}");
    return m;
  }
  const std::string level = r.string("level", "kinematic");
  m.level = level_of(level);
  // `nearest` searches as `similar` (its designs at or above the lightest
  // similar design), then solves the budgets (search/nearest.hpp).
  if (r.has("lambda")) {
    m.lambda = read_range(r, "lambda", "1");
    r.require("lambda", m.level == MatchLevel::similar,
              "applies to the similar and nearest levels only");
  } else if (m.level == MatchLevel::similar) {
    m.lambda = {0.1, 1.0};
  }
  if (level == "nearest") {
    nearest = read_nearest(r, diag);
    if (!nearest->budgets.empty()) diag.add_all(path, validate(*nearest));
  }
  r.finish();
  return m;
}

SearchOptions read_options(const Json* j, const std::string& path, Diagnostics& diag) {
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
  o.sample = r.count("sample", o.sample);
  o.max_pareto = r.count("max_pareto", o.max_pareto);
  // More threads than any machine has are quietly capped.
  o.threads = std::min(r.int_number("threads", 0), 4096);
  o.max_points = r.number("max_points", o.max_points);
  r.finish();
  return o;
}

std::vector<Objective> read_objectives(const Json* j, const std::string& path, Diagnostics& diag) {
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
      else {
        diag.add(p, "must be \"min_mass\", \"max_mass\", \"min_ratio\", \"max_ratio\" or "
                    "{\"closest\": [...]}; got \"" + s + "\"");
        out.push_back({});  // keeps the later objectives at their JSON index
      }
    } else if (o.is_object() && o.size() == 1 && o.contains("closest")) {
      const Json& t = o["closest"];
      Objective obj{ObjectiveKind::closest, {}};
      if (!t.is_array() ||
          !std::all_of(t.begin(), t.end(), [](const Json& v) { return v.is_number(); }))
        diag.add(join_path(p, "closest"),
                 "must be an array of numbers (mass, position variable per free mass)");
      else
        for (const auto& v : t) obj.target.push_back(v.get<double>());
      out.push_back(obj);
    } else {
      diag.add(p, "must be an objective name or {\"closest\": [...]}");
      out.push_back({});
    }
  }
  return out;
}

// Refinement by default uses the solvers that can run here: Ipopt is an
// optional module (solver_available), left out with a note when missing.
void drop_unavailable_solvers(SearchJob& job) {
  if (!job.refine_enabled) return;
  std::erase_if(job.refine.solvers, [&](Solver s) {
    const SolverAvailability a = solver_availability(s);
    if (!a.available)
      job.notes.push_back("refine.solvers: " + to_string(s) + " left out of the defaults: " +
                          a.detail);
    return !a.available;
  });
}

void read_refine(const Json* j, const std::string& path, SearchJob& job, Diagnostics& diag) {
  if (!j) {
    drop_unavailable_solvers(job);
    return;
  }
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
      if (name == "ipopt" && job.refine_enabled)
        if (const SolverAvailability a = solver_availability(Solver::ipopt); !a.available)
          diag.add(index_path(r.path("solvers"), i), "ipopt is not available: " + a.detail);
    }
  } else {
    drop_unavailable_solvers(job);
  }
  job.refine.starts = r.count("starts", job.refine.starts);
  job.refine.certify = r.choice("certify", {"best", "every_start"}, "best") == "every_start"
                           ? RefineCertify::every_start
                           : RefineCertify::best;
  r.finish();
}

// The residual limb of an amputation as a fixed part of the design's thigh
// (role residual_limb), and the thigh's free masses kept below it: a range
// that starts inside it starts at its end instead (with a note); one that
// lies wholly inside it is an error.
void add_residual_limb(SearchJob& job, const Amputation& a, const std::string& path,
                       Diagnostics& diag) {
  DesignLink& thigh = job.space.thigh;
  thigh.segment_roles.resize(thigh.fixed.segments.size(), PartRole::prosthesis);
  thigh.fixed.segments.push_back(a.residual_limb);
  thigh.segment_roles.push_back(PartRole::residual_limb);
  char figures[160];
  std::snprintf(figures, sizeof figures,
                "%.4g kg with its centre at %.4g m and inertia %.4g kg m^2 about it",
                a.residual_limb.mass, a.residual_limb.com, a.residual_limb.inertia_com);
  job.notes.push_back("reference.anthropometry.amputation: the design's thigh keeps the residual "
                      "limb, " + std::string(figures) + " (design.thigh.fixed): " + a.model);
  if (!a.confine_free_masses) return;
  for (std::size_t i = 0; i < thigh.free.size(); ++i) {
    FreeMass& fm = thigh.free[i];
    // An offset after the first mass is measured from a mass already below.
    if (fm.anchor == PositionAnchor::previous && i > 0) continue;
    const std::string at = index_path(path + ".free", i) +
                           (fm.anchor == PositionAnchor::previous ? ".offset" : ".position");
    if (fm.position.lo >= a.length) continue;
    if (fm.position.hi < a.length) {
      diag.add(at, "lies within the residual limb (the hip to " + format_number(a.length) +
                       " m), where no prosthesis mass can be; start it at " +
                       format_number(a.length) + " m or set amputation.confine_free_masses "
                       "to false");
      continue;
    }
    job.notes.push_back(at + ": starts at the residual limb's end, " + format_number(a.length) +
                        " m, instead of " + format_number(fm.position.lo) + " m");
    fm.position.lo = a.length;
  }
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
  std::optional<Amputation> amputation;
  if (const Json* ref = r.member("reference", true))
    job.reference = parse_reference(*ref, "reference", diag, &amputation, &job.reference_cones);
  const bool reference_ok = diag.problems().size() == before;
  if (reference_ok) job.target = coefficients(job.reference);
  job.match = read_match(r.member("match", false), "match", diag, job.nearest);
  if (const Json* design = r.member("design", true)) {
    ObjectReader d(*design, "design", diag);
    if (const Json* t = d.member("thigh", true)) {
      job.space.thigh = read_design_link(*t, "design.thigh", job.reference.thigh, "m1", diag);
      if (amputation) add_residual_limb(job, *amputation, "design.thigh", diag);
    }
    if (const Json* s = d.member("shank", true))
      job.space.shank = read_design_link(*s, "design.shank", job.reference.shank, "m2", diag);
    d.finish();
  }
  job.options = read_options(r.member("search", false), "search", diag);
  job.objectives = read_objectives(r.member("objectives", false), "objectives", diag);
  read_refine(r.member("refine", false), "refine", job, diag);
  r.member("verify", false);  // read by the job layer
  r.member("output", false);
  r.finish();
  diag.add_all("", validate_search(job.space, job.match, job.options, job.objectives));
  diag.add_all("refine", validate(job.refine));
  // Reachability rests on the reference, the design space and the match
  // alone: it is checked whenever those three are sound, so a job's problems
  // elsewhere do not hide it until they are fixed.
  const auto sound = [&](std::string_view section) {
    return std::none_of(diag.problems().begin(), diag.problems().end(), [&](const InputProblem& p) {
      return p.path == section || p.path.starts_with(std::string(section) + ".") ||
             p.path.starts_with(std::string(section) + "[");
    });
  };
  if (reference_ok && sound("reference") && sound("design") && sound("match"))
    diag.add_all("", validate_reachable(job.reference, job.space, job.match));
  if (job.nearest && sound("design") && sound("match"))
    diag.add_all("match", validate_budgets(*job.nearest, job.space));
  return job;
}

}  // namespace limbmatch
