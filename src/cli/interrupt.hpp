// Ctrl-C (SIGINT) and SIGTERM for the command line: while an InterruptScope
// lives, the first signal requests its Cancellation (all the handler does, a
// lock-free atomic store) and the running command stops at its next check; a
// second signal terminates at once, as if no handler were installed.
#pragma once

#include "limbmatch/core/cancellation.hpp"

namespace limbmatch::cli {

class InterruptScope {
 public:
  explicit InterruptScope(Cancellation& token);
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

}  // namespace limbmatch::cli
