// Nested levels cut into pieces (LevelPieces.h): the owned pieces tile level
// 0, every level's boxes are clipped to the grown piece with the whole's
// values at the whole's indices, a piece holds fewer samples than the whole,
// and a cut hierarchy is told apart from a whole one.
#include "schlieren/rays/LevelPieces.h"
#include "schlieren/support/Error.h"

#include "LevelFields.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

using namespace schlieren;
using schlieren::testing::BoxSpec;
using schlieren::testing::levelsOf;

namespace {

// 96^3 level-0 cells; level 1 as two boxes, level 2 inside the first.
LevelHierarchy threeLevels() {
  const auto n = [](double x, double y, double z) {
    return 1.0003 + 1e-4 * std::sin(3 * x + 2 * y - z);
  };
  return levelsOf(n, 1.0, 96,
                  {{{{10, 10, 10}, {60, 50, 40}}, {{100, 90, 20}, {60, 40, 30}}},
                   {{{30, 30, 30}, {60, 40, 40}}}});
}

// The whole's value of cell ijk of level l (NaN if no box holds it).
double valueAt(const LevelHierarchy& h, std::size_t l, const int ijk[3]) {
  for (const LevelBox& b : h.levels[l]) {
    bool in = true;
    for (int a = 0; a < 3; ++a)
      in = in && ijk[a] >= b.lo[std::size_t(a)] &&
           ijk[a] < b.lo[std::size_t(a)] + b.cells[std::size_t(a)];
    if (in)
      return b.n[(std::size_t(ijk[2] - b.lo[2]) * std::size_t(b.cells[1]) +
                  std::size_t(ijk[1] - b.lo[1])) *
                     std::size_t(b.cells[0]) +
                 std::size_t(ijk[0] - b.lo[0])];
  }
  return NAN;
}

TEST(LevelPieces, EachLevelIsClippedToTheGrownPieceWithTheWholesValues) {
  const LevelHierarchy whole = threeLevels();
  for (int pieces : {1, 2, 3, 4}) {
    const std::vector<PieceExtent> owned = levelPieces(whole, pieces);
    ASSERT_EQ(owned.size(), std::size_t(pieces));
    double ownedCells = 0;
    for (const PieceExtent& o : owned) {
      ownedCells += double(o.hi[0] - o.lo[0]) * (o.hi[1] - o.lo[1]) * (o.hi[2] - o.lo[2]);
      // Fewer ghosts than a trace needs, so that 96 cells split at all.
      const PieceExtent region = withGhosts(o, whole.cells0, 34);
      const LevelHierarchy piece = cutLevels(whole, region);
      EXPECT_NO_THROW(piece.validate());
      EXPECT_TRUE(piece.isPiece());
      // Every cell of every level within the region, and no other, with the
      // whole's value.
      double expected = 0, got = 0;
      long per = 1;
      for (std::size_t l = 0; l < whole.levels.size(); ++l, per *= whole.ratio) {
        for (const LevelBox& b : whole.levels[l]) {
          double v = 1;
          for (std::size_t a = 0; a < 3; ++a)
            v *= double(std::max(0L, std::min(long(b.lo[a] + b.cells[a]), region.hi[a] * per) -
                                         std::max(long(b.lo[a]), region.lo[a] * per)));
          expected += v;
        }
        for (const LevelBox& b : piece.levels[l]) {
          std::size_t q = 0;
          for (int k = 0; k < b.cells[2]; ++k)
            for (int j = 0; j < b.cells[1]; ++j)
              for (int i = 0; i < b.cells[0]; ++i, ++q) {
                const int ijk[3] = {b.lo[0] + i, b.lo[1] + j, b.lo[2] + k};
                for (int a = 0; a < 3; ++a)
                  ASSERT_TRUE(ijk[a] >= region.lo[a] * per && ijk[a] < region.hi[a] * per);
                ASSERT_EQ(b.n[q], valueAt(whole, l, ijk)) << l << " " << ijk[0];
              }
          got += double(q);
        }
      }
      EXPECT_EQ(got, expected);
      EXPECT_GT(got, 0.0);
      if (pieces > 1) {
        EXPECT_LT(piece.samples(), whole.samples()) << pieces;
      }
    }
    EXPECT_EQ(ownedCells, 96.0 * 96 * 96);
  }
}

// The ambient index: each piece's face cells summed exactly, merged, give
// the whole's boundary mean to the bit.
TEST(LevelPieces, ThePiecesFaceSumsGiveTheWholesAmbient) {
  LevelHierarchy whole = threeLevels();
  // Values with many bits, so that an inexact sum would round differently.
  for (double& v : whole.levels[0][0].n)
    v += 1e-7 * std::sin(1e3 * v);
  const double ambient = LevelMedium(whole).ambientIndex();
  for (int pieces : {1, 2, 3, 4}) {
    ExactSum all;
    std::size_t cells = 0;
    for (const PieceExtent& o : levelPieces(whole, pieces)) {
      if (o.empty()) continue;
      std::size_t count = 0;
      all.add(
          levelFaceSum(cutLevels(whole, withGhosts(o, whole.cells0, kLevelGhostCells)), o, count));
      cells += count;
    }
    EXPECT_EQ(cells, std::size_t(96 * 96 * 96 - 94 * 94 * 94));
    EXPECT_EQ(all.value() / double(cells), ambient) << pieces;
  }
}

TEST(LevelPieces, APieceIsToldApartAndBadRegionsAreNamed) {
  const LevelHierarchy whole = threeLevels();
  EXPECT_FALSE(whole.isPiece());
  PieceExtent region;
  region.lo = {40, 0, 0};
  region.hi = {96, 96, 96};
  const LevelHierarchy piece = cutLevels(whole, region);
  // A piece's medium takes the whole's ambient index: without it the piece
  // is refused by name, not read as a domain whose faces are data edges.
  try {
    LevelMedium m(piece);
    FAIL() << "a piece was taken for the whole";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("cutLevels"), std::string::npos) << e.what();
  }
  region.hi[1] = 97;
  try {
    cutLevels(whole, region);
    FAIL() << "a region past the domain was cut";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("0 .. 95"), std::string::npos) << e.what();
  }
  LevelHierarchy shifted = piece;
  shifted.regionLo[0] = 50; // level 0 no longer tiles its region
  EXPECT_THROW(shifted.validate(), InvalidInput);
}

} // namespace
