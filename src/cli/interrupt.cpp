#include "interrupt.hpp"

#include <atomic>
#include <csignal>

namespace limbmatch::cli {

namespace {

std::atomic<Cancellation*> g_token{nullptr};
std::atomic<int> g_signals{0};
static_assert(std::atomic<Cancellation*>::is_always_lock_free &&
              std::atomic<int>::is_always_lock_free);

extern "C" void on_signal(int sig) {
  if (g_signals.fetch_add(1) > 0) {
    // A second signal: the user insists. Restore the default and re-raise.
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  if (Cancellation* token = g_token.load()) token->request();
}

}  // namespace

InterruptScope::InterruptScope(Cancellation& token) {
  g_signals = 0;
  g_token = &token;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

InterruptScope::~InterruptScope() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  g_token = nullptr;
}

}  // namespace limbmatch::cli
