// The JSON writers of the search's results: a design with its variables,
// coefficients and residuals, a refinement solve, a search summary.
#pragma once

#include <string>

#include "limbmatch/io/json_input.hpp"
#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/search/design_space.hpp"
#include "limbmatch/search/refine.hpp"
#include "limbmatch/search/search.hpp"

namespace limbmatch {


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
