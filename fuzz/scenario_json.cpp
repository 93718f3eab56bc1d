// The scenario reader (io/scenario_json.hpp) on arbitrary text. A scenario it
// accepts must pass validate() and read back from its resolved form unchanged.
#include "fuzz_support.hpp"
#include "limbmatch/io/scenario_json.hpp"
#include "limbmatch/sim/validate.hpp"

using namespace limbmatch;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::run([&] {
    const Json doc = parse_json_text(fuzz::text(data, size), "scenario.json");
    Diagnostics diag;
    const Scenario sc = parse_scenario(doc, "", diag);
    diag.throw_if_any("scenario.json");

    fuzz::check(validate(sc).empty(), "an accepted scenario fails validate()");
    const Json resolved = scenario_to_json(sc);
    Diagnostics again;
    const Scenario back = parse_scenario(resolved, "", again);
    fuzz::check(again.empty(), "the resolved form of an accepted scenario is refused");
    fuzz::check(scenario_to_json(back) == resolved, "the resolved scenario does not read back");
  });
  return 0;
}
