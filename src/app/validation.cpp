#include "limbmatch/app/validation.hpp"

#include <string>

#include "limbmatch/app/run.hpp"
#include "limbmatch/io/coefficients_json.hpp"
#include "limbmatch/io/limb_json.hpp"

namespace limbmatch {

namespace {

// What a link of the reference amounts to: its mass, centre of mass and
// inertias, so a preset's numbers can be seen before a run.
Json link_summary(const Link& link) {
  const LinkMoments m = moments(link);
  Json j = {{"length", link.length}, {"mass", m.mass}};
  j["com"] = m.mass > 0.0 ? Json(m.first / m.mass) : Json();
  j["inertia_proximal"] = m.second;
  j["inertia_com"] = m.mass > 0.0 ? Json(m.second - m.first * m.first / m.mass) : Json();
  return j;
}

}  // namespace

Json validation_json(const Job& job, std::string_view force_hint) {
  const SearchJob& s = job.search;
  const GridSize grid = grid_size(job, force_hint);
  Json out = {{"valid", true},
              {"grid_points", grid.points},
              {"max_points", grid.max_points},
              {"within_max_points", grid.within},
              {"estimated_search_seconds", grid.estimated_seconds},
              {"match", std::string(to_string(s.match.level))},
              {"method", to_string(s.options.method)}};
  if (!grid.within) out["refusal"] = grid.message;
  // What the job resolved to: the reference limb (a preset's segments
  // included) and the design space (a residual limb and confined ranges
  // included), in the job format.
  const Json resolved = resolved_job_json(job);
  out["reference"] = {{"limb", resolved["reference"]},
                      {"thigh", link_summary(s.reference.thigh)},
                      {"shank", link_summary(s.reference.shank)},
                      {"total_mass", total_mass(s.reference)},
                      {"coefficients", coefficients_json(s.target)}};
  out["design"] = resolved["design"];
  out["design"]["thigh"]["fixed_summary"] = link_summary(s.space.thigh.fixed);
  out["design"]["shank"]["fixed_summary"] = link_summary(s.space.shank.fixed);
  out["design"]["residual_limb_mass"] =
      residual_limb_mass(s.space.thigh) + residual_limb_mass(s.space.shank);
  if (!s.notes.empty()) out["notes"] = s.notes;
  return out;
}

}  // namespace limbmatch
