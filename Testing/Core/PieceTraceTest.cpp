// Pieces of a distributed trace: the split of the lattice, and a spline
// medium built over one piece and its ghost layers against the one built
// over the whole volume (the prefilter sees a mirror boundary at the ghosts'
// edge, which its 13-sample reach does not carry into the owned box).
#include "schlieren/rays/PieceTrace.h"
#include "schlieren/medium/SplineMedium.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

using namespace schlieren;

namespace {

std::size_t cells(const PieceExtent& e) {
  if (e.empty()) return 0;
  return std::size_t(e.hi[0] - e.lo[0]) * std::size_t(e.hi[1] - e.lo[1]) *
         std::size_t(e.hi[2] - e.lo[2]);
}

// n(r) at the points of a grid of `dims` samples 1 mm apart (set in `g`).
template <class F>
std::vector<double> sampled(const std::array<int, 3>& dims, UniformGrid& g, const F& n) {
  g.dims = dims;
  g.spacing = {1e-3, 1e-3, 1e-3};
  std::vector<double> values(g.sampleCount());
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
        values[g.linearIndex(i, j, k)] = n(g.worldFromIndex({double(i), double(j), double(k)}));
  return values;
}

// The medium over `own` and `ghosts` layers of the whole's samples `n` on `g`
// (placed in the whole where its start allows), and its extent.
SplineMedium<float> pieceMedium(const UniformGrid& g, const std::vector<double>& n,
                                const PieceExtent& own, int ghosts, double ambient,
                                PieceExtent& e) {
  e = withGhosts(own, g.dims, ghosts);
  UniformGrid pg = g;
  for (int a = 0; a < 3; ++a)
    pg.dims[std::size_t(a)] = e.hi[a] - e.lo[a];
  pg.origin = g.worldFromIndex({double(e.lo[0]), double(e.lo[1]), double(e.lo[2])});
  std::vector<double> pn(pg.sampleCount());
  for (int k = 0; k < pg.dims[2]; ++k)
    for (int j = 0; j < pg.dims[1]; ++j)
      for (int i = 0; i < pg.dims[0]; ++i)
        pn[pg.linearIndex(i, j, k)] = n[g.linearIndex(i + e.lo[0], j + e.lo[1], k + e.lo[2])];
  SplineMedium<float> piece(pg, pn.data(), pn.size(), ambient);
  if (e.lo[0] % 8 == 0 && e.lo[1] % 8 == 0 && e.lo[2] % 8 == 0)
    piece.placeInWhole(g, {e.lo[0], e.lo[1], e.lo[2]});
  return piece;
}

// Largest |n| and |grad n| differences inside piece `p`'s owned box, for a
// medium over the piece with `ghosts` layers, against the whole's; relative
// to the largest perturbation and gradient.
std::array<double, 2> pieceDifference(int ghosts) {
  const std::array<int, 3> dims{48, 40, 44};
  UniformGrid g;
  const std::vector<double> n = sampled(dims, g, [](const Vec3& r) {
    const Vec3 d = r - Vec3{24e-3, 20e-3, 22e-3};
    return 1.0003 + 3e-3 * std::exp(-dot(d, d) / (2 * 36e-6)) +
           1e-4 * std::sin(300 * r.x) * std::cos(200 * r.z);
  });
  const double ambient = 1.0003;
  const SplineMedium<float> whole(g, n.data(), n.size(), ambient);
  const std::vector<PieceExtent> pieces = splitPieces(dims, 4, 8);
  double dn = 0, dg = 0, nMax = 0, gMax = 0;
  std::mt19937 random(7);
  for (const PieceExtent& own : pieces) {
    PieceExtent e;
    const SplineMedium<float> piece = pieceMedium(g, n, own, ghosts, ambient, e);
    for (int s = 0; s < 4000; ++s) {
      double u[3];
      for (int a = 0; a < 3; ++a) {
        const int hi = std::min(own.hi[a], dims[std::size_t(a)] - 1);
        u[a] = std::uniform_real_distribution<double>(own.lo[a], hi)(random);
      }
      const Vec3 p = g.worldFromIndex({u[0], u[1], u[2]});
      const MediumSample a = whole.sample(p), b = piece.sample(p);
      dn = std::max(dn, std::fabs(a.n - b.n));
      dg = std::max(dg, length(a.grad - b.grad));
      nMax = std::max(nMax, std::fabs(a.n - ambient));
      gMax = std::max(gMax, length(a.grad));
    }
  }
  return {dn / nMax, dg / gMax};
}

// The column bounds from pieces with `ghosts` layers (each adding the padded
// coefficients it owns, the largest of each kept) against the whole's: the
// number of tile-layer bounds that differ, over every axis.
std::size_t columnDifferences(int ghosts) {
  const std::array<int, 3> dims{40, 36, 44};
  UniformGrid g;
  const std::vector<double> n = sampled(dims, g, [](const Vec3& r) {
    const Vec3 d = r - Vec3{24e-3, 18e-3, 20e-3};
    return 1.0003 + 3e-3 * std::exp(-dot(d, d) / (2 * 6.25e-6));
  });
  const double ambient = 1.0003;
  const SplineMedium<float> whole(g, n.data(), n.size(), ambient);
  const int pad = SplineMedium<float>::padding();
  std::size_t differ = 0;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<float> most;
    double lowest = 0;
    for (const PieceExtent& own : splitPieces(dims, 3, 8)) {
      PieceExtent e;
      const SplineMedium<float> piece = pieceMedium(g, n, own, ghosts, ambient, e);
      std::array<std::size_t, 3> lo, hi;
      for (int a = 0; a < 3; ++a) {
        const int d = dims[std::size_t(a)];
        lo[std::size_t(a)] = std::size_t((own.lo[a] == 0 ? 0 : own.lo[a] + pad) - e.lo[a]);
        hi[std::size_t(a)] =
            std::size_t((own.hi[a] == d ? d + 2 * pad : own.hi[a] + pad) - e.lo[a]);
      }
      const std::vector<float> planes = piece.columnPlanes(g, axis, lo, hi, lowest);
      most.resize(planes.size(), 0.0f);
      for (std::size_t i = 0; i < planes.size(); ++i)
        most[i] = std::max(most[i], planes[i]);
    }
    const DeflectionColumns a = whole.deflectionColumns(axis),
                            b = SplineMedium<float>::columnsFromPlanes(g, axis, most, lowest,
                                                                       ambient);
    EXPECT_EQ(a.lowestIndex, b.lowestIndex) << "axis " << axis << ", " << ghosts << " ghosts";
    EXPECT_EQ(a.across.size(), b.across.size());
    for (std::size_t i = 0; i < std::min(a.across.size(), b.across.size()); ++i)
      differ += (a.across[i] != b.across[i]) + (a.along[i] != b.along[i]);
    // The signed bounds, merged by their largest per sign.
    for (int s = 0; s < 2; ++s) {
      EXPECT_EQ(a.rise(s).size(), a.across.size());
      EXPECT_EQ(a.fall(s).size(), a.across.size());
      EXPECT_EQ(b.rise(s).size(), a.rise(s).size());
      EXPECT_EQ(b.fall(s).size(), a.fall(s).size());
      for (std::size_t i = 0; i < std::min(a.rise(s).size(), b.rise(s).size()); ++i)
        differ += (a.rise(s)[i] != b.rise(s)[i]) + (a.fall(s)[i] != b.fall(s)[i]);
    }
  }
  return differ;
}

} // namespace

TEST(PieceTrace, PiecesGiveTheWholesColumnBounds) {
  // What a zoomed film launches by, from its pieces: on N ranks the same
  // launch, and film, as on one.
  EXPECT_EQ(columnDifferences(16), 0u);
  // With too few ghost layers the pieces' coefficients differ: the check can fail.
  EXPECT_GT(columnDifferences(8), 0u);
}

TEST(PieceTrace, SplitTilesTheLatticeAtBrickMultiples) {
  const std::array<int, 3> dims{40, 36, 44};
  for (int ranks = 1; ranks <= 8; ++ranks) {
    const std::vector<PieceExtent> pieces = splitPieces(dims, ranks, 8);
    ASSERT_EQ(pieces.size(), std::size_t(ranks));
    std::size_t total = 0;
    for (const PieceExtent& p : pieces) {
      total += cells(p);
      for (int a = 0; a < 3 && !p.empty(); ++a) {
        EXPECT_TRUE(p.lo[a] % 8 == 0) << ranks << " ranks, axis " << a << " lo " << p.lo[a];
        EXPECT_TRUE(p.hi[a] % 8 == 0 || p.hi[a] == dims[std::size_t(a)]);
      }
    }
    EXPECT_EQ(total, std::size_t(40 * 36 * 44)) << ranks << " ranks";
  }
}

TEST(PieceTrace, TooThinBlocksLeaveEmptyPieces) {
  // 24 x 9 x 9 cells on 4 ranks: 16 | 8 along x, then the 8-wide block cannot split.
  const std::vector<PieceExtent> pieces = splitPieces({24, 9, 9}, 4, 8);
  EXPECT_EQ(cells(pieces[0]) + cells(pieces[1]) + cells(pieces[2]), std::size_t(24 * 81));
  EXPECT_TRUE(pieces[3].empty());
  const PieceExtent g = withGhosts(pieces[1], {24, 9, 9}, 16);
  EXPECT_EQ(g.lo[0], 0);
  EXPECT_EQ(g.hi[0], 24);
}

TEST(PieceTrace, PieceMediumMatchesTheWholeWithSixteenGhosts) {
  const std::array<double, 2> d16 = pieceDifference(16), d4 = pieceDifference(4);
  std::cout << "piece medium vs whole, relative to the largest perturbation / gradient: "
            << "16 ghost layers " << d16[0] << " / " << d16[1] << ", 4 layers " << d4[0] << " / "
            << d4[1] << "\n";
  // The direct prefilter reaches 13 samples: 16 layers give the whole's
  // coefficients wherever a lookup in the owned box reads, and the lookups,
  // in the whole's index frame, round alike.
  EXPECT_EQ(d16[0], 0.0);
  EXPECT_EQ(d16[1], 0.0);
  // Too few ghost layers show: the check can fail.
  EXPECT_GT(d4[0], 1e-6);
}
