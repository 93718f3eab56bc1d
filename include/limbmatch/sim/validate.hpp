// The rules a scenario obeys (scenario.hpp): positive times and steps,
// tolerances in [1e-15, 1), a knee that starts unhyperextended when the lock
// is on, surfaces with the hip on their free side, a torque table in
// increasing time. Problems have paths relative to the scenario, named as
// its JSON keys (`initial.knee`, `surfaces[0].restitution`, `torques[2].t`);
// none means valid. Cheap and allocation-free when the scenario is valid:
// simulate() checks its scenario on every call.
#pragma once

#include <vector>

#include "limbmatch/core/input_error.hpp"
#include "limbmatch/sim/scenario.hpp"

namespace limbmatch {

// A wall's position is reported at `x`, a ground's at `y`, a half-plane's at
// `point`; restitution in [0, 1]; a unit normal, horizontal for a wall and
// (0, 1) for a ground, with the hip on the free side.
std::vector<InputProblem> validate(const Surface& surface);

std::vector<InputProblem> validate(const Scenario& scenario);

}  // namespace limbmatch
