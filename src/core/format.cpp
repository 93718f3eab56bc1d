#include "limbmatch/core/format.hpp"

#include <charconv>

namespace limbmatch {

std::string format_number(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

}  // namespace limbmatch
