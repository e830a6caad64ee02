// The source-plane map from the film's own vertex rays (SourceMap.h) against
// one traced ray per pixel centre: within its stated bound h^2 / 2 max|D^2 f|,
// second order in the beam edge h, and with no second trace.
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/modes/Schlieren.h"
#include "schlieren/modes/Shadowgraph.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <iostream>

using namespace schlieren;

namespace {

// n = 1 + A exp(-|r|^2 / (2 s^2)); counts its lookups.
struct CountedGaussian : GaussianBumpMedium {
  mutable std::atomic<long> lookups{0};
  CountedGaussian() { box = {{-4e-3, -4e-3, -5e-3}, {4e-3, 4e-3, 5e-3}}; }
  MediumSample sample(const Vec3& p) const {
    ++lookups;
    return GaussianBumpMedium::sample(p);
  }
};

ShadowgraphConfig mapConfig(int subdivision, bool traced) {
  ShadowgraphConfig c;
  c.width = c.height = 40;
  c.screenDistance = 0.2;
  c.beamSubdivision = subdivision;
  c.trace.stepSize = 1e-4;
  c.execution = {1, false, 64};
  c.sourceMap = true;
  c.sourceMapTraced = traced;
  return c;
}

// Largest |Hessian| (row-sum bound) of the thin object's OPD Phi and of its
// deflection grad Phi over the window, from the analytic Gaussian.
struct Curvatures {
  double opd = 0, deflection = 0;
};
Curvatures thinObjectCurvatures(const CountedGaussian& m) {
  const double phi0 = m.A * std::sqrt(2 * M_PI) * m.s, s2 = m.s * m.s;
  Curvatures k;
  for (double x = -4e-3; x <= 4e-3; x += 2e-5)
    for (double y = -4e-3; y <= 4e-3; y += 2e-5) {
      const double g = phi0 * std::exp(-(x * x + y * y) / (2 * s2));
      const double pxx = g * (x * x / s2 - 1) / s2, pyy = g * (y * y / s2 - 1) / s2;
      const double pxy = g * x * y / (s2 * s2);
      k.opd = std::max(k.opd, std::max(std::fabs(pxx), std::fabs(pyy)) + std::fabs(pxy));
      // Third derivatives: the Hessian of d Phi / dx (that of d Phi / dy by symmetry).
      const double pxxx = g * x * (3 - x * x / s2) / (s2 * s2);
      const double pxxy = g * y * (1 - x * x / s2) / (s2 * s2);
      const double pxyy = g * x * (1 - y * y / s2) / (s2 * s2);
      const double pyyy = g * y * (3 - y * y / s2) / (s2 * s2);
      k.deflection =
          std::max({k.deflection, std::fabs(pxxx) + std::fabs(pxxy),
                    std::fabs(pxyy) + std::fabs(pxxy), std::fabs(pyyy) + std::fabs(pxyy)});
    }
  return k;
}

struct MapError {
  double deflection = 0, opd = 0;
};
MapError worst(const ShadowgraphImage& a, const ShadowgraphImage& b) {
  MapError e;
  for (std::size_t k = 0; k < a.deflection.size(); ++k)
    e.deflection = std::max(e.deflection, std::fabs(a.deflection[k] - b.deflection[k]));
  for (std::size_t k = 0; k < a.opticalPathDifference.size(); ++k)
    e.opd = std::max(e.opd, std::fabs(a.opticalPathDifference[k] - b.opticalPathDifference[k]));
  return e;
}

} // namespace

TEST(SourceMap, InterpolatedWithinItsBoundAndSecondOrder) {
  const CountedGaussian m;
  const ShadowgraphImage traced = renderShadowgraph(m, mapConfig(1, true));
  const Curvatures k = thinObjectCurvatures(m);
  MapError previous;
  for (int sub : {1, 2, 4}) {
    const ShadowgraphImage img = renderShadowgraph(m, mapConfig(sub, false));
    ASSERT_EQ(img.deflection.size(), traced.deflection.size());
    for (double d : img.deflection)
      ASSERT_TRUE(std::isfinite(d));
    const MapError e = worst(img, traced);
    const double h = img.spacing[0] / sub; // the mesh's edge, about
    std::cout << "[map] subdivision " << sub << ": max deflection error " << e.deflection
              << " rad (bound " << 0.5 * h * h * k.deflection << "), OPD " << e.opd << " m (bound "
              << 0.5 * h * h * k.opd << ")\n";
    EXPECT_LE(e.deflection, 0.5 * h * h * k.deflection);
    EXPECT_LE(e.opd, 0.5 * h * h * k.opd);
    if (sub > 1) {
      EXPECT_LT(e.deflection, previous.deflection / 3);
      EXPECT_LT(e.opd, previous.opd / 3);
    }
    previous = e;
  }
}

TEST(SourceMap, FromTheFilmsOwnRaysWithoutASecondTrace) {
  const CountedGaussian m;
  ShadowgraphConfig c = mapConfig(2, false);
  c.sourceMap = false;
  renderShadowgraph(m, c);
  const long film = m.lookups.exchange(0);
  c.sourceMap = true;
  const ShadowgraphImage img = renderShadowgraph(m, c);
  EXPECT_EQ(m.lookups.exchange(0), film);
  EXPECT_EQ(img.deflection.size(), 2u * 40 * 40);
  c.sourceMapTraced = true;
  renderShadowgraph(m, c);
  EXPECT_GT(m.lookups.load(), film);
}

TEST(SourceMap, SchlierenSharesTheShadowgraphsMapAndASampledSourceTracesIt) {
  const CountedGaussian m;
  ShadowgraphConfig c = mapConfig(2, false);
  c.screenDistance = 0;
  const ShadowgraphImage shadow = renderShadowgraph(m, c);
  SchlierenSetup bench;
  bench.lens.focalLength = 1.0;
  const ShadowgraphImage analytic = renderSchlieren(m, c, bench);
  EXPECT_EQ(analytic.deflection, shadow.deflection);
  EXPECT_EQ(analytic.opticalPathDifference, shadow.opticalPathDifference);
  bench.source.model = SourceModel::Sampled;
  bench.source.samples = 4;
  const ShadowgraphImage sampled = renderSchlieren(m, c, bench);
  c.sourceMapTraced = true;
  const ShadowgraphImage traced = renderShadowgraph(m, c);
  EXPECT_EQ(sampled.deflection, traced.deflection);
  EXPECT_EQ(sampled.opticalPathDifference, traced.opticalPathDifference);
}
