// The Custom numerics (Scene::custom): at their defaults they resolve to the
// Standard preset's trace, LongestStep reaches the trace in cells, and a
// LongestStep out of range is refused by name.
#include "schlieren/scene/Scene.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace schlieren;
using schlieren::testing::expectThrowsWith;

namespace {

constexpr double kCell = 0.01; // m

TraceSettings resolvedTrace(const Scene& scene) {
  const Box box{{0, 0, 0}, {1, 1, 1}};
  return resolveScene(scene, kCell, {0.5, 0.5, 0.5}, box).config.trace;
}

} // namespace

TEST(CustomNumerics, StartFromTheStandardPresetsTrace) {
  Scene standard;
  Scene custom;
  custom.accuracy = Accuracy::Custom;
  const TraceSettings s = resolvedTrace(standard), c = resolvedTrace(custom);
  EXPECT_EQ(s.stepSize, c.stepSize);
  EXPECT_EQ(s.tolerance, c.tolerance);
  EXPECT_EQ(s.longestStep, c.longestStep);
  EXPECT_EQ(s.longestStep, kAccuracyPresets[int(Accuracy::Standard)].longestCells * kCell);
}

TEST(CustomNumerics, LongestStepIsInCells) {
  Scene scene;
  scene.accuracy = Accuracy::Custom;
  scene.custom.stepSize = 0.5;
  for (double cells : {0.0, 0.5, 3.0, 8.0}) {
    scene.custom.longestStep = cells;
    EXPECT_NO_THROW(validateScene(scene)) << cells;
    EXPECT_EQ(resolvedTrace(scene).longestStep, cells * kCell) << cells;
  }
}

TEST(CustomNumerics, RefusesALongestStepOutOfRange) {
  Scene scene;
  scene.accuracy = Accuracy::Custom;
  scene.custom.stepSize = 2;
  for (double bad : {-1.0, 1.0, 8.5, double(INFINITY), double(NAN)}) {
    scene.custom.longestStep = bad;
    expectThrowsWith([&] { validateScene(scene); },
                     {"LongestStep", "StepSize .. 8 cells", "StepSize is 2", "got "});
  }
  // The presets ignore it.
  scene.accuracy = Accuracy::Standard;
  EXPECT_NO_THROW(validateScene(scene));
}
