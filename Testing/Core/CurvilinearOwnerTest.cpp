// Ownership of a warped grid's pieces by logical cells: every rank that
// locates a point names the same owner, the one whose owned cells hold it
// in the whole grid, cut faces included; and a fresh ray is started by
// exactly one rank, the owner of the first march point in the grid, also
// where it meets the box outside the grid's curved faces; a point outside
// the grid past its holder's piece goes to a rank whose owned box holds it,
// which keeps it (no ray goes back and forth); and a rank that keeps a
// point without a search (where only its own cells reach) decides as the
// search would.
#include "schlieren/rays/CurvilinearOwner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

using namespace schlieren;

namespace {

struct Grid {
  std::array<int, 3> dims;
  std::vector<double> points, n;
};

// Warped so that the pieces are not boxes and the faces (k = 0 and the
// last k among them) are curved.
Grid warpedGrid() {
  Grid g;
  g.dims = {112, 30, 28};
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const double u = double(i) / (g.dims[0] - 1), v = double(j) / (g.dims[1] - 1),
                     w = double(k) / (g.dims[2] - 1);
        const double x = 0.5 * u + 0.01 * std::sin(5 * v), y = 0.15 * v + 0.006 * std::sin(3 * u),
                     z = 0.14 * w + 0.008 * std::sin(6 * u) * std::cos(2 * v);
        g.points.insert(g.points.end(), {x, y, z});
        const double r2 =
            (x - 0.24) * (x - 0.24) + (y - 0.08) * (y - 0.08) + (z - 0.07) * (z - 0.07);
        g.n.push_back(1.0003 + 2e-4 * std::exp(-r2 / 0.002));
      }
  return g;
}

// The whole grid cut into `ranks` pieces (splitPieces), each with
// CurvilinearFrame::kGhosts ghost layers and its owner.
struct Pieces {
  Grid g;
  std::unique_ptr<CurvilinearMedium> whole;
  std::vector<PieceExtent> owned;
  std::array<int, 3> cells;
  std::vector<std::unique_ptr<CurvilinearMedium>> media;
  std::vector<std::unique_ptr<CurvilinearOwner>> owners;
  double march = 0;
};

// Each rank's owned points' bounding box.
std::vector<Box> ownedBoxes(const Pieces& p) {
  std::vector<Box> boxes;
  for (const PieceExtent& e : p.owned) {
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int k = e.lo[2]; k <= e.hi[2]; ++k)
      for (int j = e.lo[1]; j <= e.hi[1]; ++j)
        for (int i = e.lo[0]; i <= e.hi[0]; ++i) {
          const std::size_t q =
              (std::size_t(k) * p.g.dims[1] + std::size_t(j)) * p.g.dims[0] + std::size_t(i);
          for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p.g.points[3 * q + std::size_t(a)]);
            hi[a] = std::max(hi[a], p.g.points[3 * q + std::size_t(a)]);
          }
        }
    boxes.push_back({{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}});
  }
  return boxes;
}

Pieces cutInto(int ranks) {
  Pieces p;
  p.g = warpedGrid();
  const Grid& g = p.g;
  p.whole = std::make_unique<CurvilinearMedium>(g.dims, g.points.data(), g.points.size(),
                                                g.n.data(), g.n.size(), 1.0003);
  p.cells = {g.dims[0] - 1, g.dims[1] - 1, g.dims[2] - 1};
  p.owned = splitPieces(p.cells, ranks, 8);
  p.march = 0.5 * 0.14 / 27;
  for (int r = 0; r < ranks; ++r) {
    const PieceExtent e = withGhosts(p.owned[std::size_t(r)], p.cells, CurvilinearFrame::kGhosts);
    std::array<int, 3> dims;
    for (int a = 0; a < 3; ++a)
      dims[std::size_t(a)] = e.hi[a] - e.lo[a] + 1;
    std::vector<double> pts, n;
    for (int k = e.lo[2]; k <= e.hi[2]; ++k)
      for (int j = e.lo[1]; j <= e.hi[1]; ++j)
        for (int i = e.lo[0]; i <= e.hi[0]; ++i) {
          const std::size_t q = (std::size_t(k) * g.dims[1] + j) * g.dims[0] + std::size_t(i);
          pts.insert(pts.end(), g.points.begin() + std::ptrdiff_t(3 * q),
                     g.points.begin() + std::ptrdiff_t(3 * q + 3));
          n.push_back(g.n[q]);
        }
    CurvilinearFrame frame;
    frame.wholeDims = g.dims;
    frame.offset = {e.lo[0], e.lo[1], e.lo[2]};
    frame.wholeBounds = p.whole->bounds();
    p.media.push_back(std::make_unique<CurvilinearMedium>(dims, pts.data(), pts.size(), n.data(),
                                                          n.size(), 1.0003, ExecutionSettings{},
                                                          1e-10, frame));
  }
  for (int r = 0; r < ranks; ++r)
    p.owners.push_back(std::make_unique<CurvilinearOwner>(*p.media[std::size_t(r)], p.owned,
                                                          ownedBoxes(p), p.cells, r, p.march));
  return p;
}

// The rank whose owned cells hold xi (the whole's), as the owners decide.
int expectedOwner(const Pieces& p, const Vec3& xi) {
  std::array<long, 3> c;
  for (int a = 0; a < 3; ++a)
    c[std::size_t(a)] = std::clamp(long(std::floor(xi[a])), 0L, long(p.cells[std::size_t(a)]) - 1);
  return p.owners[0]->ownerOfCell(c);
}

// Whether xi lies within `cells` cells of e's owned cells.
bool near(const PieceExtent& e, const Vec3& xi, int cells) {
  for (int a = 0; a < 3; ++a)
    if (xi[a] < e.lo[a] - cells || xi[a] > e.hi[a] + cells) return false;
  return true;
}

} // namespace

TEST(CurvilinearOwner, EveryRankThatLocatesAPointNamesItsOwner) {
  for (int ranks : {2, 3, 4}) {
    const Pieces p = cutInto(ranks);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    int onCuts = 0;
    for (int t = 0; t < 3000; ++t) {
      Vec3 xi{u(rng) * (p.g.dims[0] - 1), u(rng) * (p.g.dims[1] - 1), u(rng) * (p.g.dims[2] - 1)};
      // A third of the points on a cut face of some piece.
      if (t % 3 == 0) {
        const PieceExtent& e = p.owned[std::size_t(t / 3) % p.owned.size()];
        if (e.lo[0] > 0) xi.x = e.lo[0], ++onCuts;
      }
      const Vec3 q = p.whole->worldFromLogical(xi);
      Vec3 at;
      if (!p.whole->locate(q, at)) continue;
      const int want = expectedOwner(p, at);
      ASSERT_GE(want, 0);
      int claims = 0;
      for (int r = 0; r < ranks; ++r) {
        const int o = p.owners[std::size_t(r)]->owner(q);
        claims += o == r;
        // Within a long step of its owned cells a piece locates as the whole
        // does (where a ray it holds may go); farther into its ghosts it
        // may not, but never takes another's point for its own.
        if (near(p.owned[std::size_t(r)], at, 8)) {
          ASSERT_EQ(o, want) << ranks << " ranks, rank " << r << ", xi " << xi.x;
        }
      }
      ASSERT_EQ(claims, 1) << ranks << " ranks, xi " << xi.x;
    }
    EXPECT_GT(onCuts, 100);
    EXPECT_EQ(p.owners[0]->owner(Vec3{NAN, 0, 0}), -1);
  }
}

TEST(CurvilinearOwner, ExactlyOneRankStartsEachRayWhereItFirstMeetsTheGrid) {
  for (int ranks : {2, 3, 4}) {
    const Pieces p = cutInto(ranks);
    const Box box = p.whole->bounds();
    // Rays along +z and tilted, from below the box: the curved k = 0 face
    // leaves many entry points outside the grid, and some rays miss it.
    RayBatch rays;
    const int n = 60;
    rays.resize(std::size_t(n * n));
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < n; ++a) {
        const double x = box.lo.x - 0.02 + (box.hi.x - box.lo.x + 0.04) * a / (n - 1);
        const double y = box.lo.y - 0.01 + (box.hi.y - box.lo.y + 0.02) * b / (n - 1);
        const Vec3 w = normalize(Vec3{0.3 * (a % 3 - 1), 0.2 * (b % 2), 1.0});
        rays.set(std::size_t(b * n + a), Ray{{x, y, box.lo.z - 0.05}, w, 0.0});
      }
    std::vector<std::vector<double>> first;
    for (int r = 0; r < ranks; ++r)
      first.push_back(p.owners[std::size_t(r)]->firstContacts(rays, box, ranks));
    int outside = 0, missed = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      double least = INFINITY;
      for (int r = 0; r < ranks; ++r)
        least = std::min(least, first[std::size_t(r)][i]);
      int claims = 0;
      for (int r = 0; r < ranks; ++r)
        claims += first[std::size_t(r)][i] == least && std::isfinite(least);
      // The whole grid's first march point and its owner.
      const Ray ray = rays.get(i);
      double t0, t1;
      int want = -1;
      if (intersectBox(box, ray.r, ray.w, t0, t1) && t1 > 0) {
        const Vec3 entry = ray.r + std::max(t0, 0.0) * ray.w;
        Vec3 xi;
        outside += !p.whole->locate(entry, xi);
        for (long k = 0; double(k) * p.march <= t1 - std::max(t0, 0.0); ++k)
          if (p.whole->locate(entry + (double(k) * p.march) * ray.w, xi)) {
            want = expectedOwner(p, xi);
            ASSERT_EQ(least, double(k) * ranks + want) << "ray " << i;
            break;
          }
      }
      if (want < 0) {
        ++missed;
        ASSERT_TRUE(std::isinf(least)) << "ray " << i;
      } else {
        ASSERT_EQ(claims, 1) << "ray " << i;
      }
    }
    EXPECT_GT(outside, 200);
    EXPECT_GT(missed, 50);
  }
}

TEST(CurvilinearOwner, APointOutsideTheGridGoesWhereItsRankCanTellAndStaysThere) {
  for (int ranks : {2, 3, 4}) {
    const Pieces p = cutInto(ranks);
    const std::vector<Box> boxes = ownedBoxes(p);
    const Box box = p.whole->bounds();
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    int outside = 0, passed = 0;
    for (int t = 0; t < 20000; ++t) {
      const Vec3 q{box.lo.x + u(rng) * (box.hi.x - box.lo.x),
                   box.lo.y + u(rng) * (box.hi.y - box.lo.y),
                   box.lo.z + u(rng) * (box.hi.z - box.lo.z)};
      Vec3 xi;
      if (p.whole->locate(q, xi)) continue;
      ++outside;
      for (int r = 0; r < ranks; ++r) {
        const int o = p.owners[std::size_t(r)]->owner(q);
        if (p.media[std::size_t(r)]->bounds().contains(q)) {
          // Within its piece's bounds the holder keeps it.
          ASSERT_EQ(o, PieceOwnership::kHolderKeeps) << ranks << " ranks, rank " << r;
          continue;
        }
        if (o == PieceOwnership::kHolderKeeps) {
          // In no rank's owned box.
          for (const Box& b : boxes)
            ASSERT_FALSE(b.contains(q)) << ranks << " ranks, rank " << r;
          continue;
        }
        // The first rank whose owned box holds it, which keeps it.
        ++passed;
        ASSERT_TRUE(boxes[std::size_t(o)].contains(q));
        for (int s = 0; s < o; ++s)
          ASSERT_FALSE(boxes[std::size_t(s)].contains(q));
        ASSERT_EQ(p.owners[std::size_t(o)]->owner(q), PieceOwnership::kHolderKeeps);
      }
    }
    EXPECT_GT(outside, 500) << ranks << " ranks";
    EXPECT_GT(passed, 100) << ranks << " ranks";
  }
}

TEST(CurvilinearOwner, KeepingAPointWithoutASearchDecidesAsTheSearch) {
  for (int ranks : {2, 3, 4}) {
    const Pieces p = cutInto(ranks);
    const Box box = p.whole->bounds();
    // Each piece's flags, as its owner holds them: where they say 0, keeps()
    // answers without a search.
    std::vector<std::vector<std::uint8_t>> foreign;
    for (int r = 0; r < ranks; ++r) {
      const PieceExtent& e = p.owned[std::size_t(r)];
      foreign.push_back(p.media[std::size_t(r)]->binsReachedOutside({e.lo[0], e.lo[1], e.lo[2]},
                                                                    {e.hi[0], e.hi[1], e.hi[2]}));
      EXPECT_EQ(p.owners[std::size_t(r)]->binsKeptWithoutSearch(),
                std::size_t(std::count(foreign.back().begin(), foreign.back().end(), 0)));
    }
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<int> quick(std::size_t(ranks), 0), inBounds(std::size_t(ranks), 0);
    for (int t = 0; t < 6000; ++t) {
      // Points over the box (inside and outside the grid) and, half of
      // them, within a cell of a cut's image (splitPieces cuts this grid
      // along i), where ghost cells meet owned ones.
      Vec3 q{box.lo.x + u(rng) * (box.hi.x - box.lo.x), box.lo.y + u(rng) * (box.hi.y - box.lo.y),
             box.lo.z + u(rng) * (box.hi.z - box.lo.z)};
      if (t % 2 == 0) {
        const double cut = double(p.owned[1 + std::size_t(t / 2) % (p.owned.size() - 1)].lo[0]);
        q = p.whole->worldFromLogical(
            {cut + 2.0 * (u(rng) - 0.5), u(rng) * p.cells[1], u(rng) * p.cells[2]});
      }
      for (int r = 0; r < ranks; ++r) {
        const CurvilinearOwner& o = *p.owners[std::size_t(r)];
        const CurvilinearMedium& m = *p.media[std::size_t(r)];
        const int searched = o.owner(q);
        ASSERT_EQ(o.keeps(q, r), searched == r || searched == PieceOwnership::kHolderKeeps)
            << ranks << " ranks, rank " << r << ", point " << t;
        if (m.bounds().contains(q)) {
          ++inBounds[std::size_t(r)];
          quick[std::size_t(r)] += !foreign[std::size_t(r)][m.binOf(q)];
        }
      }
    }
    // Every cell no rank's shortcut may claim: on each piece, points of each
    // cell outside its owned ones (past a cut too, where lookups read the
    // edge's taps) lie in bins flagged as reached. Bins of about 2 cells
    // cannot tell a box that misses a sliver of a cell (a window one tap off).
    for (int r = 0; r < ranks; ++r) {
      const PieceExtent& e = p.owned[std::size_t(r)];
      const CurvilinearMedium& m = *p.media[std::size_t(r)];
      const PieceExtent g = withGhosts(e, p.cells, CurvilinearFrame::kGhosts);
      int checked = 0;
      for (int k = std::max(g.lo[2] - 1, 0); k < std::min(g.hi[2] + 1, p.cells[2]); ++k)
        for (int j = std::max(g.lo[1] - 1, 0); j < std::min(g.hi[1] + 1, p.cells[1]); ++j)
          for (int i = std::max(g.lo[0] - 1, 0); i < std::min(g.hi[0] + 1, p.cells[0]); ++i) {
            if (i >= e.lo[0] && i < e.hi[0] && j >= e.lo[1] && j < e.hi[1] && k >= e.lo[2] &&
                k < e.hi[2])
              continue;
            for (int c = 0; c < 9; ++c) {
              const Vec3 f = c == 8 ? Vec3{0.5, 0.5, 0.5}
                                    : Vec3{c & 1 ? 0.999 : 0.001, c & 2 ? 0.999 : 0.001,
                                           c & 4 ? 0.999 : 0.001};
              const Vec3 x = m.worldFromLogical({i + f.x, j + f.y, k + f.z});
              if (!m.bounds().contains(x)) continue;
              ASSERT_EQ(foreign[std::size_t(r)][m.binOf(x)], 1)
                  << ranks << " ranks, rank " << r << ", cell " << i << " " << j << " " << k;
              ++checked;
            }
          }
      EXPECT_GT(checked, 1000) << ranks << " ranks, rank " << r;
    }
    // The shortcut covers a share of what lies in a piece's bounds (9 % for
    // the middle ones of 4, whose ghosts span the rest of this small grid,
    // with half the points at the cuts), never all of it.
    for (int r = 0; r < ranks; ++r) {
      EXPECT_GT(20 * quick[std::size_t(r)], inBounds[std::size_t(r)])
          << ranks << " ranks, rank " << r;
      EXPECT_LT(quick[std::size_t(r)], inBounds[std::size_t(r)]) << ranks << " ranks, rank " << r;
    }
  }
}
