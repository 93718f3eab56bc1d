#include "limbmatch/verify/validate.hpp"

#include <string>

#include "limbmatch/core/checks.hpp"
#include "limbmatch/sim/validate.hpp"

namespace limbmatch {

std::vector<InputProblem> validate(const VerifyOptions& o) {
  std::vector<InputProblem> out;
  if (o.scenarios.empty()) out.push_back({"scenarios", "must hold at least one scenario"});
  for (std::size_t i = 0; i < o.scenarios.size(); ++i)
    append_problems(out, index_path("scenarios", i), validate(o.scenarios[i]));
  add_problem(out, check_positive(o.thresholds.angle, ""), "thresholds.angle");
  add_problem(out, check_positive(o.thresholds.force, ""), "thresholds.force");
  add_problem(out, check_positive(o.thresholds.event_time, ""), "thresholds.event_time");
  if (o.threads < 0)
    out.push_back({"threads", "must be >= 0 (0 = all cores); got " + std::to_string(o.threads)});
  return out;
}

}  // namespace limbmatch
