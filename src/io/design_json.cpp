#include "limbmatch/io/design_json.hpp"

#include <cmath>

#include "limbmatch/io/limb_json.hpp"

namespace limbmatch {

namespace {

Json coefficients_json(const CoefficientArray& v) {
  Json j = Json::object();
  for (std::size_t i = 0; i < kCoefficientCount; ++i) j[std::string(kCoefficientNames[i])] = v[i];
  return j;
}

}  // namespace

Json saving_json(double healthy_mass, double total_mass) {
  return {{"kg", healthy_mass - total_mass},
          {"percent", 100.0 * (healthy_mass - total_mass) / healthy_mass}};
}

Json design_limb_json(const DesignSpace& space, const DesignVector& x) {
  const Limb limb = realize(space, x);
  return {{"thigh", link_to_json(limb.thigh, space.thigh.mass_roles, space.thigh.segment_roles,
                                 space.thigh.segment_cones)},
          {"shank", link_to_json(limb.shank, space.shank.mass_roles, space.shank.segment_roles,
                                 space.shank.segment_cones)}};
}

Json design_json(const DesignSpace& space, const Coefficients& target, const MatchSpec& match,
                 const KeptDesign& design, double healthy_mass) {
  Json j;
  j["index"] = design.index;
  Json vars = Json::object(), pos = Json::object();
  std::size_t i = 0;
  for (const DesignLink* link : {&space.thigh, &space.shank}) {
    const auto abs = absolute_positions(*link, design.x.data() + i);
    for (std::size_t k = 0; k < link->free.size(); ++k) {
      const FreeMass& fm = link->free[k];
      vars[fm.name] = design.x[i + 2 * k];
      vars[position_variable_name(fm)] = design.x[i + 2 * k + 1];
      pos[fm.name] = abs[k];
    }
    i += 2 * link->free.size();
  }
  j["variables"] = vars;
  j["positions"] = pos;
  j["total_mass"] = design.total_mass;
  j["prosthesis_mass"] = design_prosthesis_mass(space, design.x);
  if (!std::isnan(healthy_mass) && healthy_mass > 0.0)
    j["saving"] = saving_json(healthy_mass, design.total_mass);
  j["mass_ratio"] = design.mass_ratio;
  j["lambda"] = design.lambda;
  const Coefficients c = coefficients(realize(space, design.x));
  j["coefficients"] = coefficients_json(to_array(c));
  auto scaled = to_array(target);
  if (match.level == MatchLevel::similar)
    for (std::size_t k = 0; k < 5; ++k) scaled[k] *= design.lambda;
  j["residuals"] = coefficients_json(relative_residuals(c, from_array(scaled)));
  j["max_residual"] = max_relative_residual(c, target, match.level, design.lambda);
  j["limb"] = design_limb_json(space, design.x);
  return j;
}

Json refine_report_json(const DesignSpace& space, const RefineReport& r) {
  Json j;
  j["solver"] = to_string(r.solver);
  j["status"] = to_string(r.status);
  j["message"] = r.message;
  j["iterations"] = r.iterations;
  j["evaluations"] = r.evaluations;
  j["seconds"] = r.seconds;
  j["objective"] = r.objective;
  j["max_residual"] = r.max_residual;
  j["max_violation"] = r.max_violation;
  j["lambda"] = r.lambda;
  Json vars = Json::object();
  std::size_t i = 0;
  for (const DesignLink* link : {&space.thigh, &space.shank})
    for (const FreeMass& fm : link->free) {
      if (i + 1 < r.x.size()) {
        vars[fm.name] = r.x[i];
        vars[position_variable_name(fm)] = r.x[i + 1];
      }
      i += 2;
    }
  j["variables"] = vars;
  return j;
}

Json search_summary_json(const DesignSpace& space, const Coefficients& target,
                         const MatchSpec& match, const SearchSummary& s, double healthy_mass) {
  Json j;
  j["level"] = std::string(to_string(s.level));
  j["method"] = to_string(s.method);
  if (s.level == MatchLevel::similar) j["lambda"] = {match.lambda.lo, match.lambda.hi};
  j["points"] = s.points;
  j["solutions"] = s.solutions;
  j["degenerate"] = s.degenerate;
  j["threads"] = s.threads;
  j["seconds"] = s.seconds;
  j["best"] = Json::array();
  for (const auto& b : s.best) {
    Json o;
    o["objective"] = b.objective.name();
    if (b.objective.kind == ObjectiveKind::closest) o["target"] = b.objective.target;
    o["found"] = b.found;
    if (b.found) {
      o["value"] = b.value;
      o["design"] = design_json(space, target, match, b.design, healthy_mass);
    }
    j["best"].push_back(o);
  }
  j["pareto_count"] = s.pareto_count;
  j["pareto"] = Json::array();
  for (const auto& d : s.pareto)
    j["pareto"].push_back(design_json(space, target, match, d, healthy_mass));
  j["sample"] = Json::array();
  for (const auto& d : s.sample)
    j["sample"].push_back(design_json(space, target, match, d, healthy_mass));
  return j;
}

}  // namespace limbmatch
