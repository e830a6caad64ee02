#pragma once
// The one way the core runs a loop on several cores: every parallel stage
// (prefilters, spectral lines, mask sweeps, medium building, trace batches,
// rasterisation) goes through parallelFor, so one ExecutionSettings decides the
// thread count for all of them. Bodies treat each item on its own, so results
// do not depend on how the range is cut, hence not on the thread count.
#include "schlieren/support/ExecutionSettings.h"
#include "schlieren/support/Progress.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>

namespace schlieren {

// Items [begin, end), handed out in pieces of at least `grain` items.
struct IndexRange {
  std::size_t begin = 0, end = 0, grain = 1;
};

namespace detail {
template <class Body> void runInArena(const ExecutionSettings& ex, const Body& body) {
  tbb::task_arena arena(ex.threads > 0 ? ex.threads : tbb::task_arena::automatic);
  arena.execute(body);
}
} // namespace detail

// Calls body(b, e) on disjoint pieces that cover the range: once, on the calling
// thread, when ex runs serially; else on up to ex.threads threads.
template <class Body>
void parallelFor(const IndexRange& r, const ExecutionSettings& ex, const Body& body) {
  if (r.end <= r.begin) return;
  if (ex.runsSerially()) {
    body(r.begin, r.end);
    return;
  }
  detail::runInArena(ex, [&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(r.begin, r.end, std::max<std::size_t>(1, r.grain)),
        [&](const tbb::blocked_range<std::size_t>& b) { body(b.begin(), b.end()); });
  });
}

// The same in pieces of at most `grain` items, with progress and cancellation
// at that granularity: after each piece it finishes, the calling thread reports
// the share of items done (at most about 10^4 times per call, so reporting stays
// cheap), and once a report returns false no piece starts any more; the pieces
// other threads are in finish. At the end it reports 1. Returns false if it was
// cancelled before every item was done. report() is only called from the
// calling thread.
template <class Body>
bool parallelFor(const IndexRange& r, const ExecutionSettings& ex, const Body& body,
                 ProgressObserver* progress) {
  if (!progress) {
    parallelFor(r, ex, body);
    return true;
  }
  const std::size_t n = r.end > r.begin ? r.end - r.begin : 0;
  const std::size_t grain = std::max<std::size_t>(1, r.grain);
  const std::size_t reportEvery = std::max<std::size_t>(1, n / 10000);
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<std::size_t> done{0};
  std::atomic<bool> stop{false};
  std::size_t reported = 0; // calling thread only
  auto pieces = [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e && !stop.load(std::memory_order_relaxed); p += grain) {
      const std::size_t q = std::min(e, p + grain);
      body(p, q);
      const std::size_t now = done.fetch_add(q - p) + (q - p);
      if (std::this_thread::get_id() != caller || now - reported < reportEvery) continue;
      reported = now;
      if (!progress->report(double(now) / double(n))) stop.store(true);
    }
  };
  if (ex.runsSerially()) {
    pieces(r.begin, r.end);
  } else {
    detail::runInArena(ex, [&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(r.begin, r.end, grain),
          [&](const tbb::blocked_range<std::size_t>& b) { pieces(b.begin(), b.end()); });
    });
  }
  if (done.load() < n) return false;
  if (!stop.load() && reported < n) progress->report(1.0);
  return true;
}

} // namespace schlieren
