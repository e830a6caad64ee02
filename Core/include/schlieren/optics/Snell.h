#pragma once
// Refraction at a sharp interface (lens surfaces, where grad n is undefined):
// vector Snell's law, with total internal reflection as mirror reflection.
#include "schlieren/support/Vec3.h"

#include <cmath>

namespace schlieren {

// w: unit incident direction; normal: unit surface normal on the incident side
// (dot(normal, w) < 0; it is flipped if not); n1 -> n2. Returns true and the
// refracted unit direction, or false and the reflected direction (TIR).
inline bool refract(const Vec3& w, Vec3 normal, double n1, double n2, Vec3& out) {
  double cosi = -dot(normal, w);
  if (cosi < 0.0) {
    normal = -normal;
    cosi = -cosi;
  }
  const double eta = n1 / n2;
  const double sin2t = eta * eta * (1.0 - cosi * cosi);
  if (sin2t > 1.0) {
    out = w + (2.0 * cosi) * normal;
    return false;
  }
  out = eta * w + (eta * cosi - std::sqrt(1.0 - sin2t)) * normal;
  return true;
}

// Nearest t > tMin where p + t d meets the sphere |x - centre| = radius (d unit);
// false if it does not.
inline bool intersectSphere(const Vec3& centre, double radius, const Vec3& p, const Vec3& d,
                            double& t, double tMin = 0.0) {
  const Vec3 oc = p - centre;
  const double b = dot(oc, d), c = dot(oc, oc) - radius * radius;
  const double disc = b * b - c;
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  // Citardauq form for the near root keeps precision when b^2 >> c.
  const double q = b > 0 ? -(b + s) : -(b - s);
  double ta = q, tb = (q != 0.0) ? c / q : -b;
  if (ta > tb) std::swap(ta, tb);
  if (ta > tMin) {
    t = ta;
    return true;
  }
  if (tb > tMin) {
    t = tb;
    return true;
  }
  return false;
}

} // namespace schlieren
