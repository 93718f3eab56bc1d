// The wording of the common rules on a number, shared by every validate():
// each returns "" when x obeys the rule, else the reason with the value found
// ("must be > 0 m; got -1"). A non-finite x breaks every rule ("must be
// finite; got nan"). Nothing is allocated when the rule holds, so that checks
// on a hot path (a scenario before each simulation) cost a few comparisons.
#pragma once

#include <string>
#include <string_view>

namespace limbmatch {

// `unit` as printed after the bound ("m", "kg m^2"), "" for none.
std::string check_positive(double x, std::string_view unit);              // > 0
std::string check_at_least(double x, double lo, std::string_view unit);   // >= lo
std::string check_finite(double x);
// lo <= x <= hi, said as "must lie in [lo, hi] <unit>; got x".
std::string check_within(double x, double lo, double hi, std::string_view unit);

}  // namespace limbmatch
