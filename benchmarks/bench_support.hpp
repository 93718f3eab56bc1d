// Shared inputs of the benchmark programs: the shipped problems, loaded as a
// user's job would load them.
#pragma once

#include <string>

#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/io/scenario_json.hpp"
#include "limbmatch/model/limb.hpp"
#include "limbmatch/sim/scenario.hpp"

namespace limbmatch::bench {

inline std::string source_path(const std::string& relative) {
  return std::string(LIMBMATCH_SOURCE_DIR) + "/" + relative;
}

// Rasouli & Reed 2021, Table 1 (problems/sys_h.json).
inline Limb sys_h() { return load_limb_file(source_path("problems/sys_h.json")); }

// Sys H's swing from toe-off with the inelastic wall (problems/sys_h_swing.json).
inline Scenario toe_off_scenario() {
  const Json doc = load_json_file(source_path("problems/sys_h_swing.json"));
  Diagnostics diag;
  Scenario sc = parse_scenario(doc.at("scenario"), "scenario", diag);
  diag.throw_if_any("problems/sys_h_swing.json");
  return sc;
}

}  // namespace limbmatch::bench
