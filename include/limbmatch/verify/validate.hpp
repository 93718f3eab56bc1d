// The rules verification options obey (verify.hpp): at least one valid
// scenario, positive thresholds, threads >= 0. Paths relative to the options,
// named as the design job's `verify` keys (`scenarios[1].duration`,
// `thresholds.angle`); none means valid.
#pragma once

#include <vector>

#include "limbmatch/core/input_error.hpp"
#include "limbmatch/verify/verify.hpp"

namespace limbmatch {

std::vector<InputProblem> validate(const VerifyOptions& options);

}  // namespace limbmatch
