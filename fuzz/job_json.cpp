// The design job reader (io/job.hpp: parse_job) on arbitrary text. A job it
// accepts must read back from its resolved form (resolved_job_json) unchanged.
#include "fuzz_support.hpp"
#include "limbmatch/io/job.hpp"

using namespace limbmatch;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::run([&] {
    const Job job = parse_job(parse_json_text(fuzz::text(data, size), "job.json"), "job.json");
    const Json resolved = resolved_job_json(job);
    Job back;
    try {
      back = parse_job(resolved, "resolved");
    } catch (const InputError& e) {
      fuzz::fail("the resolved form of an accepted job is refused:", e.what());
    }
    fuzz::check(resolved_job_json(back) == resolved, "the resolved job does not read back");
  });
  return 0;
}
