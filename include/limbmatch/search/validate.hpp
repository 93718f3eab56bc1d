// The rules a design search's inputs obey (design_space.hpp,
// search_options.hpp, refine.hpp): ranges [lo, hi] with 0 <= lo <= hi, free
// masses that can lie on their links, positive steps and tolerances, the
// number of free masses each method supports, the factor range of `similar`.
// Problems have paths named as the design job's keys; the parts' paths are
// relative to the part (`thigh.free[0].mass`, `position_step`), the whole
// search's start at the job's keys (`design.thigh.free[0].mass`,
// `search.position_step`). None means valid.
#pragma once

#include <vector>

#include "limbmatch/core/input_error.hpp"
#include "limbmatch/model/limb.hpp"
#include "limbmatch/search/design_space.hpp"
#include "limbmatch/search/refine.hpp"
#include "limbmatch/search/search_options.hpp"

namespace limbmatch {

// Each link: length > 0, fixed parts on it (`thigh.fixed.masses[0].mass`),
// every free mass's `mass` and `position` (or `offset`) range valid and not
// starting beyond the link.
std::vector<InputProblem> validate(const DesignSpace& space);

// `similar` only: `lambda` a valid range holding a positive factor.
std::vector<InputProblem> validate(const MatchSpec& match);

// Steps and tolerance > 0, threads >= 0, max_points > 0.
std::vector<InputProblem> validate(const SearchOptions& options);

// starts, iteration and evaluation limits >= 1, tolerances > 0, known solvers.
std::vector<InputProblem> validate(const RefineOptions& options);

// `closest`: a finite target with one value per design variable of `space`.
std::vector<InputProblem> validate(const Objective& objective, const DesignSpace& space);

// What search(), plan_enumeration() and count_solutions() check at entry:
// `design`, `match`, `search` and `objectives[i]` as above, and the rules
// that join them: free masses per link for the method (`design.thigh.free`),
// the similar level's method and solve.
std::vector<InputProblem> validate_search(const DesignSpace& space, const MatchSpec& match,
                                          const SearchOptions& options,
                                          const std::vector<Objective>& objectives = {});

// What refine() checks: `design`, `match`, `objective` and `refine` as above.
std::vector<InputProblem> validate_refine(const DesignSpace& space, const MatchSpec& match,
                                          const Objective& objective,
                                          const RefineOptions& options);

// Whether a valid design space can match `reference` at all, at job paths:
// the link lengths the level forces (`design.thigh.length`), and every matched
// coefficient within the interval the space can reach (`design`).
std::vector<InputProblem> validate_reachable(const Limb& reference, const DesignSpace& space,
                                             const MatchSpec& match);

}  // namespace limbmatch
