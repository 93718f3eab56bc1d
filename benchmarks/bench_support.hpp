// Shared inputs of the benchmark programs.
#pragma once

#include "limbmatch/model/limb.hpp"

namespace limbmatch::bench {

// Rasouli & Reed 2021, Table 1 (problems/sys_h.json).
inline Limb sys_h() {
  Limb limb;
  limb.thigh = {0.6, {{4.0, 0.2}, {3.5, 0.4}}, {}};
  limb.shank = {0.5, {{2.0, 0.1}, {1.5, 0.3}}, {}};
  return limb;
}

}  // namespace limbmatch::bench
