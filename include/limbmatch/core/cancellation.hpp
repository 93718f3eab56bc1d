// One cancellation token for a long computation: the caller owns it, passes
// a pointer down (nullptr = never cancelled), and may request it from any
// thread or from a signal handler; the computation polls it and stops at its
// next check, reporting what it finished. Several jobs with their own tokens
// cancel independently (no process-wide flag).
//
// Every polling loop in limbmatch checks often enough that a computation
// returns within 0.1 s of work after the request (the search's tuple and pair
// loops, the count, each refinement solve's callbacks, every 16 integration
// steps of a simulation); tests/cancellation_test.cpp measures it.
#pragma once

#include <atomic>

namespace limbmatch {

class Cancellation {
 public:
  Cancellation() = default;
  Cancellation(const Cancellation&) = delete;
  Cancellation& operator=(const Cancellation&) = delete;

  // Asks the computations holding this token to stop. Async-signal-safe (a
  // lock-free atomic store) and callable from any thread, any number of times.
  void request() noexcept { requested_.store(true, std::memory_order_relaxed); }

  // Whether a stop was requested: one relaxed atomic load, cheap to poll.
  bool requested() const noexcept { return requested_.load(std::memory_order_relaxed); }

  // Makes the token usable again for another computation (not while one runs).
  void reset() noexcept { requested_.store(false, std::memory_order_relaxed); }

 private:
  static_assert(std::atomic<bool>::is_always_lock_free,
                "a signal handler may only touch lock-free atomics");
  std::atomic<bool> requested_{false};
};

// The polling test used everywhere: false for no token.
inline bool cancelled(const Cancellation* token) noexcept {
  return token != nullptr && token->requested();
}

}  // namespace limbmatch
