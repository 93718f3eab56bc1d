// What the harnesses share: an input refused with an InputError is a normal
// outcome; anything else escaping (another exception, a crash, a sanitizer
// report, a broken invariant, a hang) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "limbmatch/core/input_error.hpp"

namespace limbmatch::fuzz {

// A broken invariant: reported and aborted, so that libFuzzer keeps the input.
[[noreturn]] inline void fail(const char* what, const char* detail = "") {
  std::fprintf(stderr, "limbmatch fuzz: %s %s\n", what, detail);
  std::abort();
}

inline void check(bool ok, const char* what, const char* detail = "") {
  if (!ok) fail(what, detail);
}

// Runs body(); InputError is a refusal and ends the input, any other
// exception is a finding.
template <class Body>
void run(Body&& body) {
  try {
    body();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    fail("an exception other than InputError escaped:", e.what());
  } catch (...) {
    fail("a non-std exception escaped");
  }
}

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace limbmatch::fuzz
