// The scenario object of `limbmatch simulate` (README "Simulating a swing"):
// checked reading with JSON paths in every problem, and the resolved form with
// every default filled in, so that a run can be repeated exactly.
#pragma once

#include <string>

#include "limbmatch/io/json_input.hpp"
#include "limbmatch/sim/scenario.hpp"

namespace limbmatch {

// Reads and checks a scenario object at `path` (every problem goes to `diag`):
// the JSON's shape here, the values by validate() (sim/validate.hpp).
Scenario parse_scenario(const Json& j, const std::string& path, Diagnostics& diag);
// Reads a scenario's JSON without checking its values, for a caller whose
// own validate() checks them (the verification options).
Scenario read_scenario(const Json& j, const std::string& path, Diagnostics& diag);

// The resolved scenario: every key, defaults included.
Json scenario_to_json(const Scenario& sc);

}  // namespace limbmatch
