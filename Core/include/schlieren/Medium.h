#pragma once
// What every medium offers the tracer. Media are plain classes used through
// templates (no virtual call per sample):
//   MediumSample sample(const Vec3& worldPoint) const;  // n and grad n (1/m)
//   Box bounds() const;              // where n may differ from ambientIndex()
//   double ambientIndex() const;     // uniform index outside bounds()
#include "schlieren/Vec3.h"

namespace schlieren {

struct MediumSample {
  double n = 1.0;
  Vec3 grad; // grad n in world space, 1/m
};

} // namespace schlieren
