// The levels' medium over a piece (cutLevels of levelPieces grown by
// levelGhostCells) against the whole's: n and grad n at points of the owned
// cells, the step levels and quiet runs, and the pieces' merged residuals,
// columns and slab bounds are the whole's to the bit, on 2 to 4 pieces of a
// hierarchy of three levels whose clusters the cuts pass through.
#include "schlieren/rays/LevelPieces.h"
#include "schlieren/support/Error.h"

#include "LevelFields.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace schlieren;
using schlieren::testing::longLevels;

namespace {

Box boxOf(const LevelHierarchy& h, const PieceExtent& e) {
  return levelOwnedBoxes(h, {e})[0];
}

TEST(LevelPieceMedium, OwnedLookupsAreTheWholesToTheBit) {
  const LevelHierarchy whole = longLevels();
  const LevelMedium all(whole);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int pieces : {2, 3, 4}) {
    const std::vector<PieceExtent> owned = levelPieces(whole, pieces);
    const std::vector<Box> boxes = levelOwnedBoxes(whole, owned);
    int smaller = 0;
    for (std::size_t k = 0; k < owned.size(); ++k) {
      const PieceExtent region = levelRegion(whole, owned[k]);
      const LevelHierarchy cut = cutLevels(whole, region, owned[k]);
      smaller += cut.samples() < whole.samples();
      const LevelMedium piece(cut, all.ambientIndex());
      // Its bounds are its region's, its owned box the owned cells', both
      // on the whole's faces where they meet them.
      const Box b = piece.bounds(), r = boxOf(whole, region), own = boxes[k];
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(b.lo[a], r.lo[a]);
        EXPECT_EQ(b.hi[a], r.hi[a]);
        if (owned[k].lo[a] == 0) {
          EXPECT_EQ(own.lo[a], all.bounds().lo[a]);
        }
        if (owned[k].hi[a] == whole.cells0[std::size_t(a)]) {
          EXPECT_EQ(own.hi[a], all.bounds().hi[a]);
        }
      }
      EXPECT_LT(own.hi.x - own.lo.x, b.hi.x - b.lo.x);
      std::size_t loud = 0;
      for (int s = 0; s < 4000; ++s) {
        const Vec3 p{own.lo.x + unit(random) * (own.hi.x - own.lo.x),
                     own.lo.y + unit(random) * (own.hi.y - own.lo.y),
                     own.lo.z + unit(random) * (own.hi.z - own.lo.z)};
        const MediumSample w = all.sample(p), q = piece.sample(p);
        ASSERT_EQ(q.n, w.n) << pieces << " " << k << " " << p.x;
        ASSERT_EQ(q.grad.x, w.grad.x);
        ASSERT_EQ(q.grad.y, w.grad.y);
        ASSERT_EQ(q.grad.z, w.grad.z);
        loud += w.n != all.ambientIndex();
        const Vec3 dir =
            normalize(Vec3{unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5});
        EXPECT_EQ(piece.stepLevel(p, dir, 0.02), all.stepLevel(p, dir, 0.02));
        // A quiet run ends where the whole's does, or leaves the region
        // (INFINITY) no earlier than the whole's run ends.
        const double qp = piece.quietDistance(p, dir), qw = all.quietDistance(p, dir);
        if (std::isfinite(qp)) {
          EXPECT_EQ(qp, qw);
        } else {
          double t0, t1;
          ASSERT_TRUE(intersectBox(b, p, dir, t0, t1));
          EXPECT_GE(qw, t1 * (1 - 1e-9));
        }
      }
      EXPECT_GT(loud, 100u) << "the owned cells must hold the features";
    }
    EXPECT_GE(smaller, 2) << "the cuts must leave samples out";
  }
}

TEST(LevelPieceMedium, ThePiecesMaximaAreTheWholesBounds) {
  const LevelHierarchy whole = longLevels();
  const LevelMedium all(whole);
  for (int pieces : {2, 3, 4}) {
    const std::vector<PieceExtent> owned = levelPieces(whole, pieces);
    std::vector<LevelMedium> media;
    std::vector<double> residuals(all.residuals().size(), 0.0);
    for (const PieceExtent& o : owned) {
      media.emplace_back(cutLevels(whole, levelRegion(whole, o), o), all.ambientIndex());
      for (std::size_t l = 0; l < residuals.size(); ++l)
        residuals[l] = std::max(residuals[l], media.back().residuals()[l]);
    }
    EXPECT_EQ(residuals, all.residuals()) << pieces;
    ASSERT_GT(residuals[1], 0.0);
    for (int axis = 0; axis < 3; ++axis) {
      const DeflectionColumns c = all.deflectionColumns(axis);
      double lowestWhole = 0;
      const std::vector<double> slabsWhole = all.deflectionSlabs(axis, lowestWhole);
      std::vector<float> across(c.across.size(), 0.0f), along(c.along.size(), 0.0f);
      std::vector<double> slabs(slabsWhole.size(), 0.0);
      double lowestIndex = INFINITY, lowest = INFINITY;
      for (LevelMedium& m : media) {
        m.setResiduals(residuals);
        const DeflectionColumns d = m.deflectionColumns(axis);
        ASSERT_EQ(d.across.size(), across.size());
        // Laid in the whole's frame.
        EXPECT_EQ(d.axis, c.axis);
        EXPECT_EQ(d.uv, c.uv);
        EXPECT_EQ(d.tiles, c.tiles);
        EXPECT_EQ(d.origin, c.origin);
        EXPECT_EQ(d.tileSize, c.tileSize);
        EXPECT_EQ(d.layers, c.layers);
        EXPECT_EQ(d.layerOrigin, c.layerOrigin);
        EXPECT_EQ(d.layerSize, c.layerSize);
        for (std::size_t q = 0; q < across.size(); ++q) {
          across[q] = std::max(across[q], d.across[q]);
          along[q] = std::max(along[q], d.along[q]);
        }
        lowestIndex = std::min(lowestIndex, d.lowestIndex);
        double low = 0;
        const std::vector<double> s = m.deflectionSlabs(axis, low);
        ASSERT_EQ(s.size(), slabs.size());
        for (std::size_t q = 0; q < s.size(); ++q)
          slabs[q] = std::max(slabs[q], s[q]);
        lowest = std::min(lowest, low);
      }
      EXPECT_EQ(across, c.across) << pieces << " " << axis;
      EXPECT_EQ(along, c.along);
      EXPECT_EQ(lowestIndex, c.lowestIndex);
      EXPECT_EQ(slabs, slabsWhole);
      EXPECT_EQ(lowest, lowestWhole);
      EXPECT_EQ(media[0].boundOfSlabs(axis, slabs, lowest), all.deflectionBound(axis));
    }
  }
}

TEST(LevelPieceMedium, APieceNeedsTheWholesAmbientAndItsBoxesValues) {
  const LevelHierarchy whole = longLevels();
  const PieceExtent own = levelPieces(whole, 2)[0];
  EXPECT_THROW(LevelMedium(cutLevels(whole, levelRegion(whole, own), own)), InvalidInput);
  LevelHierarchy held = whole;
  held.levels[1][3].n.clear(); // a box in the region without its values
  EXPECT_THROW(cutLevels(held, levelRegion(whole, own), own), InvalidInput);
  held.levels[1][5].n.clear(); // past the region: another piece's
  held.levels[1][3] = whole.levels[1][3];
  held.levels[2][1].n.clear();
  EXPECT_NO_THROW(LevelMedium(cutLevels(held, levelRegion(whole, own), own), 1.0003));
  EXPECT_EQ(levelGhostCells(2), 70);
  EXPECT_EQ(levelGhostCells(4), 48);
}

} // namespace
