#include "schlieren/medium/SolidBodies.h"
#include "schlieren/medium/BodyMedium.h"
#include "schlieren/rays/Trace.h"
#include "schlieren/support/Error.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace {

using schlieren::SolidBodies;

// A 40 x 20 x 6 lattice viewed along z, with the nodes `gap(i, j)` leaves
// uncovered (the same in every z layer: a 2D mesh extruded).
std::vector<std::uint8_t> coverage(const std::array<int, 3>& d, bool (*gap)(int, int)) {
  const std::size_t count = std::size_t(d[0]) * std::size_t(d[1]) * std::size_t(d[2]);
  std::vector<std::uint8_t> c(count, schlieren::kCoverageFull);
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i)
        if (gap(i, j)) c[std::size_t(i + d[0] * (j + d[1] * k))] = 0;
  return c;
}

constexpr std::array<int, 3> kDims{40, 20, 6};

bool cylinder(int i, int j) {
  return (i - 12) * (i - 12) + (j - 10) * (j - 10) <= 16;
}
bool step(int i, int j) {
  return i >= 10 && j <= 4;
}
// The corners outside a round outer boundary (radius 19 about the middle, so
// that its gaps reach the lattice's sides along x and y).
bool roundDomain(int i, int j) {
  const double x = (i - 19.5) / 2.0, y = j - 9.5;
  return x * x + y * y > 10.0 * 10.0;
}

} // namespace

// Automatic: an immersed body (touching only the faces the light crosses)
// and a step on the wall (convex outline) are solid; the corners of a round
// domain are gas. All Gaps makes every gap solid, None none.
TEST(SolidBodies, AutomaticTellsBodiesFromTheSpaceAroundARoundDomain) {
  auto classify = [](bool (*gap)(int, int), SolidBodies rule) {
    return schlieren::classifyGaps(kDims, coverage(kDims, gap), rule, 2);
  };
  EXPECT_EQ(classify(cylinder, SolidBodies::Automatic).bodies, 1);
  EXPECT_EQ(classify(step, SolidBodies::Automatic).bodies, 1);
  const auto corners = classify(roundDomain, SolidBodies::Automatic);
  EXPECT_EQ(corners.bodies, 0);
  EXPECT_EQ(corners.gasGaps, 4);
  EXPECT_EQ(classify(roundDomain, SolidBodies::AllGaps).bodies, 4);
  const auto none = classify(cylinder, SolidBodies::None);
  EXPECT_EQ(none.bodies, 0);
  EXPECT_EQ(none.solidNodes, 0u);
  EXPECT_EQ(none.gasGaps, 1);
}

// A ray through the cylinder is stopped there; one beside it crosses the box.
TEST(SolidBodies, RaysAreStoppedInsideABody) {
  schlieren::UniformGrid g;
  g.dims = kDims;
  g.spacing = {0.01, 0.01, 0.01};
  g.origin = {0, 0, 0};
  const auto gaps =
      schlieren::classifyGaps(kDims, coverage(kDims, cylinder), SolidBodies::Automatic, 2);
  std::vector<double> n(g.sampleCount(), 1.0003);
  auto spline = std::make_unique<schlieren::SplineMedium<float>>(g, n.data(), n.size(), 1.0003);
  const schlieren::BodyMedium medium(std::move(spline), schlieren::SolidMask(g, gaps.solid));
  schlieren::TraceSettings ts;
  ts.stepSize = 0.002;
  const auto through =
      schlieren::traceRay(medium, ts, schlieren::Ray{{0.12, 0.10, -1}, {0, 0, 1}, 0});
  EXPECT_EQ(through.status, schlieren::RayStatus::Blocked);
  const auto beside =
      schlieren::traceRay(medium, ts, schlieren::Ray{{0.30, 0.10, -1}, {0, 0, 1}, 0});
  EXPECT_EQ(beside.status, schlieren::RayStatus::Exited);
  // The outline lies where the nodes' occupancy crosses 1/2: half a cell
  // beyond the last solid node (4 cells from the axis).
  EXPECT_TRUE(medium.blocks({0.12 + 0.044, 0.10, 0.02}));
  EXPECT_FALSE(medium.blocks({0.12 + 0.046, 0.10, 0.02}));
}

// A piece's mask placed in the whole lattice (a rank's part of a body)
// blocks and clears as the whole mask does, to the bit, wherever the piece
// holds the nodes around: a ball on 41 x 29 x 21 nodes, the piece from node
// (8, 4, 0) on.
TEST(SolidBodies, PieceMaskPlacedInWholeMatchesTheWhole) {
  schlieren::UniformGrid whole;
  whole.origin = {-0.31, 0.17, -0.05};
  whole.spacing = {0.013, 0.011, 0.017};
  whole.dims = {41, 29, 21};
  std::vector<std::uint8_t> solid(whole.sampleCount(), 0);
  const schlieren::Lattice nodes(whole.dims);
  for (std::size_t q = 0; q < solid.size(); ++q) {
    const auto ijk = nodes.ijk(q);
    const double dx = double(ijk[0]) - 22.3, dy = double(ijk[1]) - 14.6, dz = double(ijk[2]) - 9.1;
    solid[q] = dx * dx + dy * dy + dz * dz < 49 ? schlieren::kCoverageFull : 0;
  }
  const std::array<int, 3> offset{8, 4, 0}, dims{33, 25, 21};
  std::vector<std::uint8_t> part;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
        part.push_back(solid[nodes.index(std::size_t(i + offset[0]), std::size_t(j + offset[1]),
                                         std::size_t(k + offset[2]))]);
  schlieren::UniformGrid grid = whole;
  grid.dims = dims;
  grid.origin = {whole.origin.x + offset[0] * whole.spacing.x,
                 whole.origin.y + offset[1] * whole.spacing.y,
                 whole.origin.z + offset[2] * whole.spacing.z};
  const schlieren::SolidMask all(whole, solid);
  schlieren::SolidMask piece(grid, part);
  piece.placeInWhole(whole, offset);
  int differ = 0, blocked = 0;
  for (int s = 0; s < 4000; ++s) {
    // Points inside the piece, a node or more from its low faces.
    const double u[3] = {9 + 30.0 * std::fmod(s * 0.618034, 1.0),
                         5 + 22.0 * std::fmod(s * 0.414214, 1.0),
                         19.0 * std::fmod(s * 0.732051, 1.0)};
    const schlieren::Vec3 p{whole.origin.x + u[0] * whole.spacing.x,
                            whole.origin.y + u[1] * whole.spacing.y,
                            whole.origin.z + u[2] * whole.spacing.z};
    const schlieren::Vec3 dir = schlieren::normalize(schlieren::Vec3{-1.0, 0.3, 0.2});
    blocked += all.blocks(p) ? 1 : 0;
    if (all.blocks(p) != piece.blocks(p)) ++differ;
    const double a = all.clearDistance(p, dir), b = piece.clearDistance(p, dir);
    // The whole's run may reach past the piece's low x face (INFINITY there).
    if (!(a == b || (std::isinf(b) && p.x + a * dir.x < grid.origin.x))) ++differ;
  }
  EXPECT_GT(blocked, 100);
  EXPECT_EQ(differ, 0);
  // A piece that does not start on a brick is refused.
  schlieren::SolidMask odd(grid, part);
  EXPECT_THROW(odd.placeInWhole(whole, {6, 4, 0}), schlieren::InvalidInput);
}

// A step whose walls lie on nodes (i = 10, j = 4): those nodes are partly
// covered, and half solid, so the outline runs along the walls and keeps the
// corner square; the step's inner nodes are solid, the flow's are not.
TEST(SolidBodies, WallNodesAreHalfSolidSoTheOutlineRunsThroughThem) {
  std::vector<std::uint8_t> c = coverage(kDims, [](int i, int j) { return i > 10 && j < 4; });
  const schlieren::Lattice nodes(kDims);
  for (std::size_t q = 0; q < c.size(); ++q) {
    const auto ijk = nodes.ijk(q);
    if ((ijk[0] == 10 && ijk[1] <= 4) || (ijk[1] == 4 && ijk[0] >= 10))
      c[q] = schlieren::kCoverageFull / 2;
  }
  const auto gaps = schlieren::classifyGaps(kDims, c, SolidBodies::Automatic, 2);
  ASSERT_EQ(gaps.bodies, 1);
  EXPECT_EQ(gaps.solid[nodes.index(10, 2, 3)], schlieren::kCoverageFull / 2);
  EXPECT_EQ(gaps.solid[nodes.index(20, 4, 3)], schlieren::kCoverageFull / 2);
  EXPECT_EQ(gaps.solid[nodes.index(20, 2, 3)], schlieren::kCoverageFull);
  EXPECT_EQ(gaps.solid[nodes.index(5, 2, 3)], 0);
  EXPECT_EQ(gaps.solid[nodes.index(10, 5, 3)], 0);
  schlieren::UniformGrid g;
  g.dims = kDims;
  g.spacing = {1, 1, 1};
  g.origin = {0, 0, 0};
  const schlieren::SolidMask mask(g, gaps.solid);
  const double e = 0.01;
  for (double z : {0.5, 2.3, 4.9}) {
    EXPECT_FALSE(mask.blocks({10 - e, 2, z}));    // before the front wall
    EXPECT_TRUE(mask.blocks({10 + e, 2, z}));     // behind it
    EXPECT_FALSE(mask.blocks({20, 4 + e, z}));    // above the top wall
    EXPECT_TRUE(mask.blocks({20, 4 - e, z}));     // below it
    EXPECT_TRUE(mask.blocks({10 + e, 4 - e, z})); // the corner kept square
    EXPECT_FALSE(mask.blocks({10 - e, 4 + e, z}));
  }
}
