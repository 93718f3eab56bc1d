// Long calls from Python: the work runs on a thread of its own with the GIL
// released, while the calling thread waits and, every 20 ms, takes the GIL
// to let Python handle pending signals (PyErr_CheckSignals, which only acts
// on the main thread). When a handler raises (Ctrl-C: KeyboardInterrupt) the
// work's cancellation token is requested, the work stops at its next check
// (within 0.1 s of work, core/cancellation.hpp), and the exception goes on
// to the caller. Other Python threads run meanwhile.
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
