// A level of a few cells (LevelMedium.h): its weight reaches 1 and its data,
// not the coarser level's, give n there; n stays C2 across the band.
#include "schlieren/medium/LevelMedium.h"

#include "LevelFields.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace schlieren;
using schlieren::testing::levelsOf;

namespace {

constexpr double kAmbient = 1.0003;
constexpr double kSide = 1.0, kFine = kSide / 32; // 16 coarse cells, ratio 2

// A pulse narrower than a coarse cell near the high-x face, as ParaView's AMR
// Gaussian Pulse Source puts one at a corner of its fine blocks.
double pulse(double x, double y, double z) {
  const double dx = x - 30 * kFine, dy = y - 0.5, dz = z - 0.5;
  return kAmbient +
         1e-4 * std::exp(-(dx * dx + dy * dy + dz * dz) / (2 * 1.2 * kFine * 1.2 * kFine));
}

// Level 1: a slab 4 fine cells thick at the high-x face (cells 28 .. 31) and
// a block 7 fine cells thick inside (cells 12 .. 18), both thick across.
LevelMedium thinLevels() {
  return LevelMedium(
      levelsOf(pulse, kSide, 16, {{{{28, 8, 8}, {4, 16, 16}}, {{12, 8, 8}, {7, 16, 16}}}}),
      kAmbient);
}

// Along x at fine cell (., 16, 16)'s centre.
Vec3 atFineCell(double i) {
  return {(i + 0.5) * kFine, 16.5 * kFine, 16.5 * kFine};
}

TEST(LevelMedium, AThinLevelReachesFullWeight) {
  const LevelMedium m = thinLevels();
  // At the face: 1 over its last 2 cells (an erosion of 3 left one cell, at
  // 5/6).
  EXPECT_EQ(m.weight(1, atFineCell(30)), 1.0);
  EXPECT_EQ(m.weight(1, atFineCell(31)), 1.0);
  EXPECT_EQ(m.weight(1, atFineCell(31.49)), 1.0);
  // Inside, 7 cells: 1 over its middle 3 (an erosion of 3 left 2/3 at most).
  EXPECT_EQ(m.weight(1, atFineCell(15)), 1.0);
  EXPECT_NEAR(m.weight(1, atFineCell(14)), 1.0, 1e-12);
  EXPECT_NEAR(m.weight(1, atFineCell(16)), 1.0, 1e-12);
  // 0 from half a cell past the data (their ghosts hold the spline there).
  EXPECT_EQ(m.weight(1, atFineCell(26.5)), 0.0);
  EXPECT_EQ(m.weight(1, atFineCell(27)), 0.0);
  EXPECT_GT(m.weight(1, atFineCell(27.2)), 0.0);
  EXPECT_LT(m.weight(1, atFineCell(27.5)), 0.03);
  EXPECT_EQ(m.weight(1, atFineCell(11)), 0.0);
  EXPECT_GT(m.weight(1, atFineCell(11.2)), 0.0);
  EXPECT_GT(m.weight(1, atFineCell(18.8)), 0.0);
  EXPECT_EQ(m.weight(1, atFineCell(19)), 0.0);
}

TEST(LevelMedium, AThinLevelsDataGiveN) {
  // Where the weight is 1, n is the fine level's spline: it interpolates the
  // fine cells' values, which the coarse level (a cell wider than the pulse)
  // misses by much.
  const LevelMedium m = thinLevels();
  const LevelMedium coarse(levelsOf(pulse, kSide, 16, {}), kAmbient);
  double worst = 0, coarseWorst = 0;
  for (double i : {30.0, 31.0}) {
    const Vec3 p = atFineCell(i);
    const double exact = pulse(p.x, p.y, p.z);
    worst = std::max(worst, std::fabs(m.sample(p).n - exact));
    coarseWorst = std::max(coarseWorst, std::fabs(coarse.sample(p).n - exact));
  }
  EXPECT_GT(coarseWorst, 5e-6) << "the coarse level misses the pulse";
  EXPECT_LT(worst, 1e-10) << "float coefficients of a 1e-4 pulse";
}

// Largest |third difference| of n along x over the slab's band, at a step.
double thirdDifference(const LevelMedium& m, double step) {
  std::vector<double> n;
  for (double x = 24 * kFine; x <= kSide; x += step)
    n.push_back(m.sample({x, 16.5 * kFine, 16.5 * kFine}).n - kAmbient);
  double worst = 0;
  for (std::size_t i = 0; i + 3 < n.size(); ++i)
    worst = std::max(worst, std::fabs(n[i + 3] - 3 * n[i + 2] + 3 * n[i + 1] - n[i]));
  return worst;
}

TEST(LevelMedium, SmoothAcrossAThinLevelsBand) {
  LevelMedium m = thinLevels();
  const double order = std::log2(thirdDifference(m, kFine / 16) / thirdDifference(m, kFine / 32));
  EXPECT_GT(order, 2.7) << "third differences of n fall as the step cubed (C2)";
  m.setStepBlendForTesting(true);
  const double stepOrder =
      std::log2(thirdDifference(m, kFine / 16) / thirdDifference(m, kFine / 32));
  EXPECT_LT(stepOrder, 0.5) << "the check sees a jump";
}

} // namespace
