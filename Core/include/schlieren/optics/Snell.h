#pragma once
// Refraction at a sharp interface (lens surfaces, where grad n is undefined):
// vector Snell's law, with total internal reflection as mirror reflection. The
// surfaces' intersections are in Vec3.h.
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

} // namespace schlieren
