#include "interruptible.hpp"

#include <csignal>

#include <atomic>

namespace limbmatch::python {

namespace {

unsigned long g_main_thread = 0;
std::atomic<Cancellation*> g_token{nullptr};
struct sigaction g_previous {};
static_assert(std::atomic<Cancellation*>::is_always_lock_free);

extern "C" void on_sigint(int sig, siginfo_t* info, void* context) {
  if (Cancellation* token = g_token.load()) token->request();
  if (g_previous.sa_flags & SA_SIGINFO)
    g_previous.sa_sigaction(sig, info, context);
  else
    g_previous.sa_handler(sig);
}

bool is_function(const struct sigaction& a) {
  if (a.sa_flags & SA_SIGINFO) return a.sa_sigaction != nullptr;
  return a.sa_handler != SIG_DFL && a.sa_handler != SIG_IGN && a.sa_handler != nullptr;
}

}  // namespace

void note_main_thread() {
  g_main_thread = pybind11::module_::import("threading")
                      .attr("main_thread")()
                      .attr("ident")
                      .cast<unsigned long>();
}

SigintScope::SigintScope(Cancellation& token) {
  if (PyThread_get_thread_ident() != g_main_thread) return;
  struct sigaction current {};
  if (sigaction(SIGINT, nullptr, &current) != 0 || !is_function(current)) return;
  g_previous = current;
  g_token = &token;
  struct sigaction chained {};
  chained.sa_sigaction = on_sigint;
  chained.sa_flags = SA_SIGINFO | (current.sa_flags & SA_ONSTACK);
  sigemptyset(&chained.sa_mask);
  installed_ = sigaction(SIGINT, &chained, nullptr) == 0;
  if (!installed_) g_token = nullptr;
}

SigintScope::~SigintScope() {
  if (!installed_) return;
  sigaction(SIGINT, &g_previous, nullptr);
  g_token = nullptr;
}

}  // namespace limbmatch::python
