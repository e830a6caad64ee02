#pragma once
// Phase objects with closed-form deflection and optical path, for the tests
// of the knife edge, the graded filter, the colour wheel and the interferometer.
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/medium/Medium.h"
#include "schlieren/rays/Trace.h"
#include "schlieren/support/Constants.h"

#include <cmath>

namespace schlieren::testing {

// A weak spherical calibration lens: a slab |z| < d/2 with n = n0 - k r^2 / 2,
// deflecting by eps = -g (x, y), g ~ k d / n0.
struct CalibrationSlab {
  double n0 = 1.0, k = 10.0, d = 0.01;
  Box box{{-0.01, -0.01, -0.005}, {0.01, 0.01, 0.005}};
  MediumSample sample(const Vec3& p) const {
    return {n0 - 0.5 * k * (p.x * p.x + p.y * p.y), {-k * p.x, -k * p.y, 0.0}};
  }
  Box bounds() const { return box; }
  double ambientIndex() const { return n0; }
  // g from one traced paraxial ray.
  double gain() const {
    TraceSettings ts;
    ts.stepSize = 1e-5;
    const double r0 = 1e-5;
    const TraceResult r = traceRay(*this, ts, Ray{{r0, 0, box.lo.z}, {0, 0, 1}, 0});
    return -r.ray.w.x / r.ray.w.z / r0;
  }
};

// n = 1 + A exp(-|p|^2 / (2 s^2)) in a box of +-half: along z its optical path
// difference is A s sqrt(2 pi) exp(-(x^2 + y^2) / (2 s^2)) (the box's faces at
// 4 s or more cut off below 1e-4 of it).
struct GaussianBall : GaussianBumpMedium {
  GaussianBall() {
    A = 1e-4;
    s = 2e-3;
    box = {{-1e-2, -1e-2, -1e-2}, {1e-2, 1e-2, 1e-2}};
  }
  double opd(double x, double y) const {
    return A * s * std::sqrt(2 * kPi) * gaussianProfile(x * x + y * y, s);
  }
};

} // namespace schlieren::testing
