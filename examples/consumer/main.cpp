// limbmatch from another project: a healthy limb's coefficients, the lightest
// matching prosthesis of a small design space, refined, and both designs
// verified by simulating them from their own bodies against the healthy limb.
#include <cstdio>

#include <limbmatch/core/version.hpp>
#include <limbmatch/model/coefficients.hpp>
#include <limbmatch/search/refine.hpp>
#include <limbmatch/search/search.hpp>
#include <limbmatch/verify/verify.hpp>

using namespace limbmatch;

int main() {
  // Paper 2's Sys H: two point masses per link (mass [kg], position from the joint [m]).
  const Limb healthy{{0.6, {{4.0, 0.2}, {3.5, 0.4}}, {}}, {0.5, {{2.0, 0.1}, {1.5, 0.3}}, {}}};
  const Coefficients target = coefficients(healthy);
  std::printf("limbmatch %s: a = %.4f, d = %.4f, e = %.4f, f = %.4f\n", kVersion, target.a,
              target.d, target.e, target.f);

  // Two free masses per link, each placed from the one before (offset).
  DesignSpace space;
  space.thigh.length = space.thigh.fixed.length = 0.6;
  space.shank.length = space.shank.fixed.length = 0.5;
  const PositionAnchor offset = PositionAnchor::previous;
  space.thigh.free = {{.name = "m1a", .mass = {0, 8}, .position = {0, 0.4}},
                      {.name = "m1b", .mass = {0, 7}, .position = {0, 0.4}, .anchor = offset}};
  space.shank.free = {{.name = "m2a", .mass = {0, 4}, .position = {0, 0.2}},
                      {.name = "m2b", .mass = {0, 3}, .position = {0, 0.4}, .anchor = offset}};
  const MatchSpec match;  // kinematic: a, b, d, e, f, h equal
  const Objective lightest{ObjectiveKind::min_mass, {}};
  const SearchSummary found = search(space, target, match, SearchOptions{}, {lightest});
  const KeptDesign& best = found.best.front().design;
  std::printf("search: %llu of %llu grid designs match, the lightest %.4f kg\n",
              static_cast<unsigned long long>(found.solutions),
              static_cast<unsigned long long>(found.points), best.total_mass);

  // Ipopt's backend is an optional module; NLopt's SLSQP is always there.
  std::printf("ipopt: %s\n", solver_availability(Solver::ipopt).detail.c_str());
  const Solver solver = solver_available(Solver::ipopt) ? Solver::ipopt : Solver::nlopt_slsqp;
  const RefineReport refined = refine(space, target, match, lightest, best.x, solver, {});
  std::printf("refine (%s): %s, %.4f kg\n", to_string(solver).c_str(),
              to_string(refined.status).c_str(), refined.objective);

  VerifyOptions verify;
  verify.scenarios = default_verify_scenarios();  // paper 2's swing, free and against a wall
  const std::vector<Verification> verdicts =
      verify_designs({realize(space, best.x), realize(space, refined.x)},
                     simulate_reference(healthy, verify), match.level, verify);
  for (std::size_t i = 0; i < verdicts.size(); ++i)
    std::printf("verify %s: %s\n", i == 0 ? "grid design" : "refined design",
                verdicts[i].verified ? "verified" : verdicts[i].reason.c_str());
  return verdicts[0].verified && verdicts[1].verified ? 0 : 1;
}
