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
  double stepSize = 0; // world units (metres), > 0; with a tolerance, the first and largest step
  std::uint32_t maxSteps = 1u << 20;
  bool stopOnReversal = true;
  // Adaptive steps (RK4 only, no BFEC) when > 0: the direction error allowed
  // over a path as long as the medium box's diagonal (rad), controlled per step
  // by the embedded third-order estimate h/6 |k4 - f(y_n+1)|. Steps then grow
  // where the field is calm and shrink at fronts, down to stepSize * 1e-4.
  double tolerance = 0;
  // Throws InvalidInput for a non-positive or non-finite step, zero maxSteps, or
  // a tolerance with a scheme it does not support.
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
struct HasInterfaces<
    M, std::void_t<decltype(std::declval<const M&>().distanceToInterface(Vec3{}, Vec3{}))>>
    : std::true_type {};

struct LaneState {
  OdeState y;
  std::uint32_t steps = 0;
  std::size_t index = 0; // which ray
  double h = 0;          // next step (adaptive), else the fixed step
};

template <RaySystem S> inline Vec3 directionOf(const OdeState& y) {
  if constexpr (S == RaySystem::OpticalVector) return normalize(y.d);
  return y.d;
}

// Traces rays in[0..n) into out[0..n).
// A medium may also mark regions where n is uniform (ambient):
//   double quietDistance(const Vec3& r, const Vec3& dir) const;
// (how far the ray may run straight from r; INFINITY if straight out of the
// medium). The trace then crosses them as straight lines: no steps at all.
template <class M, class = void> struct HasQuietRegions : std::false_type {};
template <class M>
struct HasQuietRegions<
    M, std::void_t<decltype(std::declval<const M&>().quietDistance(Vec3{}, Vec3{}))>>
    : std::true_type {};

// Rays are traced kLanes at a time in lockstep (see Lanes in Integrators.h).
template <RaySystem S, class M>
void traceLanes(const M& medium, const TraceSettings& ts, const Ray* in, TraceResult* out,
                std::size_t n) {
  using L = Lanes<S, M>;
  const Box box = medium.bounds();
  const double nAmb = medium.ambientIndex(), h = ts.stepSize;
  const bool adaptive = ts.tolerance > 0;
  const double hMin = 1e-4 * h, errPerLength = ts.tolerance / length(box.hi - box.lo);
  auto finish = [&](const LaneState& l, RayStatus status) {
    TraceResult& r = out[l.index];
    r.ray.r = l.y.r;
    r.ray.w = directionOf<S>(l.y);
    r.ray.opl = l.y.opl;
    r.status = status;
    r.steps = l.steps;
  };
  // Straight to the entry face through the ambient medium; false if the ray
  // never meets the box (it is then finished as it came).
  auto enter = [&](std::size_t i, LaneState& l) {
    const Ray& ray = in[i];
    out[i] = TraceResult{ray, RayStatus::Exited, 0};
    double t0, t1;
    if (!intersectBox(box, ray.r, ray.w, t0, t1) || t1 <= 0.0) return false;
    l = LaneState{{ray.r, ray.w, ray.opl}, 0, i, h};
    if (t0 > 0.0) {
      l.y.r += t0 * ray.w;
      l.y.opl += nAmb * t0;
    }
    if constexpr (S == RaySystem::OpticalVector) l.y.d = medium.sample(l.y.r).n * ray.w;
    return true;
  };
  // Accepts a step; returns the status that ends the ray, or StepLimit to go on.
  auto accept = [&](LaneState& l, const OdeState& next, bool landed) {
    ++l.steps;
    if (next.r.hasNaN() || next.d.hasNaN() || !std::isfinite(next.opl)) {
      l.y = next;
      return RayStatus::NonFinite;
    }
    const bool reversed = dot(next.d, l.y.d) < 0.0;
    l.y = next;
    if (reversed && ts.stopOnReversal) return RayStatus::Reversed;
    return landed ? RayStatus::Exited : RayStatus::StepLimit;
  };
  // The step would leave the box: land on the exit face instead. A step of the
  // straight-line distance to the face, then up to two corrections of the
  // remaining signed distance (negative steps are fine: the ODE is reversible),
  // so the exit state carries the scheme's own error, not the landing's.
  auto land = [&](LaneState& l, double hs) {
    const Vec3 dir = directionOf<S>(l.y);
    int axis;
    double plane = 0.0, toExit = 0.0;
    if (!exitFace(box, l.y.r, dir, axis, plane, toExit) || toExit > hs) toExit = hs, axis = -1;
    OdeState next;
    L::step(medium, ts.scheme, ts.bfec, &l.y, &toExit, &next, 1);
    for (int c = 0; c < 2 && axis >= 0; ++c) {
      const Vec3 nd = directionOf<S>(next);
      if (std::fabs(nd[axis]) < 1e-3) break; // grazing: a correction would not converge
      double delta = (plane - next.r[axis]) / nd[axis];
      if (!(std::fabs(delta) > 1e-15 * (std::fabs(plane) + h))) break;
      OdeState corrected;
      L::step(medium, ts.scheme, ts.bfec, &next, &delta, &corrected, 1);
      next = corrected;
    }
    return accept(l, next, axis >= 0);
  };

  LaneState lanes[kLanes];
  int active = 0;
  std::size_t nextRay = 0;
  auto refill = [&] {
    while (active < kLanes && nextRay < n) {
      const std::size_t i = nextRay++;
      if (enter(i, lanes[active])) ++active;
    }
  };
  refill();
  while (active > 0) {
    OdeState ys[kLanes], next[kLanes];
    double hs[kLanes];
    int slot[kLanes], count = 0;
    bool done[kLanes] = {};
    for (int a = 0; a < active; ++a) {
      LaneState& l = lanes[a];
      if (l.steps >= ts.maxSteps) {
        finish(l, RayStatus::StepLimit);
        done[a] = true;
        continue;
      }
      const Vec3 dir = directionOf<S>(l.y);
      if constexpr (HasQuietRegions<M>::value) {
        const double q = medium.quietDistance(l.y.r, dir);
        if (q > h) {
          if (std::isinf(q)) { // straight out: land exactly on the exit face
            int axis;
            double plane, t;
            if (exitFace(box, l.y.r, dir, axis, plane, t)) {
              l.y.r += t * dir;
              l.y.opl += nAmb * t;
            }
            finish(l, RayStatus::Exited);
            done[a] = true;
            continue;
          }
          l.y.r += q * dir;
          l.y.opl += nAmb * q;
        }
      }
      double hl = l.h;
      if constexpr (HasInterfaces<M>::value) {
        // Stop just short of the surface, then cross it in a step of 2 eps: every
        // RK4 stage then samples one side only, the side its step lies on.
        const double t = medium.distanceToInterface(l.y.r, dir), eps = 1e-9 * h;
        if (t < hl) hl = t > 2.0 * eps ? t - eps : t + eps;
      }
      if (box.contains(l.y.r + hl * dir)) {
        ys[count] = l.y;
        hs[count] = hl;
        slot[count++] = a;
        continue;
      }
      const RayStatus st = land(l, hl);
      if (st != RayStatus::StepLimit) {
        finish(l, st);
        done[a] = true;
      }
    }
    double err[kLanes];
    L::step(medium, ts.scheme, ts.bfec, ys, hs, next, count, adaptive ? err : nullptr);
    for (int c = 0; c < count; ++c) {
      LaneState& l = lanes[slot[c]];
      if (adaptive) {
        // Local error per unit length against the budget per unit length; the
        // embedded estimate is O(h^4), the budget O(h): scale by the cube root.
        const double allowed = errPerLength * hs[c], e = err[c];
        const double factor = e > 0 ? 0.9 * std::cbrt(allowed / e) : 2.0;
        if (e > allowed && hs[c] > hMin) { // reject: retry shorter (the work still counts)
          l.h = std::max(hMin, hs[c] * std::max(0.2, factor));
          ++l.steps;
          continue;
        }
        if (hs[c] >= l.h) l.h = std::min(h, hs[c] * std::min(2.0, std::max(1.0, factor)));
      }
      const RayStatus st = accept(l, next[c], false);
      if (st != RayStatus::StepLimit) {
        finish(l, st);
        done[slot[c]] = true;
      }
    }
    int kept = 0;
    for (int a = 0; a < active; ++a)
      if (!done[a]) lanes[kept++] = lanes[a];
    active = kept;
    refill();
  }
}

template <class M>
void traceRays(const M& medium, const TraceSettings& ts, const Ray* in, TraceResult* out,
               std::size_t n) {
  if (ts.system == RaySystem::UnitDirection)
    traceLanes<RaySystem::UnitDirection>(medium, ts, in, out, n);
  else
    traceLanes<RaySystem::OpticalVector>(medium, ts, in, out, n);
}

} // namespace detail

// Traces one ray through the medium. The returned ray sits where it left the
// medium's box (or where it stopped); the caller continues it straight.
template <class M> TraceResult traceRay(const M& medium, const TraceSettings& ts, const Ray& ray) {
  TraceResult r;
  detail::traceRays(medium, ts, &ray, &r, 1);
  return r;
}

} // namespace schlieren
