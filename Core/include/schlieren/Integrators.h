#pragma once
// One step of the ray equation d/ds(n dr/ds) = grad n, in two formulations and
// with three schemes. Everything is templated on the medium: no virtual call.
#include "schlieren/Medium.h"

namespace schlieren {

enum class RaySystem {
  UnitDirection, // dr/ds = w, dw/ds = (grad n - (grad n . w) w)/n, |w| renormalised
  OpticalVector, // classic "Euler" form, l = 0: dr/ds = v/n, dv/ds = grad n
};

enum class StepScheme { RK4, ForwardEuler };

// Integration state. d is w (unit) for UnitDirection and v = n w for
// OpticalVector; opl accumulates the optical path length, integral of n ds.
struct OdeState {
  Vec3 r, d;
  double opl = 0;
};

template <RaySystem S, class M> struct RayOde {
  static OdeState rate(const M& medium, const OdeState& y) {
    const MediumSample m = medium.sample(y.r);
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

template <RaySystem S, StepScheme Sch, class M>
inline OdeState stepOnce(const M& medium, const OdeState& y, double h) {
  using Ode = RayOde<S, M>;
  OdeState out;
  if constexpr (Sch == StepScheme::ForwardEuler) {
    out = axpy(y, h, Ode::rate(medium, y));
  } else {
    const OdeState k1 = Ode::rate(medium, y);
    const OdeState k2 = Ode::rate(medium, axpy(y, 0.5 * h, k1));
    const OdeState k3 = Ode::rate(medium, axpy(y, 0.5 * h, k2));
    const OdeState k4 = Ode::rate(medium, axpy(y, h, k3));
    const double h6 = h / 6.0;
    out.r = y.r + h6 * (k1.r + 2.0 * (k2.r + k3.r) + k4.r);
    out.d = y.d + h6 * (k1.d + 2.0 * (k2.d + k3.d) + k4.d);
    out.opl = y.opl + h6 * (k1.opl + 2.0 * (k2.opl + k3.opl) + k4.opl);
  }
  Ode::finish(out);
  return out;
}

// Back-and-forth error compensation (Dupont & Liu, J. Comput. Phys. 190, 2003):
// forward, backward, compensate the start by half the round-trip error, forward
// again. Raises odd-order schemes by one order; RK4 (even order) is unchanged.
template <RaySystem S, StepScheme Sch, bool Bfec, class M>
inline OdeState step(const M& medium, const OdeState& y, double h) {
  if constexpr (!Bfec) {
    return stepOnce<S, Sch>(medium, y, h);
  } else {
    const OdeState fwd = stepOnce<S, Sch>(medium, y, h);
    const OdeState back = stepOnce<S, Sch>(medium, fwd, -h);
    OdeState start{y.r + 0.5 * (y.r - back.r), y.d + 0.5 * (y.d - back.d),
                   y.opl + 0.5 * (y.opl - back.opl)};
    RayOde<S, M>::finish(start);
    return stepOnce<S, Sch>(medium, start, h);
  }
}

} // namespace schlieren
