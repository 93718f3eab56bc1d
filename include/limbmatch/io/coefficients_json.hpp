// The documents of `limbmatch coeffs` and `limbmatch modes` (and the
// service's POST /v1/coeffs and /v1/modes): a limb's coefficients and its
// small-oscillation normal modes.
#pragma once

#include <string>

#include "limbmatch/io/json_input.hpp"
#include "limbmatch/model/coefficients.hpp"

namespace limbmatch {

// {"a": …, "b": …, …, "s": …} in SI units.
Json coefficients_json(const Coefficients& c);

// {"gravity", "modes": [{"omega", "period", "shape": {"thigh", "shank"}}, …],
//  "locked"}: the knee-free modes in ascending omega and the straight leg's.
Json modes_json(const Coefficients& c, double gravity);

// Why `gravity` cannot be a modes computation's g ("" when it can): it must
// be finite and > 0 (the modes are sqrt(g x stiffness / inertia)).
std::string gravity_problem(double gravity);

}  // namespace limbmatch
