#pragma once
// How rays are traced: the ray equation's form, the scheme and the steps.
#include "schlieren/support/Vec3.h"

#include <cmath>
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
  // Cells thinner along some axes: each axis's spacing in units of the one
  // stepSize and longestStep are counted in (positive, finite). A ray along
  // unit d then steps stepScale(d) times as far: as many cells of the axis it
  // crosses fastest. Zeros (the default): the same steps along every direction.
  Vec3 cellScale{0, 0, 0};
  bool anisotropic() const { return cellScale.x != 0 || cellScale.y != 0 || cellScale.z != 0; }
  // 1 / max_a(|d_a| / cellScale_a); exactly 1 without cellScale.
  double stepScale(const Vec3& d) const {
    if (!anisotropic()) return 1.0;
    const double rate =
        std::fmax(std::fabs(d.x) / cellScale.x,
                  std::fmax(std::fabs(d.y) / cellScale.y, std::fabs(d.z) / cellScale.z));
    return 1.0 / rate;
  }
  // Throws InvalidInput for a non-positive or non-finite step, zero maxSteps, a
  // longest step that is neither 0 nor finite and at least stepSize, or a
  // tolerance with a scheme it does not support, or a cellScale that is
  // neither zeros nor positive and finite.
  void validate() const;
};

} // namespace schlieren
