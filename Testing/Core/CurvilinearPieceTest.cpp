// A curvilinear grid cut into pieces with CurvilinearFrame::kGhosts ghost
// layers: over each piece's owned cells, located xi, n, grad n and quiet runs
// are the whole grid's bit for bit, and the pieces' column bounds combine by
// maxima into the whole's (what a distributed render needs).
#include "schlieren/medium/CurvilinearMedium.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

using namespace schlieren;

namespace {

bool same(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

struct Grid {
  std::array<int, 3> dims;
  std::vector<double> points, n;
};

// A stretched (tanh-clustered) rectilinear grid, or the same warped.
Grid makeGrid(bool warped) {
  Grid g;
  g.dims = {120, 40, 36};
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const double u = double(i) / (g.dims[0] - 1), v = double(j) / (g.dims[1] - 1),
                     w = double(k) / (g.dims[2] - 1);
        double x = 0.5 * std::tanh(2.0 * (u - 0.5)) / std::tanh(1.0), y = 0.3 * v * (1 + v),
               z = 0.4 * w;
        if (warped) {
          x += 0.004 * std::sin(5 * v);
          y += 0.003 * std::sin(4 * w + 2 * u);
          z += 0.002 * std::sin(6 * u);
        }
        g.points.insert(g.points.end(), {x, y, z});
        const double r2 = (x - 0.1) * (x - 0.1) + (y - 0.2) * (y - 0.2) + (z - 0.2) * (z - 0.2);
        g.n.push_back(1.0003 + 2e-4 * std::exp(-r2 / 0.01));
      }
  return g;
}

// Points [lo, hi) of the whole along x (all along y and z).
Grid cut(const Grid& g, int lo, int hi) {
  Grid p;
  p.dims = {hi - lo, g.dims[1], g.dims[2]};
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = lo; i < hi; ++i) {
        const std::size_t q = (std::size_t(k) * g.dims[1] + j) * g.dims[0] + std::size_t(i);
        p.points.insert(p.points.end(), g.points.begin() + std::ptrdiff_t(3 * q),
                        g.points.begin() + std::ptrdiff_t(3 * q + 3));
        p.n.push_back(g.n[q]);
      }
  return p;
}

void expectPiecesMatch(bool warped) {
  const Grid g = makeGrid(warped);
  const CurvilinearMedium whole(g.dims, g.points.data(), g.points.size(), g.n.data(), g.n.size(),
                                1.0003);
  ASSERT_GT(whole.quietFraction(), 0.0);
  const int ghosts = CurvilinearFrame::kGhosts, split = 60, cells = g.dims[0] - 1;
  // Owned cells [0, split) and [split, cells) along x.
  const int ownLo[2] = {0, split}, ownHi[2] = {split, cells};
  DeflectionColumns merged;
  for (int piece = 0; piece < 2; ++piece) {
    const int lo = std::max(0, ownLo[piece] - ghosts),
              hi = std::min(g.dims[0], ownHi[piece] + ghosts + 1);
    const Grid p = cut(g, lo, hi);
    CurvilinearFrame frame;
    frame.wholeDims = g.dims;
    frame.offset = {lo, 0, 0};
    frame.wholeBounds = whole.bounds();
    const CurvilinearMedium m(p.dims, p.points.data(), p.points.size(), p.n.data(), p.n.size(),
                              1.0003, {}, 1e-10, frame);
    std::mt19937 rng(7 + piece);
    std::uniform_real_distribution<double> u(0, 1);
    int checked = 0;
    for (int t = 0; t < 4000; ++t) {
      const Vec3 xi{ownLo[piece] + u(rng) * (ownHi[piece] - ownLo[piece]), u(rng) * (g.dims[1] - 1),
                    u(rng) * (g.dims[2] - 1)};
      const Vec3 p0 = whole.worldFromLogical(xi);
      Vec3 a, b;
      const bool inWhole = whole.locate(p0, a), inPiece = m.locate(p0, b);
      ASSERT_EQ(inWhole, inPiece);
      if (!inWhole) continue;
      ASSERT_TRUE(same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z)) << "at xi " << xi.x;
      const MediumSample sw = whole.sample(p0), sp = m.sample(p0);
      ASSERT_TRUE(same(sw.n, sp.n) && same(sw.grad.x, sp.grad.x) && same(sw.grad.y, sp.grad.y) &&
                  same(sw.grad.z, sp.grad.z));
      // A quiet run is trusted a cell or two past the owned cells: there the
      // piece's is the whole's, or both reach that far.
      const Vec3 dir = normalize(Vec3{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5});
      const double reach = 0.05;
      ASSERT_TRUE(same(std::min(whole.quietDistance(p0, dir), reach),
                       std::min(m.quietDistance(p0, dir), reach)));
      ++checked;
    }
    EXPECT_GT(checked, 3000);
    // Each piece's owned cells, with the whole's -1 and N - 1 at its faces.
    const DeflectionColumns c =
        m.deflectionColumns(1, {piece == 0 ? -1L : long(split), -1, -1},
                            {piece == 0 ? long(split) : long(g.dims[0]), g.dims[1], g.dims[2]});
    if (piece == 0) {
      merged = c;
    } else {
      for (std::size_t q = 0; q < c.across.size(); ++q) {
        merged.across[q] = std::max(merged.across[q], c.across[q]);
        merged.along[q] = std::max(merged.along[q], c.along[q]);
      }
      merged.lowestIndex = std::min(merged.lowestIndex, c.lowestIndex);
    }
  }
  const DeflectionColumns w = whole.deflectionColumns(1);
  ASSERT_EQ(w.across.size(), merged.across.size());
  EXPECT_TRUE(w.across == merged.across && w.along == merged.along);
  EXPECT_TRUE(same(w.lowestIndex, merged.lowestIndex));
  EXPECT_TRUE(same(CurvilinearMedium::boundOf(merged), whole.deflectionBound(1)));
}

} // namespace

TEST(CurvilinearPiece, StretchedRectilinearPiecesAreTheWholeBitForBit) {
  expectPiecesMatch(false);
}

TEST(CurvilinearPiece, WarpedPiecesAreTheWholeBitForBit) {
  expectPiecesMatch(true);
}
