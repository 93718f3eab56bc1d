// The answer of `limbmatch validate` (and the service's POST /v1/validate)
// for a job that parsed: valid, its grid size against search.max_points,
// the match level and the search method; `refusal` when the grid is too large.
#pragma once

#include <string_view>

#include "limbmatch/io/job.hpp"

namespace limbmatch {

// `force_hint` as for grid_size(): how the caller's user forces a run.
Json validation_json(const Job& job, std::string_view force_hint);

}  // namespace limbmatch
