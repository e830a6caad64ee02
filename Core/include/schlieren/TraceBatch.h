#pragma once
// Many rays at once, as structure-of-arrays state: the layout the imager and a
// distributed tracer hand around, and the one that keeps a block of rays in cache.
#include "schlieren/Progress.h"
#include "schlieren/Trace.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>

namespace schlieren {

struct RayBatch {
  std::vector<double> x, y, z;    // position, m
  std::vector<double> wx, wy, wz; // unit direction
  std::vector<double> opl;        // optical path length, m
  std::vector<RayStatus> status;
  std::vector<std::uint32_t> steps;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  void set(std::size_t i, const Ray& r) {
    x[i] = r.r.x, y[i] = r.r.y, z[i] = r.r.z;
    wx[i] = r.w.x, wy[i] = r.w.y, wz[i] = r.w.z;
    opl[i] = r.opl;
  }
  Ray get(std::size_t i) const { return {{x[i], y[i], z[i]}, {wx[i], wy[i], wz[i]}, opl[i]}; }
};

struct ExecutionSettings {
  int threads = 0;            // 0: all cores TBB offers; 1 behaves like serial
  bool serial = false;        // plain loop on the calling thread (debugging)
  std::size_t blockSize = 64; // rays per task
};

struct BatchStats {
  std::uint64_t steps = 0;
  std::size_t exited = 0, stepLimit = 0, nonFinite = 0, reversed = 0;
  bool cancelled = false;
};

// Traces every ray of the batch in place. Throws InvalidInput for bad settings
// or a non-finite or non-unit start direction (message names the ray index).
template <class M>
BatchStats traceBatch(const M& medium, const TraceSettings& ts, RayBatch& rays,
                      const ExecutionSettings& ex = {}, ProgressObserver* progress = nullptr);

void validateRays(const RayBatch& rays);
BatchStats summarize(const RayBatch& rays, bool cancelled);

template <class M>
BatchStats traceBatch(const M& medium, const TraceSettings& ts, RayBatch& rays,
                      const ExecutionSettings& ex, ProgressObserver* progress) {
  ts.validate();
  validateRays(rays);
  const std::size_t n = rays.size();
  const std::size_t block = std::max<std::size_t>(1, ex.blockSize);
  auto traceRange = [&](std::size_t b, std::size_t e) {
    constexpr std::size_t kGather = 64;
    Ray in[kGather];
    TraceResult out[kGather];
    for (std::size_t g = b; g < e; g += kGather) {
      const std::size_t count = std::min(kGather, e - g);
      for (std::size_t i = 0; i < count; ++i)
        in[i] = rays.get(g + i);
      detail::traceRays(medium, ts, in, out, count);
      for (std::size_t i = 0; i < count; ++i) {
        rays.set(g + i, out[i].ray);
        rays.status[g + i] = out[i].status;
        rays.steps[g + i] = out[i].steps;
      }
    }
  };
  // Work proceeds in chunks so progress is reported, and cancellation checked,
  // from the calling thread between them.
  const std::size_t chunks = progress ? std::min<std::size_t>(100, (n + block - 1) / block) : 1;
  const std::size_t chunk = chunks ? (n + chunks - 1) / chunks : n;
  const bool serial = ex.serial || ex.threads == 1;
  tbb::task_arena arena(ex.threads > 0 ? ex.threads : tbb::task_arena::automatic);
  bool cancelled = false;
  for (std::size_t c0 = 0; c0 < n; c0 += chunk) {
    const std::size_t c1 = std::min(n, c0 + chunk);
    if (serial) {
      traceRange(c0, c1);
    } else {
      arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(c0, c1, block),
            [&](const tbb::blocked_range<std::size_t>& r) { traceRange(r.begin(), r.end()); });
      });
    }
    if (progress && !progress->report(double(c1) / double(n))) {
      cancelled = c1 < n;
      // Rays not traced keep their start state and are marked unfinished.
      for (std::size_t i = c1; i < n; ++i) {
        rays.status[i] = RayStatus::StepLimit;
        rays.steps[i] = 0;
      }
      break;
    }
  }
  return summarize(rays, cancelled);
}

} // namespace schlieren
