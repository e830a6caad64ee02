// The source-plane map from the film's own vertex rays (SourceMap.h) against
// one traced ray per pixel centre: within its stated bound h^2 / 2 max|D^2 f|,
// second order in the beam edge h, and with no second trace; against the
// exact rays of a Selfoc slab, cubic at coarse pixels.
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/modes/Schlieren.h"
#include "schlieren/modes/Shadowgraph.h"

#include <gtest/gtest.h>

#include <array>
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

// Selfoc slab n^2 = n0^2 (1 - a^2 r^2) from z = 0 to L: a ray launched along
// z at r0 runs r = r0 cos(Omega z), Omega = a / sqrt(1 - a^2 r0^2) (n cos theta
// = n(r0) along it), so at the exit its slope is -r0 Omega sin(Omega L) and its
// optical path (n0^2 / n(r0)) (L - a^2 r0^2 (L / 2 + sin(2 Omega L) / (4 Omega))).
struct SelfocMap {
  RadialGrinMedium medium;
  double length = 0.17;
  SelfocMap() {
    medium.a = 1.0; // Omega rises by 6 % to the window's corners
    medium.box = {{-0.3, -0.3, 0}, {0.3, 0.3, length}};
  }
  ShadowgraphConfig config(int pixels) const {
    ShadowgraphConfig c;
    c.width = c.height = pixels;
    c.beamSubdivision = 1;
    c.window = {-0.3, -0.3, 0.3, 0.3};
    c.trace.stepSize = 1e-3; // fixed RK4 steps: rays to about 1e-12
    c.sourceMap = true;
    return c;
  }
  // Deflection towards +x, +y and OPD of the ray launched at (x, y).
  std::array<double, 3> exact(double x, double y) const {
    const double a = medium.a, n0 = medium.n0, r2 = x * x + y * y;
    const double root = std::sqrt(1 - a * a * r2), omega = a / root, L = length;
    const double slope = -omega * std::sin(omega * L);
    const double path =
        n0 / root * (L - a * a * r2 * (0.5 * L + std::sin(2 * omega * L) / (4 * omega)));
    return {std::atan(x * slope), std::atan(y * slope), path - n0 * L};
  }
};

// The largest deflection and OPD errors of a render's map, in units of the
// largest exact value over the map.
MapError exactError(const SelfocMap& s, const ShadowgraphImage& img) {
  MapError e, peak;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      const std::size_t k = std::size_t(j) * std::size_t(img.width) + std::size_t(i);
      const auto x =
          s.exact(img.origin[0] + i * img.spacing[0], img.origin[1] + j * img.spacing[1]);
      for (int c = 0; c < 2; ++c) {
        e.deflection = std::max(e.deflection, std::fabs(img.deflection[2 * k + c] - x[c]));
        peak.deflection = std::max(peak.deflection, std::fabs(x[c]));
      }
      e.opd = std::max(e.opd, std::fabs(img.opticalPathDifference[k] - x[2]));
      peak.opd = std::max(peak.opd, std::fabs(x[2]));
    }
  return {e.deflection / peak.deflection, e.opd / peak.opd};
}

} // namespace

// Light is launched 2 pixels around the slab, where the map jumps to that of
// undisturbed light. Linear interpolation over the beams was off there by 0.14
// of the peak deflection at 16^2 pixels (and 0.09 at 32^2: beams across the
// jump), and by 1.4e-3 inside; the cubic map keeps to the slab's side and its
// error falls at about fourth order: 1.1e-4, 5.7e-6, 6.1e-7 at 16^2, 32^2, 64^2.
TEST(SourceMap, CubicAgainstTheExactRaysOfASelfocSlab) {
  const SelfocMap s;
  MapError previous;
  for (int pixels : {16, 32, 64}) {
    const ShadowgraphImage img = renderShadowgraph(s.medium, s.config(pixels));
    const MapError e = exactError(s, img);
    std::cout << "[Selfoc map] " << pixels << "^2: largest deflection error " << e.deflection
              << " of the peak, OPD " << e.opd << "\n";
    if (pixels == 16) {
      EXPECT_LT(e.deflection, 2e-4);
      EXPECT_LT(e.opd, 2e-4);
    } else { // faster than second order's 4 per halving
      EXPECT_LT(e.deflection, previous.deflection / 5);
      EXPECT_LT(e.opd, previous.opd / 5);
    }
    previous = e;
  }
}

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
