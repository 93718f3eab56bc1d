// The JSON writers of the search's results: a design with its variables,
// coefficients and residuals, a refinement solve, a search summary.
#pragma once

#include <limits>
#include <string>

#include "limbmatch/io/json_input.hpp"
#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/search/design_space.hpp"
#include "limbmatch/search/refine.hpp"
#include "limbmatch/search/search.hpp"

namespace limbmatch {


// One design: its variables by name, absolute positions, total mass, the
// prosthesis's mass (the total less the residual limb's fixed parts), what
// it saves against the healthy leg of mass `healthy_mass` (kg and %; left
// out when that is NaN), mass ratio, lambda, coefficients, relative
// residuals (against lambda x target for similar) and the largest one, and
// the design as a limb object (`limb`: a limb file, fixed parts with their
// roles, loadable by coeffs and simulate).
Json design_json(const DesignSpace& space, const Coefficients& target, const MatchSpec& match,
                 const KeptDesign& design,
                 double healthy_mass = std::numeric_limits<double>::quiet_NaN());

// One refinement solve: solver, status, message, iterations, evaluations,
// time, objective, residual, violation, lambda and the refined design's
// variables by name.
Json refine_report_json(const DesignSpace& space, const RefineReport& report);

Json search_summary_json(const DesignSpace& space, const Coefficients& target,
                         const MatchSpec& match, const SearchSummary& summary,
                         double healthy_mass = std::numeric_limits<double>::quiet_NaN());

// What a design of `total_mass` saves against the healthy leg of mass
// `healthy_mass` (> 0): {"kg", "percent"}, positive when lighter.
Json saving_json(double healthy_mass, double total_mass);

// The realized design as a limb-file object, fixed parts with their roles.
Json design_limb_json(const DesignSpace& space, const DesignVector& x);

}  // namespace limbmatch
