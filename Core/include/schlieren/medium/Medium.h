#pragma once
// What every medium offers the tracer. Media are plain classes used through
// templates (no virtual call per sample):
//   MediumSample sample(const Vec3& worldPoint) const;  // n and grad n (1/m)
//   Box bounds() const;              // where n may differ from ambientIndex()
//   double ambientIndex() const;     // uniform index outside bounds()
// and optionally, for the tracer's lanes of one RK4 stage at once:
//   void sampleMany(const PointBatch& p, int count, SampleBatch& s) const;
// (points [0, count), count <= kBatch; each result exactly what that point
// gives whatever the other points are).
#include "schlieren/support/Vec3.h"

namespace schlieren {

struct MediumSample {
  double n = 1.0;
  Vec3 grad; // grad n in world space, 1/m
};

// Points and samples of one batch, as structure of arrays: the layout that
// lets both the medium and the integrator lay the arithmetic across rays.
inline constexpr int kBatch = 16;
struct PointBatch {
  alignas(64) double x[kBatch], y[kBatch], z[kBatch];
};
struct SampleBatch {
  alignas(64) double n[kBatch], gx[kBatch], gy[kBatch], gz[kBatch];
};

} // namespace schlieren
