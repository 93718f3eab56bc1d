// The limb file reader (io/limb_json.hpp) on arbitrary text: what
// load_limb_file reads (a limb, or a design job's `reference`). A limb it
// accepts must have finite coefficients and read back from limb_to_json.
#include <cmath>

#include "fuzz_support.hpp"
#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/model/coefficients.hpp"
#include "limbmatch/model/validate.hpp"

using namespace limbmatch;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::run([&] {
    const Json doc = parse_json_text(fuzz::text(data, size), "limb.json");
    const Limb limb = parse_limb_document(doc, "limb.json");

    fuzz::check(validate(limb).empty(), "an accepted limb fails validate()");
    for (double c : to_array(coefficients(limb)))
      fuzz::check(std::isfinite(c), "an accepted limb has a non-finite coefficient");

    Diagnostics again;
    const Limb back = parse_limb(limb_to_json(limb), "", again);
    fuzz::check(again.empty(), "limb_to_json of an accepted limb is refused");
    fuzz::check(to_array(coefficients(back)) == to_array(coefficients(limb)),
                "limb_to_json does not give the same coefficients back");
  });
  return 0;
}
