// Enumeration of a link's grid tuples in parallel (internal to the search
// layer): which variables are gridded, their axes, the tuple loop over the
// outermost axis on TBB, and the progress and cancellation poller every loop
// ticks. Rows come out in increasing grid index whatever the thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

#include <tbb/parallel_for.h>

#include "enumerate.hpp"

namespace limbmatch::detail {

// Progress and cancellation of the planning phase. Progress is counted in
// tuples (both links' grids together, `total`): each finished outer grid
// value adds the tuples under it, so the fraction is linear in the tuples
// enumerated whichever link they belong to. It goes to the sink per finished
// outer value and, inside long inner loops, every 2^16 tuples; the token is polled every 2^8 tuples (a few microseconds of work),
// and a worker that sees it returns: the outer values not yet started return
// at their first check, so the parallel loops end within that much work.
struct Poller {
  const ProgressCallback* callback = nullptr;
  const Cancellation* cancel = nullptr;
  double total = 1.0;  // tuples of both links' grids
  std::atomic<std::uint64_t> done{0};  // tuples under the outer values finished
  std::mutex mutex;
  std::atomic<bool> cut{false};  // some worker stopped early: the plan is partial

  bool stopped() {
    if (!cancelled(cancel)) return false;
    cut = true;
    return true;
  }
  void report() {
    if (!callback || !*callback) return;
    std::lock_guard<std::mutex> lock(mutex);
    (*callback)(std::min(1.0, static_cast<double>(done.load()) / total));
  }
  // One outer grid value finished, with the `tuples` under it.
  void finished_one(std::uint64_t tuples) {
    done += tuples;
    report();
  }
  // Called once per tuple; true when the worker should stop.
  bool tick(std::uint64_t k) {
    if ((k & 0xffff) == 0xffff) report();
    return (k & 0xff) == 0xff && stopped();
  }
};

// Which variables of a link are gridded: for eliminate the position variables
// (for full with two free masses all but the last); for grid all of them.
inline std::vector<std::size_t> gridded_vars(const DesignLink& link, const MatchSpec& match,
                                             const SearchOptions& o) {
  std::vector<std::size_t> out;
  const std::size_t n = link.free.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (o.method == SearchMethod::grid) {
      out.push_back(2 * i);
      out.push_back(2 * i + 1);
    } else if (!(match.level == MatchLevel::full && i + 1 == n)) {
      out.push_back(o.solve == SolveFor::positions ? 2 * i : 2 * i + 1);
    }
  }
  return out;
}

inline std::vector<GridAxis> link_axes(const DesignLink& link,
                                       const std::vector<std::size_t>& vars,
                                       const SearchOptions& o) {
  std::vector<GridAxis> axes;
  for (std::size_t v : vars) {
    const FreeMass& fm = link.free[v / 2];
    axes.push_back(v % 2 == 0 ? grid_axis(fm.mass, o.mass_step)
                              : grid_axis(fm.position, o.position_step));
  }
  return axes;
}

inline std::uint64_t axes_size(const std::vector<GridAxis>& axes) {
  std::uint64_t n = 1;
  for (const auto& a : axes) n *= a.count;
  return n;
}

// Enumerates a link's grid, the outermost axis in parallel: for each of its
// values i0, make(index, vars, sink) is called for every tuple in increasing
// index with sink = sink_for(i0), and make hands the tuple's rows to sink.
template <class Make, class SinkFor>
void for_each_tuple(const std::vector<std::size_t>& vars, const std::vector<GridAxis>& axes,
                    Make make, SinkFor sink_for, Poller& poller) {
  const std::size_t outer = axes.empty() ? 1 : axes[0].count;
  const std::uint64_t inner = axes.empty() ? 1 : axes_size(axes) / std::max<std::size_t>(1, outer);
  tbb::parallel_for(std::size_t{0}, outer, [&](std::size_t i0) {
    if (poller.stopped()) return;
    auto sink = sink_for(i0);
    LinkVars x{};
    std::vector<std::size_t> digit(axes.size(), 0);
    if (!axes.empty()) digit[0] = i0;
    for (std::uint64_t k = 0; k < inner; ++k) {
      // Decode k into the inner digits (last axis fastest).
      std::uint64_t rest = k;
      for (std::size_t a = axes.size(); a-- > 1;) {
        digit[a] = rest % axes[a].count;
        rest /= axes[a].count;
      }
      for (std::size_t a = 0; a < axes.size(); ++a) x[vars[a]] = axes[a].value(digit[a]);
      make(static_cast<std::uint64_t>(i0) * inner + k, x, sink);
      if (poller.tick(k)) return;
    }
    poller.finished_one(inner);
  });
}

// Appends the parts to `out` in order, releasing each part once it is
// copied (the rows exist twice while this runs).
template <class T>
void concatenate(std::vector<std::vector<T>>& parts, std::vector<T>& out) {
  std::size_t n = out.size();
  for (const auto& p : parts) n += p.size();
  out.reserve(n);
  for (auto& p : parts) {
    out.insert(out.end(), p.begin(), p.end());
    std::vector<T>().swap(p);
  }
}

// The rows of a link in increasing index: each outer value's rows are
// collected apart and then concatenated in order, so the result is
// thread-independent.
template <class Row, class Make>
void build_rows(const std::vector<std::size_t>& vars, const std::vector<GridAxis>& axes, Make make,
                std::vector<Row>& rows, Poller& poller) {
  std::vector<std::vector<Row>> parts(axes.empty() ? 1 : axes[0].count);
  for_each_tuple(
      vars, axes, make,
      [&](std::size_t i0) { return [&part = parts[i0]](const Row& r) { part.push_back(r); }; },
      poller);
  concatenate(parts, rows);
}

}  // namespace limbmatch::detail
