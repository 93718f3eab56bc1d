// One meaning of a thread count everywhere (the search, the count, the
// verification, every command): 0 = all cores, N = N worker threads, never
// more than the cores this process may run on (TBB would not start more
// workers than that anyway, and warns when asked to).
#pragma once

#include <functional>
#include <string>

namespace limbmatch {

// The cores this process may use (its CPU affinity), >= 1.
int available_threads();

struct ThreadCount {
  int requested = 0;  // as asked: 0 = all cores
  int used = 1;       // what runs: in [1, available_threads()]
  std::string note;   // why `used` is not what was asked ("" when it is, or for 0)
};

// Resolves a request: 0 (or less) = all cores; above the available cores,
// clamped to them, with a note saying so.
ThreadCount resolve_threads(int requested);

// Runs `work` with `threads` worker threads (>= 1, resolved): in the calling
// thread's arena when that has as many already (the usual case: all cores),
// whose workers stay warm from one call to the next; otherwise in a task
// arena of its own. A new arena per call cost ~0.2 ms of waking its worker,
// more than a small count takes.
void run_with_threads(int threads, const std::function<void()>& work);

}  // namespace limbmatch
