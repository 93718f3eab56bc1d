// The search part of a design job (README "Design search"): parsing of
// `reference`, `design`, `match`, `search`, `objectives` and `refine`, and the
// JSON writers for designs and search summaries.
#pragma once

#include <string>
#include <vector>

#include "limbmatch/search/design_space.hpp"
#include "limbmatch/io/json_input.hpp"
#include "limbmatch/search/refine.hpp"
#include "limbmatch/search/search.hpp"

namespace limbmatch {

struct SearchJob {
  std::string description;
  Limb reference;
  Coefficients target;             // coefficients(reference)
  DesignSpace space;
  MatchSpec match;
  SearchOptions options;
  std::vector<Objective> objectives;  // default: min_mass, max_mass, min_ratio, max_ratio
  RefineOptions refine;
  bool refine_enabled = true;         // default: on
  std::vector<std::string> notes;     // what was decided for the user (a default solver that
                                      // cannot run here left out), for the results
};

// Reads a whole design-job document. `verify` and `output` are accepted
// without being read (the job layer reads them); every other unknown key and
// every problem (with its JSON path) goes to `diag`.
SearchJob parse_search_job(const Json& doc, Diagnostics& diag);

// Name of a free mass's position variable: "m1a" -> "l1a", otherwise
// name + "_position" or name + "_offset".
std::string position_variable_name(const FreeMass& fm);

// One design: its variables by name, absolute positions, total mass, mass
// ratio, lambda, coefficients, relative residuals (against lambda x target
// for similar) and the largest one.
Json design_json(const DesignSpace& space, const Coefficients& target, const MatchSpec& match,
                 const KeptDesign& design);

// One refinement solve: solver, status, message, iterations, evaluations,
// time, objective, residual, violation, lambda and the refined design's
// variables by name.
Json refine_report_json(const DesignSpace& space, const RefineReport& report);

Json search_summary_json(const DesignSpace& space, const Coefficients& target,
                         const MatchSpec& match, const SearchSummary& summary);

}  // namespace limbmatch
