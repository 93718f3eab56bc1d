// One meaning of a thread count everywhere (the search, the count, the
// verification, every command): 0 = all cores, N = N worker threads, never
// more than the cores this process may run on (TBB would not start more
// workers than that anyway, and warns when asked to).
#pragma once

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

}  // namespace limbmatch
