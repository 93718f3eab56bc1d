// The three ways to plan an enumeration (internal to the search layer), each
// filling an EnumerationPlan's rows: the grid method (enumerate_grid.cpp),
// elimination solving the masses (enumerate_eliminate.cpp) and elimination
// solving the positions (enumerate_positions.cpp). plan_enumeration()
// chooses one.
#pragma once

#include <vector>

#include "enumerate.hpp"
#include "tuples.hpp"

namespace limbmatch::detail {

// Without `keep_thigh_rows` the plan keeps the shank candidates and what
// grid_thigh_rows needs to build the thigh rows later, a chunk at a time.
void plan_grid(EnumerationPlan& plan, const std::vector<GridAxis>& thigh_axes,
               const std::vector<GridAxis>& shank_axes, bool keep_thigh_rows, Poller& poller);

void plan_eliminate(EnumerationPlan& plan, const std::vector<std::size_t>& thigh_vars,
                    const std::vector<GridAxis>& thigh_axes,
                    const std::vector<std::size_t>& shank_vars,
                    const std::vector<GridAxis>& shank_axes, bool keep, Poller& poller);

void plan_positions(EnumerationPlan& plan, const std::vector<std::size_t>& thigh_vars,
                    const std::vector<GridAxis>& thigh_axes,
                    const std::vector<std::size_t>& shank_vars,
                    const std::vector<GridAxis>& shank_axes, Poller& poller);

}  // namespace limbmatch::detail
