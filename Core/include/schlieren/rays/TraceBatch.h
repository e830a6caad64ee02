#pragma once
// Many rays at once, as structure-of-arrays state: the layout the imager and a
// distributed tracer hand around, and the one that keeps a block of rays in cache.
#include "schlieren/rays/Trace.h"
#include "schlieren/support/Parallel.h"
#include "schlieren/support/Progress.h"

#include <algorithm>
#include <type_traits>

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

struct BatchStats {
  std::uint64_t steps = 0;
  std::size_t exited = 0, stepLimit = 0, nonFinite = 0, reversed = 0, blocked = 0;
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
  // Progress and cancellation act per block of rays, whatever the batch's shape.
  // Rays a cancel leaves untraced keep their start state and are marked unfinished.
  std::fill(rays.status.begin(), rays.status.end(), RayStatus::StepLimit);
  std::fill(rays.steps.begin(), rays.steps.end(), 0u);
  const bool finished =
      parallelFor({0, n, std::max<std::size_t>(1, ex.blockSize)}, ex, traceRange, progress);
  return summarize(rays, !finished);
}

} // namespace schlieren
