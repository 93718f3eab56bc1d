// Shared inputs of the benchmark programs: the shipped problems, loaded as a
// user's job would load them.
#pragma once

#include <string>

#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/io/simulation_json.hpp"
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
  return load_simulation_file(source_path("problems/sys_h_swing.json")).scenario;
}

}  // namespace limbmatch::bench
