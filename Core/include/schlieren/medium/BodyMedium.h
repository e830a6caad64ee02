#pragma once
// A spline medium with solid bodies in it: n and grad n as the spline gives
// them, and rays stopped where a body is (the tracer asks blocks(p) after
// each step, Trace.h). Quiet runs end before the first brick that holds a
// body, so no ray is carried straight through one.
#include "schlieren/medium/SolidBodies.h"
#include "schlieren/medium/SplineMedium.h"

#include <algorithm>
#include <memory>

namespace schlieren {

class BodyMedium {
public:
  BodyMedium(std::unique_ptr<SplineMedium<float>> spline, SolidMask bodies)
      : spline_(std::move(spline)), bodies_(std::move(bodies)) {}

  MediumSample sample(const Vec3& p) const { return spline_->sample(p); }
  void sampleMany(const PointBatch& p, int count, SampleBatch& s) const {
    spline_->sampleMany(p, count, s);
  }
  Box bounds() const { return spline_->bounds(); }
  double ambientIndex() const { return spline_->ambientIndex(); }
  Vec3 knotSpacing() const { return spline_->knotSpacing(); }
  double boundsKnot() const { return spline_->boundsKnot(); }
  double deflectionBound(int axis) const { return spline_->deflectionBound(axis); }
  DeflectionColumns deflectionColumns(int axis) const { return spline_->deflectionColumns(axis); }
  double quietDistance(const Vec3& p, const Vec3& dir) const {
    const double q = spline_->quietDistance(p, dir);
    return q > 0 ? std::min(q, bodies_.clearDistance(p, dir)) : q;
  }
  bool blocks(const Vec3& p) const { return bodies_.blocks(p); }

  const SplineMedium<float>& spline() const { return *spline_; }

private:
  std::unique_ptr<SplineMedium<float>> spline_;
  SolidMask bodies_;
};

} // namespace schlieren
