#include "schlieren/medium/GradedLevels.h"

#include "schlieren/medium/Ambient.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/rays/GradedPieces.h"
#include "schlieren/support/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <vector>

namespace {

using schlieren::Box;
using schlieren::LevelHierarchy;
using schlieren::ScatteredSamples;
using schlieren::Vec3;

// A hex mesh over [0, 1]^3 m: n x n cells across, `layers` along y graded
// geometrically from `first` at the wall (y = 0) to the far side.
struct GradedMesh {
  std::vector<double> y; // layers + 1 faces
  ScatteredSamples samples;
};

GradedMesh gradedMesh(int n, int layers, double stretch, const std::function<double(Vec3)>& f) {
  GradedMesh m;
  // Ratio r per layer, the last layer `stretch` times the first.
  const double r = std::pow(stretch, 1.0 / (layers - 1));
  const double first = (r - 1) / (std::pow(r, layers) - 1);
  m.y.push_back(0);
  for (int j = 0; j < layers; ++j)
    m.y.push_back(m.y.back() + first * std::pow(r, j));
  m.y.back() = 1;
  const double h = 1.0 / n;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < layers; ++j)
      for (int i = 0; i < n; ++i) {
        const double dy = m.y[j + 1] - m.y[j];
        const Vec3 p{(i + 0.5) * h, 0.5 * (m.y[j] + m.y[j + 1]), (k + 0.5) * h};
        m.samples.position.insert(m.samples.position.end(), {p.x, p.y, p.z});
        m.samples.extent.insert(m.samples.extent.end(), {h, dy, h});
        m.samples.volume.push_back(h * dy * h);
        m.samples.value.push_back(f(p));
      }
  return m;
}

// A thin layer at the wall (a boundary layer's density deficit): smooth, but
// its scale, 0.02 m, is a fraction of the far field's cells.
double wallLayer(const Vec3& p) {
  return 1.0003 + 1e-4 * (std::exp(-p.y / 0.02) + 0.3 * p.x * p.z);
}

const Box kUnitBox{{0, 0, 0}, {1, 1, 1}};

// The largest |n - f| over points near the wall (y in 0.01 .. 0.06) away
// from the side faces.
template <class Medium> double wallError(const Medium& m) {
  double worst = 0;
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 11; ++j)
      for (int i = 0; i < 5; ++i) {
        const Vec3 p{0.3 + 0.1 * i + 0.013, 0.01 + 0.005 * j, 0.3 + 0.1 * k + 0.007};
        worst = std::max(worst, std::fabs(m.sample(p).n - wallLayer(p)));
      }
  return worst;
}

// The samples of s whose support meets `region` of plan, in s's order.
ScatteredSamples samplesMeeting(const ScatteredSamples& s, const LevelHierarchy& plan,
                                const schlieren::PieceExtent& region) {
  ScatteredSamples near;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!schlieren::sampleMeetsRegion(s, i, plan, region)) continue;
    near.position.insert(near.position.end(), &s.position[3 * i], &s.position[3 * i] + 3);
    near.extent.insert(near.extent.end(), &s.extent[3 * i], &s.extent[3 * i] + 3);
    near.volume.push_back(s.volume[i]);
    near.value.push_back(s.value[i]);
  }
  return near;
}

LevelHierarchy filledLevels(const ScatteredSamples& s, int threads = 0) {
  LevelHierarchy h = schlieren::planGradedLevels(s, kUnitBox, schlieren::typicalSampleSpacing(s),
                                                 schlieren::kMaxGradedLevels);
  schlieren::ExecutionSettings ex;
  ex.threads = threads;
  EXPECT_TRUE(schlieren::fillGradedLevels(s, h, ex));
  return h;
}

} // namespace

// 100:1 toward the wall is graded; a uniform mesh is not.
TEST(GradedLevels, TellsGradedSamplesFromUniformOnes) {
  EXPECT_TRUE(schlieren::samplesAreGraded(gradedMesh(12, 30, 100, wallLayer).samples));
  EXPECT_FALSE(schlieren::samplesAreGraded(gradedMesh(12, 12, 1, wallLayer).samples));
  const ScatteredSamples s = gradedMesh(12, 30, 100, wallLayer).samples;
  EXPECT_LT(schlieren::fineSampleSpacing(s),
            schlieren::typicalSampleSpacing(s) / schlieren::kGradedSpread);
  // 20:1 along one axis is not (its resolving lengths differ about 2:1 to the median).
  EXPECT_FALSE(schlieren::samplesAreGraded(gradedMesh(12, 30, 20, wallLayer).samples));
}

// Near the wall the levels follow the mesh's thin layers; one lattice at the
// typical spacing smears the layer over its coarse cells.
TEST(GradedLevels, ReproduceTheWallLayerBetterThanOneLattice) {
  const ScatteredSamples s = gradedMesh(12, 30, 100, wallLayer).samples;
  const LevelHierarchy h = filledLevels(s);
  ASSERT_GE(h.levels.size(), 3u);
  const schlieren::LevelMedium levels(h);
  schlieren::UniformGrid lattice;
  const double spacing = schlieren::typicalSampleSpacing(s);
  const int cells = int(std::ceil(1.0 / spacing * (1 - 1e-9)));
  lattice.dims = {cells + 1, cells + 1, cells + 1};
  lattice.spacing = {1.0 / cells, 1.0 / cells, 1.0 / cells};
  schlieren::LatticeFit fit = schlieren::fitOnLattice(s, lattice);
  ASSERT_EQ(fit.unreached, 0u);
  const schlieren::SplineMedium<float> one(
      lattice, fit.values.data(), fit.values.size(),
      schlieren::boundaryMeanIndex(fit.values.data(), lattice.dims));
  const double eLevels = wallError(levels), eOne = wallError(one);
  std::cout << "[graded] " << h.levels.size() << " levels: wall error " << eLevels
            << ", one lattice of " << cells << " cells: " << eOne << "\n";
  EXPECT_LT(eLevels, eOne / 5);
  EXPECT_LT(eLevels, 2e-6); // 2 % of the layer's 1e-4
  // The wall is the mesh's face: the levels go on as cubics there. Mirrored
  // as the uniform route's cells: measured 2.1e-6 against 6.1e-8.
  EXPECT_EQ(h.faces, schlieren::LineEnd::ExactCubic);
  LevelHierarchy mirrored = h;
  mirrored.faces = schlieren::LineEnd::MirrorHalfSample;
  const double eMirrored = wallError(schlieren::LevelMedium(mirrored));
  std::cout << "[graded] mirrored at the faces: wall error " << eMirrored << "\n";
  EXPECT_GT(eMirrored, 10 * eLevels);
}

// The levels nest (validate), and every sample that asks for level l lies in
// one of its boxes, clear of the blend band unless at the domain's face.
TEST(GradedLevels, BoxesNestAndCoverTheFineSamples) {
  const ScatteredSamples s = gradedMesh(12, 30, 100, wallLayer).samples;
  const LevelHierarchy h = filledLevels(s);
  EXPECT_NO_THROW(h.validate());
  const double h0 = std::min({h.spacing0.x, h.spacing0.y, h.spacing0.z});
  std::size_t checked = 0;
  for (std::size_t l = 1; l < h.levels.size(); ++l) {
    EXPECT_LE(h.levels[l].size(), 4u) << "level " << l << " is not clustered";
    const Vec3 hl = h.spacing(int(l));
    const long dom[3] = {long(h.cells0[0]) << l, long(h.cells0[1]) << l, long(h.cells0[2]) << l};
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!(schlieren::sampleSpacing(s, i) < schlieren::kGradedRefine * h0 / double(1L << (l - 1))))
        continue;
      const double u[3] = {s.position[3 * i] / hl.x, s.position[3 * i + 1] / hl.y,
                           s.position[3 * i + 2] / hl.z};
      bool inside = false;
      for (const schlieren::LevelBox& b : h.levels[l]) {
        bool in = true;
        for (int a = 0; a < 3; ++a) {
          const double lo = b.lo[std::size_t(a)], hi = lo + b.cells[std::size_t(a)];
          const double margin = 6; // over twice LevelMedium::kFullWeightCells
          in = in && (lo == 0 || u[a] >= lo + margin) && (hi == dom[a] || u[a] <= hi - margin);
        }
        inside = inside || in;
      }
      EXPECT_TRUE(inside) << "sample " << i << " of level " << l;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100u);
}

// Each box's fit runs over its samples in their order: the same bits on one
// thread and on two.
TEST(GradedLevels, SameBitsOnOneAndTwoThreads) {
  const ScatteredSamples s = gradedMesh(10, 24, 100, wallLayer).samples;
  const LevelHierarchy one = filledLevels(s, 1), two = filledLevels(s, 2);
  ASSERT_EQ(one.levels.size(), two.levels.size());
  for (std::size_t l = 0; l < one.levels.size(); ++l) {
    ASSERT_EQ(one.levels[l].size(), two.levels[l].size());
    for (std::size_t k = 0; k < one.levels[l].size(); ++k) {
      const auto &a = one.levels[l][k].n, &b = two.levels[l][k].n;
      ASSERT_EQ(a.size(), b.size());
      EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0)
          << "level " << l << " box " << k;
    }
  }
}

// The cap holds, and a count out of range is refused by name.
TEST(GradedLevels, CapAndBadCounts) {
  const ScatteredSamples s = gradedMesh(12, 30, 100, wallLayer).samples;
  const double h0 = schlieren::typicalSampleSpacing(s);
  EXPECT_EQ(schlieren::planGradedLevels(s, kUnitBox, h0, 2).levels.size(), 2u);
  EXPECT_EQ(schlieren::planGradedLevels(s, kUnitBox, h0, 1).levels.size(), 1u);
  for (int bad : {0, schlieren::kMaxGradedLevels + 1}) {
    try {
      schlieren::planGradedLevels(s, kUnitBox, h0, bad);
      ADD_FAILURE() << bad << " levels accepted";
    } catch (const schlieren::InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("ReconstructionLevels"), std::string::npos) << e.what();
    }
  }
  // The estimate counts every level's cells before any is allocated.
  const LevelHierarchy plan = schlieren::planGradedLevels(s, kUnitBox, h0, 8);
  EXPECT_GT(schlieren::estimatedGradedBytes(plan, s), 8.0 * schlieren::gradedCells(plan));
}

// Ranks holding parts of the samples lay the whole's levels from the union of
// their bricks, and each fits its region's cells as the whole's fill does, to
// the bit, from the samples whose support meets the region alone.
TEST(GradedLevels, PiecesFitTheWholesCellsBitForBit) {
  const ScatteredSamples s = gradedMesh(10, 24, 100, wallLayer).samples;
  const double h0 = schlieren::typicalSampleSpacing(s);
  const LevelHierarchy whole = filledLevels(s);
  ASSERT_GE(whole.levels.size(), 3u);
  // Three ranks' samples (every third one each), their bricks merged.
  const LevelHierarchy shape = schlieren::gradedShape(kUnitBox, h0);
  schlieren::GradedBricks merged;
  for (std::size_t part = 0; part < 3; ++part) {
    ScatteredSamples mine;
    for (std::size_t i = part; i < s.size(); i += 3) {
      mine.position.insert(mine.position.end(), &s.position[3 * i], &s.position[3 * i] + 3);
      mine.extent.insert(mine.extent.end(), &s.extent[3 * i], &s.extent[3 * i] + 3);
      mine.volume.push_back(s.volume[i]);
      mine.value.push_back(s.value[i]);
    }
    const schlieren::GradedBricks b =
        schlieren::gradedBricks(mine, shape, schlieren::kMaxGradedLevels);
    merged.resize(std::max(merged.size(), b.size()));
    for (std::size_t l = 0; l < b.size(); ++l)
      merged[l].insert(merged[l].end(), b[l].begin(), b[l].end());
  }
  for (auto& level : merged) {
    std::sort(level.begin(), level.end());
    level.erase(std::unique(level.begin(), level.end()), level.end());
  }
  const LevelHierarchy laid = schlieren::layGradedLevels(shape, merged);
  ASSERT_EQ(laid.levels.size(), whole.levels.size());
  for (std::size_t l = 0; l < laid.levels.size(); ++l) {
    ASSERT_EQ(laid.levels[l].size(), whole.levels[l].size()) << "level " << l;
    for (std::size_t k = 0; k < laid.levels[l].size(); ++k) {
      EXPECT_EQ(laid.levels[l][k].lo, whole.levels[l][k].lo);
      EXPECT_EQ(laid.levels[l][k].cells, whole.levels[l][k].cells);
    }
  }
  // Regions cut across the wall layer and along it.
  const int c0 = whole.cells0[0], c1 = whole.cells0[1];
  ASSERT_GE(std::min(c0, c1), 6);
  const double reference = schlieren::fitReference(s);
  std::size_t compared = 0;
  for (const schlieren::PieceExtent& region :
       {schlieren::PieceExtent{{0, 0, 0}, {3, c1, whole.cells0[2]}},
        schlieren::PieceExtent{{2, 0, 1}, {c0, 2, whole.cells0[2]}},
        schlieren::PieceExtent{{1, 3, 0}, {c0 - 1, c1, 4}}}) {
    const ScatteredSamples near = samplesMeeting(s, laid, region);
    EXPECT_LT(near.size(), s.size());
    const schlieren::GradedPiece piece =
        schlieren::fillGradedPiece(near, laid, region, {}, reference);
    EXPECT_EQ(piece.unreached, 0u);
    const LevelHierarchy expected = schlieren::cutLevels(whole, region);
    ASSERT_EQ(piece.levels.levels.size(), expected.levels.size());
    for (std::size_t l = 0; l < expected.levels.size(); ++l) {
      ASSERT_EQ(piece.levels.levels[l].size(), expected.levels[l].size()) << "level " << l;
      for (std::size_t k = 0; k < expected.levels[l].size(); ++k) {
        const auto &a = piece.levels.levels[l][k].n, &b = expected.levels[l][k].n;
        ASSERT_EQ(a.size(), b.size());
        EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0)
            << "level " << l << " box " << k;
        compared += a.size();
      }
    }
  }
  EXPECT_GT(compared, 1000u);
}

// The fits reduced below the quadratics, counted over each piece's owned
// cells, add up over the pieces to the whole's count (every level cell on
// one piece): the graded route's warning is the same on any rank count.
TEST(GradedLevels, OwnedCountsOfReducedFitsAddUpToTheWholes) {
  const ScatteredSamples s = gradedMesh(10, 24, 100, wallLayer).samples;
  LevelHierarchy plan = schlieren::planGradedLevels(s, kUnitBox, schlieren::typicalSampleSpacing(s),
                                                    schlieren::kMaxGradedLevels);
  const LevelHierarchy shape = plan; // no values
  schlieren::GradedFitCounts whole;
  ASSERT_TRUE(schlieren::fillGradedLevels(s, plan, {}, nullptr, &whole));
  EXPECT_GT(whole.reduced, 0.0);
  const double reference = schlieren::fitReference(s);
  for (const int ranks : {2, 3}) {
    schlieren::GradedFitCounts sum;
    for (const schlieren::PieceExtent& owned : schlieren::levelPieces(shape, ranks)) {
      ASSERT_FALSE(owned.empty());
      const schlieren::PieceExtent region = schlieren::levelRegion(shape, owned);
      const ScatteredSamples near = samplesMeeting(s, shape, region);
      const schlieren::GradedPiece piece =
          schlieren::fillGradedPiece(near, shape, region, owned, reference);
      sum.reached += piece.owned.reached;
      sum.reduced += piece.owned.reduced;
    }
    EXPECT_EQ(sum.reached, whole.reached) << ranks << " pieces";
    EXPECT_EQ(sum.reduced, whole.reduced) << ranks << " pieces";
  }
}
