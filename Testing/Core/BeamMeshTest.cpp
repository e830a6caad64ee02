// The beam mesh tiles its rectangle exactly, and the rasteriser's areas are exact.
#include "schlieren/beams/BeamMesh.h"
#include "schlieren/sensor/Rasterizer.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <random>

using namespace schlieren;

TEST(BeamMesh, TilesTheRectangleWatertight) {
  const double u0 = -0.3, v0 = 0.1, u1 = 0.7, v1 = 0.55, edge = 0.013;
  const BeamMesh m = makeBeamMesh(u0, v0, u1, v1, edge);
  double total = 0, minAngle = 180;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const double a = m.area(t);
    ASSERT_GT(a, 0.0) << "beam " << t << " is not counter-clockwise";
    total += a;
    const auto& q = m.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t p = q[k], r = q[(k + 1) % 3], s = q[(k + 2) % 3];
      edges[{std::min(p, r), std::max(p, r)}]++;
      const double ax = m.u[r] - m.u[p], ay = m.v[r] - m.v[p], bx = m.u[s] - m.u[p],
                   by = m.v[s] - m.v[p];
      const double ang = std::acos((ax * bx + ay * by) / std::hypot(ax, ay) / std::hypot(bx, by));
      minAngle = std::min(minAngle, ang * 180 / kPi);
    }
  }
  EXPECT_NEAR(total / ((u1 - u0) * (v1 - v0)), 1.0, 1e-12);
  // Every edge is shared by two beams, except edges on the rectangle's sides.
  for (const auto& [e, count] : edges) {
    const bool onBoundary = (m.u[e.first] == u0 && m.u[e.second] == u0) ||
                            (m.u[e.first] == u1 && m.u[e.second] == u1) ||
                            (m.v[e.first] == v0 && m.v[e.second] == v0) ||
                            (m.v[e.first] == v1 && m.v[e.second] == v1);
    EXPECT_EQ(count, onBoundary ? 1 : 2);
  }
  EXPECT_GT(minAngle, 25.0); // near-equilateral inside, right triangles at the row ends
  EXPECT_THROW(makeBeamMesh(0, 0, 0, 1, 0.1), InvalidInput);
  EXPECT_THROW(makeBeamMesh(0, 0, 1, 1, 0.0), InvalidInput);
}

// The lattice the map's cubic interpolation reads: rows of equal v whose
// vertices run from u0 to u1, in the order BeamLattice gives.
TEST(BeamMesh, RecordsItsLattice) {
  const double u0 = -0.3, v0 = 0.1, u1 = 0.7, v1 = 0.55;
  const BeamMesh m = makeBeamMesh(u0, v0, u1, v1, 0.013);
  const BeamLattice& l = m.lattice;
  ASSERT_EQ(l.vertices(), m.vertexCount());
  for (std::size_t j = 0; j < l.rows; ++j) {
    const std::size_t first = l.rowStart(j), n = l.rowLength(j);
    EXPECT_EQ(m.u[first], u0);
    EXPECT_EQ(m.u[first + n - 1], u1);
    EXPECT_NEAR(m.v[first], v0 + (v1 - v0) * double(j) / double(l.rows - 1), 1e-15);
    for (std::size_t i = 1; i < n; ++i) {
      EXPECT_EQ(m.v[first + i], m.v[first]);
      EXPECT_GT(m.u[first + i], m.u[first + i - 1]);
    }
  }
}

// A cancel stops the mesh within kBeamMeshPoll vertices: a thin image's mesh
// (here 1.3 x 10^6 beams) took seconds to lay with no poll at all.
TEST(BeamMesh, LayingStopsAtACancel) {
  struct Polls : ProgressObserver {
    bool goOn = true;
    int calls = 0;
    bool report(double) override {
      ++calls;
      return goOn;
    }
  };
  Polls never;
  never.goOn = false;
  BeamMesh part;
  EXPECT_FALSE(layBeamMesh(0, 0, 1, 1, 1.0 / 700, &never, part));
  EXPECT_EQ(never.calls, 1);
  EXPECT_LE(part.vertexCount(), kBeamMeshPoll);
  EXPECT_TRUE(part.triangles.empty());
  Polls always;
  BeamMesh whole;
  ASSERT_TRUE(layBeamMesh(0, 0, 1, 1, 1.0 / 700, &always, whole));
  const BeamMesh plain = makeBeamMesh(0, 0, 1, 1, 1.0 / 700);
  EXPECT_EQ(whole.u, plain.u);
  EXPECT_EQ(whole.v, plain.v);
  EXPECT_EQ(whole.triangles, plain.triangles);
  EXPECT_EQ(std::size_t(always.calls), (whole.vertexCount() - 1) / kBeamMeshPoll +
                                           (whole.triangles.size() - 1) / kBeamMeshPoll);
}

TEST(Rasterizer, OneTriangleInsideSumsToItsPower) {
  PixelGrid g;
  g.width = 20, g.height = 15, g.u0 = -1.0, g.v0 = -0.5, g.du = 0.1, g.dv = 0.1;
  std::vector<double> fb(std::size_t(g.width * g.height), 0.0);
  const Point2 a{-0.83, -0.31}, b{0.71, 0.12}, c{-0.2, 0.93};
  depositBox(g, a, b, c, 2.5, fb.data(), 0, g.height);
  double sum = 0;
  for (double x : fb)
    sum += x;
  EXPECT_NEAR(sum / 2.5, 1.0, 1e-13);
  // A folded (clockwise) triangle deposits the same.
  std::vector<double> fb2(fb.size(), 0.0);
  depositBox(g, a, c, b, 2.5, fb2.data(), 0, g.height);
  for (std::size_t k = 0; k < fb.size(); ++k)
    EXPECT_NEAR(fb[k], fb2[k], 1e-15);
}

TEST(Rasterizer, RandomTrianglesMatchSupersampledAreas) {
  PixelGrid g;
  g.width = 4, g.height = 4, g.u0 = 0, g.v0 = 0, g.du = 1, g.dv = 1;
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> pos(-0.5, 4.5);
  const int S = 600; // supersamples per pixel edge
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Point2 a{pos(gen), pos(gen)}, b{pos(gen), pos(gen)}, c{pos(gen), pos(gen)};
    const double area = std::fabs(signedArea(a, b, c));
    if (area < 0.5) continue;
    std::vector<double> fb(16, 0.0);
    depositBox(g, a, b, c, area, fb.data(), 0, 4); // power = area: pixels get overlap areas
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        int hits = 0;
        for (int y = 0; y < S; ++y)
          for (int x = 0; x < S; ++x) {
            const Point2 p{i + (x + 0.5) / S, j + (y + 0.5) / S};
            const double s0 = signedArea(a, b, p), s1 = signedArea(b, c, p),
                         s2 = signedArea(c, a, p);
            hits += (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
          }
        const double brute = double(hits) / (S * S);
        worst = std::max(worst, std::fabs(fb[std::size_t(j * 4 + i)] - brute));
        EXPECT_NEAR(fb[std::size_t(j * 4 + i)], brute, 5e-3);
        EXPECT_NEAR(overlapArea(a, b, c, i, j, i + 1, j + 1), fb[std::size_t(j * 4 + i)], 1e-13);
      }
  }
  std::cout << "[raster] max |exact - supersampled| pixel overlap " << worst
            << " (600^2 samples)\n";
}
