// The search part of a design job (README "Design search"): reading of
// `reference`, `design`, `match`, `search`, `objectives` and `refine`. The
// readers check the JSON's shape; the rules on the values are the search
// layer's (search/validate.hpp). The writers are in design_json.hpp.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "limbmatch/io/json_input.hpp"
#include "limbmatch/search/design_space.hpp"
#include "limbmatch/search/nearest.hpp"
#include "limbmatch/search/refine.hpp"
#include "limbmatch/search/search_options.hpp"

namespace limbmatch {

struct SearchJob {
  std::string description;
  Limb reference;
  LimbCones reference_cones;       // the reference's segments given as cones, for reports
  Coefficients target;             // coefficients(reference)
  DesignSpace space;
  MatchSpec match;                 // `nearest` searches as `similar`
  std::optional<NearestSpec> nearest;  // the `nearest` level: its budgets and deviation
  SearchOptions options;
  std::vector<Objective> objectives;  // default: min_mass, max_mass, min_ratio, max_ratio
  RefineOptions refine;
  bool refine_enabled = true;         // default: on
  std::vector<std::string> notes;     // what was decided for the user (a default solver that
                                      // cannot run here left out), for the results
};

// Reads a whole design-job document. `verify` and `output` are accepted
// without being read (the job layer reads them); every other unknown key and
// every problem (with its JSON path) goes to `diag`: the JSON's shape, then
// validate_search() and validate(RefineOptions) on what was read, then, when
// all is well, whether the reference can be matched (validate_reachable).
SearchJob parse_search_job(const Json& doc, Diagnostics& diag);

}  // namespace limbmatch
