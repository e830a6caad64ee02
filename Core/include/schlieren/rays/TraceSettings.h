#pragma once
// How rays are traced: the ray equation's form, the scheme and the steps.
#include <cstdint>

namespace schlieren {

enum class RaySystem {
  UnitDirection, // dr/ds = w, dw/ds = (grad n - (grad n . w) w)/n, |w| renormalised
  OpticalVector, // classic "Euler" form, l = 0: dr/ds = v/n, dv/ds = grad n
};

enum class StepScheme { RK4, ForwardEuler };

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
  // With a tolerance, in a medium that bounds its steps by the features of
  // each brick (SplineMedium::boundedStep), the largest step (m) where those
  // bounds allow it; stepSize stays the first step and the one every bound
  // allows. 0: stepSize caps every step.
  double longestStep = 0;
  // Throws InvalidInput for a non-positive or non-finite step, zero maxSteps, a
  // longest step that is neither 0 nor finite and at least stepSize, or a
  // tolerance with a scheme it does not support.
  void validate() const;
};

} // namespace schlieren
