// Steps through nested levels (Trace.h's HasLevelKnots, LevelMedium's
// stepLevel): a coarse level's spacing where only it shapes n, the finest
// level's in and near its data; the rays land where steps on the finest
// knots everywhere land them.
#include "schlieren/medium/LevelMedium.h"
#include "schlieren/rays/TraceBatch.h"

#include "LevelFields.h"
#include "RayGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace schlieren;
using schlieren::testing::levelsOf;

namespace {

constexpr double kAmbient = 1.0003;

// 16 coarse cells over 1 m; level 1 over coarse cells 2 .. 7 (fine 4 .. 15),
// a narrow bump there and a wide one over the whole cube, so that the coarse
// region bends the rays too; n is ambient at the faces (a jump there would
// be crossed by the landing step, whose error grows with its length).
LevelMedium twoLevels() {
  const auto n = [](double x, double y, double z) {
    const double a = (x - 0.3) * (x - 0.3) + (y - 0.3) * (y - 0.3) + (z - 0.3) * (z - 0.3);
    const double b = (x - 0.6) * (x - 0.6) + (y - 0.55) * (y - 0.55) + (z - 0.5) * (z - 0.5);
    return kAmbient + 1e-3 * std::exp(-a / (2 * 0.05 * 0.05)) +
           4e-4 * std::exp(-b / (2 * 0.1 * 0.1));
  };
  LevelMedium m(levelsOf(n, 1.0, 16, {{{{4, 4, 4}, {12, 12, 12}}}}), kAmbient);
  m.setQuietSkippingForTesting(false); // steps only: the counts are the levels' (LevelQuietTest)
  return m;
}

TEST(LevelSteps, TheLevelFollowsTheFinestDataWithinReach) {
  const LevelMedium m = twoLevels();
  const Vec3 z{0, 0, 1};
  // Level 1's weight is > 0 from fine cell 3.5 to 16.5 (0.11 .. 0.52 m), in
  // level-0 cells 1 .. 8 (0.0625 .. 0.5625 m).
  EXPECT_EQ(m.stepLevel({0.3, 0.3, 0.3}, z, 0.0625), 1);
  EXPECT_EQ(m.stepLevel({0.8, 0.8, 0.05}, z, 0.0625), 0);
  EXPECT_EQ(m.stepLevel({0.3, 0.3, 0.75}, z, 0.0625), 0); // past the data
  EXPECT_EQ(m.stepLevel({0.3, 0.3, 0.05}, z, 0.01), 0);   // the data just out of reach
  EXPECT_EQ(m.stepLevel({0.3, 0.3, 0.05}, z, 0.1), 1);    // within reach
  EXPECT_EQ(m.stepLevel({0.3, 0.3, 0.75}, -1.0 * z, 0.3), 1);
  LevelMedium finest = twoLevels();
  finest.setFinestStepsForTesting(true);
  EXPECT_EQ(finest.stepLevel({0.8, 0.8, 0.05}, z, 0.0625), 1);
}

// Standard's trace: adaptive RK4 at 1e-7 rad, steps of at most a finest cell.
TraceSettings standard() {
  TraceSettings ts;
  ts.tolerance = 1e-7;
  ts.stepSize = ts.longestStep = 1.0 / 32;
  return ts;
}

RayBatch fan() {
  return schlierentest::raysAlongZ(24, [](int i, int j) {
    return Vec3{(i + 0.37) / 24, (j + 0.61) / 24, -0.5};
  });
}

TEST(LevelSteps, CoarseRegionsTakeCoarseStepsAndLandAsFineOnes) {
  const LevelMedium levels = twoLevels();
  LevelMedium finest = twoLevels();
  finest.setFinestStepsForTesting(true);
  RayBatch a = fan(), b = fan();
  const BatchStats sa = traceBatch(levels, standard(), a);
  const BatchStats sb = traceBatch(finest, standard(), b);
  EXPECT_EQ(sa.exited, a.size());
  EXPECT_EQ(sb.exited, b.size());
  // 32 finest steps per ray at least; most rays miss level 1's data and take
  // 16 coarse ones (measured 18.1 per ray against 33).
  const double perRayA = double(sa.steps) / double(a.size()),
               perRayB = double(sb.steps) / double(b.size());
  EXPECT_GE(perRayB, 32.0);
  EXPECT_LT(perRayA, 0.6 * perRayB) << perRayA << " against " << perRayB;
  // Against a trace of 1/8 finest cells at 1e-11 rad: the level steps err
  // about as the finest ones (measured: exit direction 2.6e-8 against 2.3e-8
  // rad, position 8.9e-9 against 1.1e-8 m), within the tolerance, and the two
  // land within it of each other (4.0e-9 m, 1.3e-9 m of optical path).
  RayBatch ref = fan();
  TraceSettings fine = standard();
  fine.tolerance = 1e-11;
  fine.stepSize = fine.longestStep = 1.0 / 256;
  traceBatch(finest, fine, ref);
  double bend = 0, opl = 0, pos = 0, posA = 0, posB = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    bend = std::max(bend, std::hypot(b.wx[k], b.wy[k]));
    opl = std::max(opl, std::fabs(a.opl[k] - b.opl[k]));
    pos = std::max(pos, std::hypot(a.x[k] - b.x[k], a.y[k] - b.y[k]));
    posA = std::max(posA, std::hypot(a.x[k] - ref.x[k], a.y[k] - ref.y[k]));
    posB = std::max(posB, std::hypot(b.x[k] - ref.x[k], b.y[k] - ref.y[k]));
  }
  EXPECT_GT(bend, 1e-3); // the bumps bend the rays
  const double turnA = schlierentest::largestTurnError(a, ref),
               turnB = schlierentest::largestTurnError(b, ref);
  EXPECT_LT(turnA, 1.5 * turnB) << turnA << " against " << turnB;
  EXPECT_LT(posA, 1.5 * posB) << posA << " against " << posB;
  EXPECT_LT(turnA, standard().tolerance);
  EXPECT_LT(schlierentest::largestTurnError(a, b), standard().tolerance);
  EXPECT_LT(pos, 1e-8);
  EXPECT_LT(opl, 1e-8);
}

} // namespace
