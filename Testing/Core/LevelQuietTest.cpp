// Quiet cells of nested levels (LevelMedium's quietDistance, Trace.h's
// HasQuietRegions): rays cross level-0 cells where every level is ambient as
// straight lines, take far fewer steps, and make the film the steps through
// them make; cells that are not ambient, by however little, are stepped.
#include "schlieren/medium/LevelMedium.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/rays/TraceBatch.h"
#include "schlieren/scene/Scene.h"

#include "LevelFields.h"
#include "RayGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

using namespace schlieren;
using schlieren::testing::levelsOf;

namespace {

constexpr double kAmbient = 1.0003;
constexpr int kCoarse = 48;

// A bump 0.03 m wide in the middle of a 1 m cube, on level 1 over coarse
// cells 16 .. 31; ambient to 1e-10 past about 0.16 m from it, plus `floor`
// everywhere in the octant x, y, z > 0.5 m past 0.3 m from it.
LevelHierarchy bumpLevels(double floor = 0) {
  const auto n = [floor](double x, double y, double z) {
    const double r2 = (x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5) + (z - 0.5) * (z - 0.5);
    const double far = x > 0.5 && y > 0.5 && z > 0.5 && r2 > 0.09 ? floor : 0.0;
    return kAmbient + 1e-4 * std::exp(-r2 / (2 * 0.03 * 0.03)) + far;
  };
  return levelsOf(n, 1.0, kCoarse, {{{{32, 32, 32}, {32, 32, 32}}}});
}

TraceSettings standard() {
  TraceSettings ts;
  ts.tolerance = 1e-7;
  ts.stepSize = ts.longestStep = 1.0 / (2 * kCoarse);
  return ts;
}

RayBatch fan() {
  return schlierentest::raysAlongZ(24, [](int i, int j) {
    return Vec3{(i + 0.37) / 24, (j + 0.61) / 24, -0.5};
  });
}

double stepsPerRay(const LevelMedium& m) {
  RayBatch rays = fan();
  const BatchStats st = traceBatch(m, standard(), rays);
  EXPECT_EQ(st.exited, rays.size());
  return double(st.steps) / double(rays.size());
}

ShadowgraphImage film(const LevelMedium& m) {
  Scene scene;
  scene.mode = ImagingMode::Shadowgraph;
  scene.screenDistance = 0.5;
  scene.imageResolution = {64, 64};
  const ResolvedScene plan = resolveScene(scene, 1.0 / (2 * kCoarse), {0, 0, 0}, m.bounds());
  return renderShadowgraph(m, plan.config);
}

TEST(LevelQuiet, AmbientCellsAreQuietAndTheFeatureIsNot) {
  const LevelMedium m(bumpLevels(), kAmbient);
  EXPECT_GT(m.quietFraction(), 0.5);
  const Vec3 z{0, 0, 1};
  // Far from the bump: straight out of the box.
  EXPECT_TRUE(std::isinf(m.quietDistance({0.05, 0.05, 0.01}, z)));
  // Towards it: a run that ends before it.
  const double q = m.quietDistance({0.5, 0.5, 0.01}, z);
  EXPECT_GT(q, 0.05);
  EXPECT_LT(q, 0.5 - 0.16);
  EXPECT_EQ(m.quietDistance({0.5, 0.5, 0.5}, z), 0.0);
}

TEST(LevelQuiet, RaysCrossQuietCellsStraightAndMakeTheSameFilm) {
  const LevelMedium skip(bumpLevels(), kAmbient);
  LevelMedium step(bumpLevels(), kAmbient);
  step.setQuietSkippingForTesting(false);
  const double a = stepsPerRay(skip), b = stepsPerRay(step);
  EXPECT_LT(a, 0.5 * b) << a << " steps per ray against " << b;
  const ShadowgraphImage fa = film(skip), fb = film(step);
  ASSERT_EQ(fa.irradiance.size(), fb.irradiance.size());
  double diff = 0, contrast = 0;
  for (std::size_t k = 0; k < fa.irradiance.size(); ++k) {
    diff = std::max(diff, std::fabs(fa.irradiance[k] - fb.irradiance[k]));
    contrast = std::max(contrast, std::fabs(fb.irradiance[k] - 1));
  }
  std::cout << "[quiet] " << skip.quietFraction() << " of the cells quiet; steps per ray " << a
            << " against " << b << "; largest film difference " << diff << ", contrast " << contrast
            << "\n";
  EXPECT_GT(contrast, 1e-3); // the bump shows
  EXPECT_LE(diff, 1e-6 * contrast) << diff << " against a contrast of " << contrast;
}

TEST(LevelQuiet, ATinyPerturbationIsNotSkipped) {
  const LevelMedium calm(bumpLevels(), kAmbient), perturbed(bumpLevels(1e-9), kAmbient);
  const Vec3 z{0, 0, 1};
  // In the perturbed octant, and a run towards it ends at it.
  EXPECT_TRUE(std::isinf(calm.quietDistance({0.95, 0.95, 0.95}, z)));
  EXPECT_EQ(perturbed.quietDistance({0.95, 0.95, 0.95}, z), 0.0);
  EXPECT_TRUE(std::isinf(calm.quietDistance({0.95, 0.95, 0.05}, z)));
  EXPECT_LT(perturbed.quietDistance({0.95, 0.95, 0.05}, z), 0.5);
  EXPECT_LT(perturbed.quietFraction(), calm.quietFraction() - 0.05);
}

} // namespace
