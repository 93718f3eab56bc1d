// The rules a limb's parts obey (limb.hpp, anthropometry.hpp): masses and
// inertias >= 0, every part on its link, positive lengths, a limb whose mass
// matrix is positive definite. Each validate() returns the problems found,
// paths relative to the object and named as the limb file's keys
// (`thigh.masses[1].position`); none means valid.
#pragma once

#include <vector>

#include "limbmatch/core/input_error.hpp"
#include "limbmatch/model/anthropometry.hpp"
#include "limbmatch/model/limb.hpp"

namespace limbmatch {

// length > 0; every point mass and segment with mass >= 0 on [0, length],
// segments' inertia_com >= 0 (paths `length`, `masses[i].mass`,
// `segments[i].com`, ...).
std::vector<InputProblem> validate(const Link& link);

// The parts of a link of the given length (`masses[i]...`, `segments[i]...`;
// the design space's fixed parts, whose link length is the design link's).
std::vector<InputProblem> validate_parts(const Link& link, double length);

// Both links (`thigh.`, `shank.`), then, when they are valid, that the swing
// is defined: the shank carries mass away from the knee (`shank`) and the
// mass matrix is not singular at full extension ("").
std::vector<InputProblem> validate(const Limb& limb);

// What the equations of motion need of a limb: finite numbers, links of
// positive length. The simulation and the verification take limbs that break
// the physical rules above: a search's designs lie on their bounds up to
// round-off (a mass of -1e-9 kg, a position 1e-16 m past the link's end),
// and equal coefficients give equal motion for negative masses too.
std::vector<InputProblem> validate_numbers(const Limb& limb);

// length > 0, radii >= 0, density > 0.
std::vector<InputProblem> validate(const TruncatedCone& cone);

// body_mass in (0, 500) kg, thigh_length and shank_length in (0, 1.5) m.
std::vector<InputProblem> validate(const AnthropometrySpec& spec);

}  // namespace limbmatch
