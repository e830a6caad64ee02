#pragma once
// Steps of the ray equation d/ds(n dr/ds) = grad n: two formulations, two
// schemes, optional BFEC. Templated on the medium: no virtual call per step.
#include "schlieren/medium/Medium.h"
#include "schlieren/rays/TraceSettings.h"

#include <type_traits>
#include <utility>

namespace schlieren {

// Integration state. d is w (unit) for UnitDirection and v = n w for
// OpticalVector; opl accumulates the optical path length, integral of n ds.
struct OdeState {
  Vec3 r, d;
  double opl = 0;
};

template <RaySystem S, class M> struct RayOde {
  static OdeState rate(const M& medium, const OdeState& y) {
    return rateFrom(medium.sample(y.r), y);
  }
  static OdeState rateFrom(const MediumSample& m, const OdeState& y) {
    if constexpr (S == RaySystem::UnitDirection) {
      const double inv = 1.0 / m.n;
      return {y.d, (m.grad - dot(m.grad, y.d) * y.d) * inv, m.n};
    } else {
      return {y.d * (1.0 / m.n), m.grad, m.n};
    }
  }
  // The unit form keeps |w| = 1 exactly; the optical-vector form has no such
  // projection, which is what lets it reverse at sharp interfaces.
  static void finish(OdeState& y) {
    if constexpr (S == RaySystem::UnitDirection) y.d = normalize(y.d);
  }
};

inline OdeState axpy(const OdeState& y, double h, const OdeState& k) {
  return {y.r + h * k.r, y.d + h * k.d, y.opl + h * k.opl};
}

// Rays are traced a few at a time in lockstep ("lanes"): each RK4 stage samples
// the medium for every lane before the next stage starts, so the independent
// lookups overlap in the CPU instead of waiting on one ray's dependency chain.
// Every lane runs the same instructions on its own data, so a ray's result does
// not depend on which rays share its group. 16 lanes: with a batched medium
// (LaneBatch.h) four groups of four rays per stage keep the lookups' latency
// hidden (8 lanes measured 15 % slower, 32 slightly slower).
inline constexpr int kLanes = kBatch;

// A medium that samples a whole batch at once (Medium.h's sampleMany).
template <class M, class = void> struct HasSampleMany : std::false_type {};
template <class M>
struct HasSampleMany<M, std::void_t<decltype(std::declval<const M&>().sampleMany(
                            std::declval<const PointBatch&>(), 0, std::declval<SampleBatch&>()))>>
    : std::true_type {};

// The medium's samples at each lane's start point (taken where `have` is
// false, else reused) and, with an error estimate, at its end point: an
// accepted step's last sample is the next step's first, and a rejected step's
// first is its retry's. A sample is a function of the point alone, so reuse
// changes no bit of the result; it saves one lookup in five per adaptive step.
struct LaneSamples {
  MediumSample start[kLanes], end[kLanes];
  bool have[kLanes] = {};
};

} // namespace schlieren

#include "schlieren/rays/LaneBatch.h"

namespace schlieren {

template <RaySystem S, class M> struct Lanes {
  using Ode = RayOde<S, M>;

  // err (RK4 only, optional): per lane the embedded third-order estimate
  // h/6 |k4 - f(y_n+1)| of the direction's local error.
  // cache (optional): the lanes' samples, see LaneSamples.
  static void stepOnce(const M& m, StepScheme sch, const OdeState* y, const double* h,
                       OdeState* out, int count, double* err = nullptr,
                       LaneSamples* cache = nullptr) {
    if constexpr (HasSampleMany<M>::value) {
      BatchLanes<S, M>::stepOnce(m, sch, y, h, out, count, err, cache);
      return;
    }
    OdeState k1[kLanes];
    for (int k = 0; k < count; ++k) {
      if (!cache) {
        k1[k] = Ode::rate(m, y[k]);
        continue;
      }
      if (!cache->have[k]) cache->start[k] = m.sample(y[k].r), cache->have[k] = true;
      k1[k] = Ode::rateFrom(cache->start[k], y[k]);
    }
    if (sch == StepScheme::ForwardEuler) {
      for (int k = 0; k < count; ++k)
        out[k] = axpy(y[k], h[k], k1[k]);
    } else {
      OdeState k2[kLanes], k3[kLanes], k4[kLanes];
      for (int k = 0; k < count; ++k)
        k2[k] = Ode::rate(m, axpy(y[k], 0.5 * h[k], k1[k]));
      for (int k = 0; k < count; ++k)
        k3[k] = Ode::rate(m, axpy(y[k], 0.5 * h[k], k2[k]));
      for (int k = 0; k < count; ++k)
        k4[k] = Ode::rate(m, axpy(y[k], h[k], k3[k]));
      for (int k = 0; k < count; ++k) {
        const double h6 = h[k] / 6.0;
        out[k].r = y[k].r + h6 * (k1[k].r + 2.0 * (k2[k].r + k3[k].r) + k4[k].r);
        out[k].d = y[k].d + h6 * (k1[k].d + 2.0 * (k2[k].d + k3[k].d) + k4[k].d);
        out[k].opl = y[k].opl + h6 * (k1[k].opl + 2.0 * (k2[k].opl + k3[k].opl) + k4[k].opl);
      }
      if (err)
        for (int k = 0; k < count; ++k) {
          const MediumSample last = m.sample(out[k].r);
          if (cache) cache->end[k] = last;
          const OdeState k5 = Ode::rateFrom(last, out[k]);
          err[k] = std::fabs(h[k]) / 6.0 * length(k4[k].d - k5.d);
        }
    }
    for (int k = 0; k < count; ++k)
      Ode::finish(out[k]);
  }

  // One step per lane, with back-and-forth error compensation (Dupont & Liu,
  // J. Comput. Phys. 190, 2003) if asked: forward, backward, compensate the start
  // by half the round-trip error, forward again. It raises odd-order schemes by
  // one order; RK4 (even order) is unchanged.
  static void step(const M& m, StepScheme sch, bool bfec, const OdeState* y, const double* h,
                   OdeState* out, int count, double* err = nullptr, LaneSamples* cache = nullptr) {
    if (!bfec) return stepOnce(m, sch, y, h, out, count, err, cache);
    OdeState fwd[kLanes], back[kLanes], start[kLanes];
    double neg[kLanes] = {};
    for (int k = 0; k < count; ++k)
      neg[k] = -h[k];
    stepOnce(m, sch, y, h, fwd, count);
    stepOnce(m, sch, fwd, neg, back, count);
    for (int k = 0; k < count; ++k) {
      start[k] = {y[k].r + 0.5 * (y[k].r - back[k].r), y[k].d + 0.5 * (y[k].d - back[k].d),
                  y[k].opl + 0.5 * (y[k].opl - back[k].opl)};
      Ode::finish(start[k]);
    }
    stepOnce(m, sch, start, h, out, count);
  }
};

} // namespace schlieren
