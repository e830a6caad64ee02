#pragma once
// The trace loop: straight lines outside the medium's box (exact slab
// intersection), fixed steps inside, one status per ray. traceBatch runs many
// rays over structure-of-arrays state, in parallel with TBB or serially, with
// bitwise identical results for any thread count (each ray is independent and
// nothing is reduced in floating point).
#include "schlieren/Integrators.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace schlieren {

enum class RayStatus : std::uint8_t {
  Exited,    // left the medium's box (or never met it)
  StepLimit, // still inside after maxSteps steps
  NonFinite, // NaN or Inf appeared in the state
  Reversed,  // direction turned by more than 90 degrees in one step
};
const char* toString(RayStatus s);

struct TraceSettings {
  RaySystem system = RaySystem::UnitDirection;
  StepScheme scheme = StepScheme::RK4;
  bool bfec = false;
  double stepSize = 0;           // world units (metres), > 0
  std::uint32_t maxSteps = 1u << 20;
  bool stopOnReversal = true;
  // Throws InvalidInput for a non-positive or non-finite step or zero maxSteps.
  void validate() const;
};

// A ray as the caller sees it: position, unit direction, optical path so far.
struct Ray {
  Vec3 r, w;
  double opl = 0;
};

struct TraceResult {
  Ray ray;
  RayStatus status = RayStatus::Exited;
  std::uint32_t steps = 0; // steps inside the medium
};

namespace detail {

// A medium may declare surfaces where grad n jumps (an analytic lens's rim):
//   double distanceToInterface(const Vec3& r, const Vec3& dir) const;
// (straight-line distance t >= 0 to the nearest one ahead, INFINITY if none).
// Steps are then cut to land on them, which keeps RK4 at its own order instead
// of the first order a step straddling a kink would give.
template <class M, class = void> struct HasInterfaces : std::false_type {};
template <class M>
struct HasInterfaces<M, std::void_t<decltype(std::declval<const M&>().distanceToInterface(
                            Vec3{}, Vec3{}))>> : std::true_type {};

template <RaySystem S, StepScheme Sch, bool Bfec, class M>
TraceResult traceKernel(const M& medium, const TraceSettings& ts, const Ray& in) {
  TraceResult res;
  res.ray = in;
  const Box box = medium.bounds();
  const double nAmb = medium.ambientIndex();
  double t0, t1;
  if (!intersectBox(box, in.r, in.w, t0, t1) || t1 <= 0.0) return res; // never meets the flow
  OdeState y{in.r, in.w, in.opl};
  if (t0 > 0.0) { // straight to the entry face through the ambient medium
    y.r += t0 * in.w;
    y.opl += nAmb * t0;
  }
  if constexpr (S == RaySystem::OpticalVector) y.d = medium.sample(y.r).n * in.w;
  const double h = ts.stepSize;
  std::uint32_t steps = 0;
  RayStatus status = RayStatus::StepLimit;
  for (; steps < ts.maxSteps; ++steps) {
    Vec3 dir = y.d;
    if constexpr (S == RaySystem::OpticalVector) dir = normalize(dir);
    double hs = h;
    if constexpr (HasInterfaces<M>::value) {
      // Stop just short of the surface, then cross it in a step of 2 eps: every
      // RK4 stage then samples one side only, the side its step lies on.
      const double t = medium.distanceToInterface(y.r, dir), eps = 1e-9 * h;
      if (t < h) hs = t > 2.0 * eps ? t - eps : t + eps;
    }
    if (box.contains(y.r + hs * dir)) {
      const OdeState next = step<S, Sch, Bfec>(medium, y, hs);
      if (next.r.hasNaN() || next.d.hasNaN() || !std::isfinite(next.opl)) {
        status = RayStatus::NonFinite;
        ++steps;
        break;
      }
      const bool reversed = dot(next.d, y.d) < 0.0;
      y = next;
      if (reversed && ts.stopOnReversal) {
        status = RayStatus::Reversed;
        ++steps;
        break;
      }
      continue;
    }
    // The step would leave the box: land on the exit face instead. A step of the
    // straight-line distance to the face, then up to two corrections of the
    // remaining signed distance (negative steps are fine: the ODE is reversible),
    // so the exit state carries the scheme's own error, not the landing's.
    int axis;
    double plane = 0.0, toExit = 0.0;
    if (!exitFace(box, y.r, dir, axis, plane, toExit) || toExit > hs) toExit = hs, axis = -1;
    OdeState next = step<S, Sch, Bfec>(medium, y, toExit);
    for (int c = 0; c < 2 && axis >= 0; ++c) {
      Vec3 nd = next.d;
      if constexpr (S == RaySystem::OpticalVector) nd = normalize(nd);
      if (std::fabs(nd[axis]) < 1e-3) break; // grazing: a correction would not converge
      const double delta = (plane - next.r[axis]) / nd[axis];
      if (!(std::fabs(delta) > 1e-15 * (std::fabs(plane) + h))) break;
      next = step<S, Sch, Bfec>(medium, next, delta);
    }
    ++steps;
    if (next.r.hasNaN() || next.d.hasNaN() || !std::isfinite(next.opl)) {
      status = RayStatus::NonFinite;
      break;
    }
    const bool reversed = dot(next.d, y.d) < 0.0;
    y = next;
    if (reversed && ts.stopOnReversal) {
      status = RayStatus::Reversed;
      break;
    }
    if (axis >= 0) {
      status = RayStatus::Exited;
      break;
    }
  }
  res.ray.r = y.r;
  res.ray.w = S == RaySystem::OpticalVector ? normalize(y.d) : y.d;
  res.ray.opl = y.opl;
  res.status = status;
  res.steps = steps;
  return res;
}

template <RaySystem S, StepScheme Sch, class M>
TraceResult traceDispatchBfec(const M& m, const TraceSettings& ts, const Ray& r) {
  return ts.bfec ? traceKernel<S, Sch, true>(m, ts, r) : traceKernel<S, Sch, false>(m, ts, r);
}
template <RaySystem S, class M>
TraceResult traceDispatchScheme(const M& m, const TraceSettings& ts, const Ray& r) {
  return ts.scheme == StepScheme::RK4 ? traceDispatchBfec<S, StepScheme::RK4>(m, ts, r)
                                      : traceDispatchBfec<S, StepScheme::ForwardEuler>(m, ts, r);
}

} // namespace detail

// Traces one ray through the medium. The returned ray sits where it left the
// medium's box (or where it stopped); the caller continues it straight.
template <class M> TraceResult traceRay(const M& medium, const TraceSettings& ts, const Ray& ray) {
  return ts.system == RaySystem::UnitDirection
             ? detail::traceDispatchScheme<RaySystem::UnitDirection>(medium, ts, ray)
             : detail::traceDispatchScheme<RaySystem::OpticalVector>(medium, ts, ray);
}

} // namespace schlieren
