// Number text for messages and output: the shortest decimal that reads back
// as the same double, so a value in a message can be pasted into a job.
#pragma once

#include <string>

namespace limbmatch {

std::string format_number(double x);

}  // namespace limbmatch
