#include "limbmatch/app/validation.hpp"

#include <string>

#include "limbmatch/app/run.hpp"

namespace limbmatch {

Json validation_json(const Job& job, std::string_view force_hint) {
  const SearchJob& s = job.search;
  const GridSize grid = grid_size(job, force_hint);
  Json out = {{"valid", true},
              {"grid_points", grid.points},
              {"max_points", grid.max_points},
              {"within_max_points", grid.within},
              {"estimated_search_seconds", grid.estimated_seconds},
              {"match", std::string(to_string(s.match.level))},
              {"method", to_string(s.options.method)}};
  if (!grid.within) out["refusal"] = grid.message;
  return out;
}

}  // namespace limbmatch
