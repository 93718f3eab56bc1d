#include "limbmatch/io/job.hpp"

#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/io/scenario_json.hpp"
#include "limbmatch/verify/validate.hpp"

namespace limbmatch {

namespace {

VerifyOptions parse_verify(const Json* j, const std::string& path, Diagnostics& diag) {
  VerifyOptions v;
  v.scenarios = default_verify_scenarios();
  if (!j) return v;
  ObjectReader r(*j, path, diag);
  v.enabled = r.boolean("enabled", true);
  v.path = r.choice("path", {"bodies", "coefficients"}, "bodies") == "coefficients"
               ? DynamicsPath::coefficients
               : DynamicsPath::bodies;
  v.max_sample = r.count("max_sample", v.max_sample);
  if (const Json* scenarios = r.array("scenarios", false)) {
    v.scenarios.clear();
    for (std::size_t i = 0; i < scenarios->size(); ++i)
      v.scenarios.push_back(read_scenario((*scenarios)[i], index_path(r.path("scenarios"), i), diag));
  }
  if (const Json* t = r.member("thresholds", false)) {
    ObjectReader tr(*t, r.path("thresholds"), diag);
    for (auto [key, field] : {std::pair{"angle", &v.thresholds.angle},
                              std::pair{"force", &v.thresholds.force},
                              std::pair{"event_time", &v.thresholds.event_time}})
      *field = tr.number(key, *field);
    tr.finish();
  }
  r.finish();
  diag.add_all(path, validate(v));
  return v;
}

OutputOptions parse_output(const Json* j, const std::string& path, Diagnostics& diag) {
  OutputOptions o;
  if (!j) return o;
  ObjectReader r(*j, path, diag);
  o.trajectories = r.boolean("trajectories", o.trajectories);
  o.designs_csv = r.boolean("designs_csv", o.designs_csv);
  r.finish();
  return o;
}

Json link_parts_json(const DesignLink& link) {
  Json j = link_to_json(link.fixed, link.mass_roles, link.segment_roles, link.segment_cones);
  j.erase("length");
  return j;
}

Json design_space_json(const DesignSpace& space) {
  Json out;
  for (auto [name, link] : {std::pair{"thigh", &space.thigh}, std::pair{"shank", &space.shank}}) {
    Json l;
    l["length"] = link->length;
    l["fixed"] = link_parts_json(*link);
    l["free"] = Json::array();
    for (const FreeMass& fm : link->free) {
      const char* key = fm.anchor == PositionAnchor::previous ? "offset" : "position";
      l["free"].push_back({{"name", fm.name},
                           {"mass", {fm.mass.lo, fm.mass.hi}},
                           {key, {fm.position.lo, fm.position.hi}}});
    }
    out[name] = l;
  }
  return out;
}

}  // namespace

Job parse_job(const Json& doc, const std::string& source) {
  Diagnostics diag;
  Job job;
  job.source = source;
  job.search = parse_search_job(doc, diag);
  if (doc.is_object()) {
    const Json* verify = doc.contains("verify") ? &doc["verify"] : nullptr;
    const Json* output = doc.contains("output") ? &doc["output"] : nullptr;
    job.verify = parse_verify(verify, "verify", diag);
    job.output = parse_output(output, "output", diag);
  }
  job.verify.threads = job.search.options.threads;
  diag.throw_if_any(source);
  return job;
}

Job load_job(const std::string& filename) { return parse_job(load_json_file(filename), filename); }

Json resolved_job_json(const Job& job) {
  const SearchJob& s = job.search;
  Json j;
  j["limbmatch"] = kJobFormatVersion;
  if (!s.description.empty()) j["description"] = s.description;
  j["reference"] = limb_to_json(s.reference, s.reference_cones);
  j["design"] = design_space_json(s.space);
  if (s.nearest) {
    const NearestSpec& n = *s.nearest;
    j["match"] = {{"level", "nearest"}, {"lambda", {s.match.lambda.lo, s.match.lambda.hi}}};
    if (n.sweep) {
      j["match"]["budgets"] = {n.budgets.front(), n.budgets.back(), n.budgets.size()};
      j["match"]["budget_kind"] = to_string(n.kind);
    } else {
      j["match"]["budget"] = {{to_string(n.kind), n.budgets.front()}};
    }
    j["match"]["deviation"] = {{"measure", to_string(n.deviation.measure)},
                               {"event_weight", n.deviation.event_weight}};
  } else if (s.match.level == MatchLevel::similar)
    j["match"] = {{"level", "similar"}, {"lambda", {s.match.lambda.lo, s.match.lambda.hi}}};
  else
    j["match"] = std::string(to_string(s.match.level));
  const SearchOptions& o = s.options;
  j["search"] = {{"method", to_string(o.method)},     {"solve", to_string(o.solve)},
                 {"position_step", o.position_step}, {"mass_step", o.mass_step},
                 {"tolerance", o.tolerance},         {"sample", o.sample},
                 {"max_pareto", o.max_pareto},      {"threads", o.threads},             {"max_points", o.max_points}};
  j["objectives"] = Json::array();
  for (const Objective& obj : s.objectives) {
    if (obj.kind == ObjectiveKind::closest)
      j["objectives"].push_back({{"closest", obj.target}});
    else
      j["objectives"].push_back(obj.name());
  }
  Json solvers = Json::array();
  for (Solver solver : s.refine.solvers) solvers.push_back(to_string(solver));
  j["refine"] = {{"enabled", s.refine_enabled},
                 {"solvers", solvers},
                 {"starts", s.refine.starts},
                 {"certify", to_string(s.refine.certify)}};
  const VerifyOptions& v = job.verify;
  Json scenarios = Json::array();
  for (const Scenario& sc : v.scenarios) scenarios.push_back(scenario_to_json(sc));
  j["verify"] = {{"enabled", v.enabled},
                 {"path", std::string(to_string(v.path))},
                 {"max_sample", v.max_sample},
                 {"scenarios", scenarios},
                 {"thresholds",
                  {{"angle", v.thresholds.angle},
                   {"force", v.thresholds.force},
                   {"event_time", v.thresholds.event_time}}}};
  j["output"] = {{"trajectories", job.output.trajectories}, {"designs_csv", job.output.designs_csv}};
  return j;
}

}  // namespace limbmatch
