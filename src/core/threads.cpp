#include "limbmatch/core/threads.hpp"

#include <algorithm>

#include <tbb/info.h>
#include <tbb/task_arena.h>

namespace limbmatch {

int available_threads() { return std::max(1, tbb::info::default_concurrency()); }

namespace {

std::string cores_text(int n) { return std::to_string(n) + (n == 1 ? " core" : " cores"); }

}  // namespace

ThreadCount resolve_threads(int requested) {
  ThreadCount t;
  t.requested = requested;
  const int cores = available_threads();
  if (requested <= 0) {
    t.used = cores;
    if (requested < 0)
      t.note = std::to_string(requested) + " threads requested; using all " + cores_text(cores);
  } else if (requested > cores) {
    t.used = cores;
    t.note = std::to_string(requested) + " threads requested, more than the " +
             cores_text(cores) + " available; using " + std::to_string(cores);
  } else {
    t.used = requested;
  }
  return t;
}

void run_with_threads(int threads, const std::function<void()>& work) {
  if (tbb::this_task_arena::max_concurrency() == threads) {
    work();
    return;
  }
  tbb::task_arena arena(threads);
  arena.execute(work);
}

}  // namespace limbmatch
