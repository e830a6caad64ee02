#pragma once
// Graded-index media with closed-form ray paths (docs/numerics.md section 1), for
// verifying the tracer independently of any grid. Each is valid inside its box.
#include "schlieren/medium/Medium.h"

#include <cmath>

namespace schlieren {

// exp(-d2 / (2 s^2)), d2 the squared distance from the centre: the profile of
// every Gaussian bump the tests and benchmarks use, in n or in density.
inline double gaussianProfile(double d2, double s) {
  return std::exp(-d2 / (2 * s * s));
}

// n = 1 + A exp(-|r - c|^2 / (2 s^2)): a thin Gaussian lens. Along any axis
// through c its optical path difference is Phi0 exp(-rho^2 / (2 s^2)),
// Phi0 = A s sqrt(2 pi), where the box's faces lie 4 s or more from c.
struct GaussianBumpMedium {
  double A = 1e-3, s = 1e-3;
  Vec3 c;
  Box box;
  MediumSample sample(const Vec3& p) const {
    const Vec3 d = p - c;
    const double e = A * gaussianProfile(dot(d, d), s);
    return {1.0 + e, d * (-e / (s * s))};
  }
  Box bounds() const { return box; }
  double ambientIndex() const { return 1.0; }
};

// n = n0 + g . r : catenary paths.
struct LinearGradientMedium {
  double n0 = 1.0;
  Vec3 g;
  Box box{{-10, -10, -10}, {10, 10, 10}};
  MediumSample sample(const Vec3& p) const { return {n0 + dot(g, p), g}; }
  Box bounds() const { return box; }
  double ambientIndex() const { return n0; }
};

// Selfoc: n^2 = n0^2 (1 - a^2 (x^2 + y^2)), axis z: sinusoidal and helical paths.
struct RadialGrinMedium {
  double n0 = 1.5, a = 2.0;
  Box box{{-0.45, -0.45, -1}, {0.45, 0.45, 20}};
  MediumSample sample(const Vec3& p) const {
    const double n = n0 * std::sqrt(1.0 - a * a * (p.x * p.x + p.y * p.y));
    const double s = -n0 * n0 * a * a / n; // grad n = grad(n^2) / (2n)
    return {n, {s * p.x, s * p.y, 0.0}};
  }
  Box bounds() const { return box; }
  double ambientIndex() const { return n0; }
};

// n = n0 sech(alpha y): every ray from the origin refocuses at x = pi/alpha.
struct SechSlabMedium {
  double n0 = 1.5, alpha = 3.0;
  Box box{{-1, -1, -1}, {5, 1, 1}};
  MediumSample sample(const Vec3& p) const {
    const double n = n0 / std::cosh(alpha * p.y);
    return {n, {0.0, -alpha * n * std::tanh(alpha * p.y), 0.0}};
  }
  Box bounds() const { return box; }
  double ambientIndex() const { return n0; }
};

// Smoothed step across the plane normal . r = offset:
// n = n1 + (n2 - n1) / (1 + exp(-k (normal . r - offset))); normal is unit.
struct SigmoidStepMedium {
  double n1 = 1.5, n2 = 1.0, k = 5000.0, offset = 0.4;
  Vec3 normal{1, 0, 0};
  Box box{{0, -1, -1}, {1, 1, 1}};
  MediumSample sample(const Vec3& p) const {
    const double x = k * (dot(normal, p) - offset);
    // sigma and sigma' written to stay finite for |x| large.
    const double e = std::exp(-std::fabs(x));
    const double sig = x >= 0 ? 1.0 / (1.0 + e) : e / (1.0 + e);
    const double dsig = e / ((1.0 + e) * (1.0 + e));
    return {n1 + (n2 - n1) * sig, normal * ((n2 - n1) * k * dsig)};
  }
  Box bounds() const { return box; }
  double ambientIndex() const { return n1; }
};

// Spherically symmetric lens media, n = 1 outside radius R; grad n jumps at the
// rim, which they declare so the tracer lands on it.
inline double distanceToSphere(double R, const Vec3& r, const Vec3& dir) {
  double t;
  return intersectSphere({0, 0, 0}, R, r, dir, t, 0.0) ? t : INFINITY;
}

struct LuneburgMedium { // n = sqrt(2 - (r/R)^2): parallel rays focus on the far rim
  double R = 1.0;
  MediumSample sample(const Vec3& p) const {
    const double r2 = dot(p, p) / (R * R);
    if (r2 >= 1.0) return {1.0, {}};
    const double n = std::sqrt(2.0 - r2);
    return {n, p * (-1.0 / (R * R * n))};
  }
  Box bounds() const { return {{-R, -R, -R}, {R, R, R}}; }
  double ambientIndex() const { return 1.0; }
  double distanceToInterface(const Vec3& r, const Vec3& dir) const {
    return distanceToSphere(R, r, dir);
  }
};

struct MaxwellFishEyeMedium { // n = n0 / (1 + (r/R)^2): circles, perfect imaging
  double n0 = 2.0, R = 1.0;
  Box box{{-5, -5, -5}, {5, 5, 5}};
  MediumSample sample(const Vec3& p) const {
    const double q = 1.0 + dot(p, p) / (R * R);
    const double n = n0 / q;
    return {n, p * (-2.0 * n0 / (R * R * q * q))};
  }
  Box bounds() const { return box; }
  // The fish-eye fills all space: rays are traced inside its box only, so this
  // is nominal.
  double ambientIndex() const { return n0; }
};

struct EatonMedium { // n = sqrt(2R/r - 1): retro-reflection
  double R = 1.0;
  MediumSample sample(const Vec3& p) const {
    const double r = length(p);
    if (r >= R) return {1.0, {}};
    const double n = std::sqrt(2.0 * R / r - 1.0);
    return {n, p * (-R / (r * r * r * n))}; // grad(n^2)/(2n), grad(2R/r) = -2R r/r^3
  }
  Box bounds() const { return {{-R, -R, -R}, {R, R, R}}; }
  double ambientIndex() const { return 1.0; }
  double distanceToInterface(const Vec3& r, const Vec3& dir) const {
    return distanceToSphere(R, r, dir);
  }
};

} // namespace schlieren
