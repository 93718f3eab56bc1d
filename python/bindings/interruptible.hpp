// Calls from Python that may run long, with the GIL released and Ctrl-C
// stopping them through the work's cancellation token (the work stops at its
// next check, within 0.1 s of work: core/cancellation.hpp).
//
// call_interruptible (batches, design jobs): the work runs on a thread of
// its own, while the calling thread waits and, every 20 ms, takes the GIL to
// let Python handle pending signals (PyErr_CheckSignals, which only acts on
// the main thread). When a handler raises (Ctrl-C: KeyboardInterrupt) the
// token is requested and the exception goes on to the caller.
//
// call_here (one swing, often tens of microseconds: starting a thread would
// cost as much): the work runs on the calling thread; on the main thread a
// SIGINT handler chained in front of Python's requests the token as well
// for the call's duration, and Python's own handler then raises
// KeyboardInterrupt as the call returns.
#pragma once

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include <pybind11/pybind11.h>

#include "limbmatch/core/cancellation.hpp"

namespace limbmatch::python {

// Chains a SIGINT handler that requests `token` in front of the one
// installed (Python's), on the main thread only; elsewhere, or when SIGINT
// has no handler function, it does nothing.
class SigintScope {
 public:
  explicit SigintScope(Cancellation& token);
  ~SigintScope();
  SigintScope(const SigintScope&) = delete;
  SigintScope& operator=(const SigintScope&) = delete;

 private:
  bool installed_ = false;
};

// Records the interpreter's main thread (at import).
void note_main_thread();

// Runs `work()` on this thread with the GIL released (see above); raises
// KeyboardInterrupt (or what Python's handler raises) when SIGINT came.
// Call with the GIL held.
template <class Work>
auto call_here(Cancellation& token, Work&& work) -> decltype(work()) {
  std::optional<decltype(work())> result;
  {
    const SigintScope sigint(token);
    pybind11::gil_scoped_release release;
    result.emplace(work());
  }
  if (token.requested() && PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
  return std::move(*result);
}

// Runs `work()` (which must not touch Python objects without taking the
// GIL) and returns its result; rethrows what it throws, or the exception a
// signal handler raised. Call with the GIL held.
template <class Work>
auto call_interruptible(Cancellation& token, Work&& work) -> decltype(work()) {
  using Result = decltype(work());
  std::optional<Result> result;
  std::exception_ptr failure;
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  std::optional<pybind11::error_already_set> raised;
  {
    pybind11::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result.emplace(work());
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
      finished.notify_one();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(20), [&] { return done; })) {
      lock.unlock();
      if (!raised) {
        pybind11::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
          raised.emplace();  // fetches the exception the handler raised
          token.request();
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (raised) throw std::move(*raised);
  if (failure) std::rethrow_exception(failure);
  return std::move(*result);
}

}  // namespace limbmatch::python
