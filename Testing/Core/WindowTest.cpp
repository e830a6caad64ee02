// The image window: a window reproduces the corresponding pixels of the full
// film, because light is launched wherever it can land in it (the window grown
// by the largest displacement, within the medium's projection). The bound is
// checked against displacements measured by tracing, and a fixed margin is
// shown to miss light.
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/LevelMedium.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/support/Constants.h"

#include "ColumnLanding.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace schlieren;
using schlierentest::landings;
using schlierentest::Traced;

namespace {

using schlieren::kPi;

// A diverging Gaussian lens, n = 1 + A exp(-|r|^2 / (2 s^2)) with Phi0 = A
// sqrt(2 pi) s = -2.8 um, on 65^3 points over an 8 mm cube: at 0.3 m it pushes
// light outwards by up to 4 pixels of the 64 x 64 film (0.5 mm).
struct Lens {
  UniformGrid grid;
  std::vector<double> n;
  double s = 1e-3, A = -2.8e-6 / (std::sqrt(2 * kPi) * 1e-3);
  Lens() {
    grid.dims = {65, 65, 65};
    grid.spacing = {0.125e-3, 0.125e-3, 0.125e-3};
    grid.origin = {-4e-3, -4e-3, -4e-3};
    n = schlieren::testing::sampleOn(
        grid, [&](const Vec3& p) { return 1.0 + A * std::exp(-dot(p, p) / (2 * s * s)); });
  }
};

ShadowgraphConfig film(int w, int h, std::array<double, 4> window) {
  return schlierentest::windowFilm(w, h, window, 0.5 * 0.125e-3);
}

// Pixels [i0, i0 + 16) x [j0, j0 + 16) of the full 64 x 64 film over the
// volume's projection, rendered as a 16 x 16 window of the same pixels.
struct Comparison {
  double worst = 0;
  std::size_t vertices = 0;
  std::array<double, 4> launched{};
};
template <class M>
Comparison windowAgainstFull(const M& medium, double maxDisplacement, int i0, int j0,
                             bool negativeDirection = false) {
  ShadowgraphConfig whole = film(64, 64, {});
  whole.negativeDirection = negativeDirection;
  const ShadowgraphImage full = renderShadowgraph(medium, whole);
  const double du = full.spacing[0], dv = full.spacing[1];
  const double u0 = full.origin[0] - 0.5 * du, v0 = full.origin[1] - 0.5 * dv;
  ShadowgraphConfig c =
      film(16, 16, {u0 + i0 * du, v0 + j0 * dv, u0 + (i0 + 16) * du, v0 + (j0 + 16) * dv});
  c.maxDisplacement = maxDisplacement;
  c.negativeDirection = negativeDirection;
  const ShadowgraphImage part = renderShadowgraph(medium, c);
  Comparison out;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i)
      out.worst =
          std::max(out.worst, std::fabs(part.irradiance[std::size_t(j * 16 + i)] -
                                        full.irradiance[std::size_t((j0 + j) * 64 + i0 + i)]));
  out.vertices = part.vertices;
  out.launched = part.launched;
  return out;
}

} // namespace

TEST(Window, ReproducesTheFullFilmsPixels) {
  const Lens lens;
  const SplineMedium<double> medium(lens.grid, lens.n.data(), lens.n.size(), 1.0);
  // Beside the lens, where light bent out of it lands: u in [1, 3] mm, which
  // light launched from u = 0.63 mm on reaches (the 2-pixel margin starts at
  // 0.75 mm).
  const Comparison bounded = windowAgainstFull(medium, NAN, 40, 24);
  const Comparison whole = windowAgainstFull(medium, INFINITY, 40, 24);
  const Comparison fixed = windowAgainstFull(medium, 0.0, 40, 24);
  std::cout << "[Window] 16 x 16 of 64 x 64 pixels beside the lens: largest difference from "
               "the full film "
            << bounded.worst << " launching over the bound (" << bounded.vertices << " vertices, u "
            << bounded.launched[0] << " .. " << bounded.launched[2] << " m), " << whole.worst
            << " over the whole projection (" << whole.vertices << " vertices), " << fixed.worst
            << " with the 2-pixel margin alone (" << fixed.vertices << " vertices)\n";
  // The meshes differ, so the pixels agree to the beams' discretisation; over
  // the whole projection the mesh is the full film's.
  EXPECT_LT(bounded.worst, 2e-3);
  EXPECT_LT(whole.worst, 1e-12);
  EXPECT_LT(bounded.vertices, whole.vertices);
  // Light bent in from outside the window is missed without the bound.
  EXPECT_GT(fixed.worst, 0.05);
  // Over the lens's centre too.
  EXPECT_LT(windowAgainstFull(medium, NAN, 24, 24).worst, 2e-3);
}

TEST(Window, DisplacementBoundHoldsForTracedRays) {
  const Lens lens;
  const SplineMedium<double> medium(lens.grid, lens.n.data(), lens.n.size(), 1.0);
  const double depth = 8e-3, L = 0.3;
  const double bound = displacementBound(medium.deflectionBound(2), depth, L);
  TraceSettings ts;
  ts.stepSize = 0.5 * 0.125e-3;
  double largest = 0;
  for (int j = 0; j <= 40; ++j)
    for (int i = 0; i <= 40; ++i) {
      const Vec3 start{-4e-3 + 8e-3 * i / 40, -4e-3 + 8e-3 * j / 40, -4e-3};
      const TraceResult r = traceRay(medium, ts, Ray{start, {0, 0, 1}, 0});
      const double t = (L - r.ray.r.z) / r.ray.w.z;
      largest = std::max(largest, std::hypot(r.ray.r.x + t * r.ray.w.x - start.x,
                                             r.ray.r.y + t * r.ray.w.y - start.y));
    }
  std::cout << "[Window] deflection bound " << medium.deflectionBound(2)
            << " rad; displacement at 0.3 m: largest traced " << largest << " m, bound " << bound
            << " m\n";
  EXPECT_GT(largest, 3e-4); // the lens does bend light by several pixels
  EXPECT_LT(largest, bound);
  EXPECT_LT(bound, 3 * largest); // and the bound is not vacuous
  // No bound without a gradient bound, or for deflections past small angles.
  EXPECT_TRUE(std::isinf(displacementBound(INFINITY, depth, L)));
  EXPECT_TRUE(std::isinf(displacementBound(0.3, depth, L)));
  EXPECT_EQ(displacementBound(0.0, depth, L), 0.0);
}

TEST(Window, LaunchWindowCoversWhatCanLandInIt) {
  ImageLayout l;
  l.axes = {0, 1};
  l.window = {1e-3, -1e-3, 3e-3, 1e-3};
  l.spacing = {1e-4, 1e-4};
  const Box box{{-4e-3, -4e-3, -4e-3}, {4e-3, 4e-3, 4e-3}};
  // No displacement: the window and the margin.
  std::array<double, 4> r = launchWindow(box, l, 0.0, 2.0);
  EXPECT_NEAR(r[0], 0.8e-3, 1e-15);
  EXPECT_NEAR(r[2], 3.2e-3, 1e-15);
  // 2 mm: grown within the projection (u up to 4 mm, not 5).
  r = launchWindow(box, l, 2e-3, 0.0);
  EXPECT_NEAR(r[0], -1e-3, 1e-15);
  EXPECT_NEAR(r[1], -3e-3, 1e-15);
  EXPECT_NEAR(r[2], 4e-3, 1e-15);
  EXPECT_NEAR(r[3], 3e-3, 1e-15);
  // Unbounded: the whole projection and the window.
  r = launchWindow(box, l, INFINITY, 0.0);
  EXPECT_EQ(r, (std::array<double, 4>{-4e-3, -4e-3, 4e-3, 4e-3}));
  // A window off the volume's projection by more than the displacement: only itself.
  l.window = {10e-3, 0, 11e-3, 1e-3};
  r = launchWindow(box, l, 1e-3, 0.0);
  EXPECT_EQ(r, l.window);
}

namespace {

// Where rays launched along +z from a lattice over the lens's projection land
// on the plane z = L, and the tile each was launched from.
template <class M>
std::vector<Traced> traceLattice(const M& medium, const DeflectionColumns& cols, double L, int n) {
  return schlierentest::traceLattice(medium, cols, L, n, {-4e-3, -4e-3, -4e-3}, {4e-3, 4e-3, 0},
                                     0.5 * 0.125e-3);
}

} // namespace

TEST(Window, ColumnBoundsHoldForTracedRays) {
  const Lens lens;
  const SplineMedium<double> medium(lens.grid, lens.n.data(), lens.n.size(), 1.0);
  const DeflectionColumns cols = medium.deflectionColumns(2);
  ASSERT_EQ(cols.uv, (std::array<int, 2>{0, 1}));
  ASSERT_GT(cols.tiles[0] * cols.tiles[1], 16);
  const double depth = 8e-3;
  const double whole = displacementBound(medium.deflectionBound(2), depth, 0.3);
  // The focus plane behind the volume, on its mid-plane (a schlieren camera's
  // default) and in front of it (a virtual image).
  for (double L : {0.3, 0.0, -0.2}) {
    const std::vector<double> reach = columnDisplacements(cols, L);
    const auto [largest, worstRatio] = landings(traceLattice(medium, cols, L, 64), reach);
    const double most = *std::max_element(reach.begin(), reach.end());
    std::cout << "[Window] focus plane at " << L << " m: largest traced displacement " << largest
              << " m, largest column bound " << most << " m (the whole volume's at 0.3 m " << whole
              << " m); worst traced / bound " << worstRatio << "\n";
    EXPECT_LE(worstRatio, 1.0); // every ray within its own column's bound
    EXPECT_GT(largest, L == 0.0 ? 0.0 : 1e-4);
    // And along each axis and sign within its column's bound that way.
    const std::vector<std::array<double, 4>> side = columnSideDisplacements(cols, L);
    EXPECT_LE(schlierentest::worstSideRatio(traceLattice(medium, cols, L, 64), side), 1.0);
    if (L == 0.3) {
      // Each cell's own gradient bounds its layer (its taps' differences
      // would allow 1.48 times the largest traced).
      EXPECT_LT(most, 1.25 * largest);
      EXPECT_LE(most, whole);
      // The corner columns, 5.6 sigma from the lens's centre, bend by far less.
      EXPECT_LT(reach[0], 0.05 * most);
    }
    if (L == 0.0) {
      EXPECT_LT(most, 0.2 * whole); // the lever is half the depth at most
    }
  }
  // No bound where n may reach 0.
  DeflectionColumns broken = cols;
  broken.lowestIndex = 0;
  EXPECT_TRUE(std::isinf(columnDisplacements(broken, 0.3)[0]));
}

TEST(Window, GridGradientColumnBoundsHoldForTracedRays) {
  // The stored gradient's own cubic, bounded cell by cell as the spline's.
  const Lens lens;
  const SplineMedium<double> medium(lens.grid, lens.n.data(), lens.n.size(), 1.0,
                                    GradientMethod::GridGradient);
  const DeflectionColumns cols = medium.deflectionColumns(2);
  const std::vector<double> reach = columnDisplacements(cols, 0.3);
  const auto [largest, worstRatio] = landings(traceLattice(medium, cols, 0.3, 64), reach);
  const double most = *std::max_element(reach.begin(), reach.end());
  std::cout << "[Window] grid gradient: largest traced displacement " << largest
            << " m, largest column bound " << most << " m; worst traced / bound " << worstRatio
            << "\n";
  EXPECT_LE(worstRatio, 1.0);
  EXPECT_GT(largest, 1e-4);
  EXPECT_LT(most, 1.25 * largest); // the stored taps' own bound: 1.44
  EXPECT_LE(schlierentest::worstSideRatio(traceLattice(medium, cols, 0.3, 64),
                                          columnSideDisplacements(cols, 0.3)),
            1.0);
}

TEST(Window, LaunchesOnlyWhereLightCanReachTheWindow) {
  const Lens lens;
  const SplineMedium<double> medium(lens.grid, lens.n.data(), lens.n.size(), 1.0);
  const double whole = displacementBound(medium.deflectionBound(2), 8e-3, 0.3);
  const DeflectionColumns cols = medium.deflectionColumns(2);
  const std::vector<Traced> rays = traceLattice(medium, cols, 0.3, 160);
  // Beside the lens (u 1 .. 3 mm) and in a corner of the film (u, v 2 .. 4 mm).
  for (const std::array<int, 2> at : {std::array<int, 2>{40, 24}, std::array<int, 2>{48, 48}}) {
    const Comparison columns = windowAgainstFull(medium, NAN, at[0], at[1]);
    const Comparison global = windowAgainstFull(medium, whole, at[0], at[1]);
    std::cout << "[Window] window at pixel " << at[0] << ", " << at[1] << ": " << columns.vertices
              << " vertices from the columns' bounds (largest difference from the full film "
              << columns.worst << "), " << global.vertices << " from the whole volume's ("
              << global.worst << ")\n";
    EXPECT_LT(columns.worst, 2e-3);
    EXPECT_LT(columns.vertices, global.vertices);
    // Every traced ray that lands in the window was launched in the rectangle.
    const double du = 8e-3 / 64;
    const std::array<double, 4> w{-4e-3 + at[0] * du, -4e-3 + at[1] * du, -4e-3 + (at[0] + 16) * du,
                                  -4e-3 + (at[1] + 16) * du};
    // Without the aperture margin too: the bound alone holds that light.
    const std::array<double, 4> bare = columnLaunchWindow(
        cols, medium.bounds(), imageLayout(medium.bounds(), film(16, 16, w)), 0.0);
    const auto [landed, outside, strays, stray] =
        schlierentest::landIn(rays, w, {columns.launched, bare});
    EXPECT_EQ(strays, 0u) << "launched at " << stray.u0 << ", " << stray.v0 << ", landed at "
                          << stray.u << ", " << stray.v;
    EXPECT_GT(landed, 500u);
    if (at[0] == 40) {
      EXPECT_GT(outside, 50u); // light bent in from beside the window
    }
  }
}

namespace {

// n rising along +x only, a smoothed step across the middle within a slab of
// z: every ray bends towards +x, by up to 0.47 mm (4 pixels) at 0.3 m, and
// none along y.
struct Ramp {
  UniformGrid grid;
  std::vector<double> n;
  double s = 1e-3, A = 1.1e-3;
  Ramp() {
    grid = Lens().grid;
    n = schlieren::testing::sampleOn(grid, [&](const Vec3& p) {
      return 1.0 + A * 0.5 * (1 + std::erf(p.x / s)) * std::exp(-p.z * p.z / (2 * s * s));
    });
  }
};

std::array<double, 4> windowAt(int i0, int j0) {
  const double du = 8e-3 / 64;
  return {-4e-3 + i0 * du, -4e-3 + j0 * du, -4e-3 + (i0 + 16) * du, -4e-3 + (j0 + 16) * du};
}

} // namespace

TEST(Window, OneSignedDeflectionBoundsEachSide) {
  const Ramp ramp;
  const SplineMedium<double> medium(ramp.grid, ramp.n.data(), ramp.n.size(), 1.0);
  const DeflectionColumns cols = medium.deflectionColumns(2);
  ASSERT_EQ(cols.riseU.size(), cols.across.size());
  for (double L : {0.3, 0.0, -0.2}) {
    const std::vector<std::array<double, 4>> side = columnSideDisplacements(cols, L);
    const std::vector<Traced> rays = traceLattice(medium, cols, L, 64);
    const double worst = schlierentest::worstSideRatio(rays, side);
    const std::array<double, 4> most = schlierentest::largestSides(side);
    const std::vector<double> any = columnDisplacements(cols, L);
    const double unsignedMost = *std::max_element(any.begin(), any.end());
    std::cout << "[Window] step, focus plane at " << L
              << " m: largest bound towards -u, -v, +u, +v " << most[0] << ", " << most[1] << ", "
              << most[2] << ", " << most[3] << " m (unsigned " << unsignedMost
              << " m); worst traced / bound " << worst << "\n";
    EXPECT_LE(worst, 1.0); // every ray within its column's bound on each side
    // Along y nothing bends; along x light bends only towards +x, which
    // behind the focus plane (a virtual image) lands towards -x.
    EXPECT_LT(std::max(most[1], most[3]), 0.05 * unsignedMost);
    if (L == 0.3) {
      EXPECT_LT(most[0], 0.05 * most[2]);
    }
    if (L == -0.2) {
      EXPECT_LT(most[2], 0.05 * most[0]);
    }
    EXPECT_GT(std::max(most[0], most[2]), 0.5 * unsignedMost);
  }
  // The film: a window whose right edge lies on the step (light from its
  // right bends away) and one whose left edge does (light bent in from the
  // left), both ways along z.
  DeflectionColumns bare = cols;
  bare.riseU.clear(); // the unsigned bound alone
  const std::vector<Traced> rays = traceLattice(medium, cols, 0.3, 160);
  for (const std::array<int, 2> at : {std::array<int, 2>{20, 24}, std::array<int, 2>{32, 24}}) {
    const Comparison c = windowAgainstFull(medium, NAN, at[0], at[1]);
    const Comparison back = windowAgainstFull(medium, NAN, at[0], at[1], true);
    const std::array<double, 4> w = windowAt(at[0], at[1]);
    const ImageLayout layout = imageLayout(medium.bounds(), film(16, 16, w));
    const std::array<double, 4> sided = columnLaunchWindow(cols, medium.bounds(), layout, 0.0),
                                whole = columnLaunchWindow(bare, medium.bounds(), layout, 0.0);
    const auto [landed, outside, strays, stray] =
        schlierentest::landIn(rays, w, {c.launched, sided});
    std::cout << "[Window] step, window at pixel " << at[0] << ", " << at[1]
              << ": launched beyond it (left, bottom, right, top) " << w[0] - sided[0] << ", "
              << w[1] - sided[1] << ", " << sided[2] - w[2] << ", " << sided[3] - w[3]
              << " m by the signed bounds, " << w[0] - whole[0] << ", " << w[1] - whole[1] << ", "
              << whole[2] - w[2] << ", " << whole[3] - w[3] << " m unsigned; " << c.vertices
              << " vertices; largest difference from the full film " << c.worst << " ("
              << back.worst << " along -z); " << outside << " of " << landed << " rays bent in\n";
    EXPECT_LT(c.worst, 2e-3);
    EXPECT_LT(back.worst, 2e-3);
    EXPECT_EQ(strays, 0u) << "launched at " << stray.u0 << ", " << stray.v0 << ", landed at "
                          << stray.u << ", " << stray.v;
    EXPECT_GT(landed, 500u);
    // Nothing reaches the bottom or top edge from beyond them.
    EXPECT_LT(std::max(w[1] - sided[1], sided[3] - w[3]),
              0.05 * std::min(w[1] - whole[1], whole[3] - w[3]));
    if (at[0] == 20) {
      EXPECT_LT(sided[2] - w[2], 0.05 * (whole[2] - w[2])); // light from the right bends away
    } else {
      EXPECT_GT(outside, 50u); // light bent in from the left
      EXPECT_GT(w[0] - sided[0], 0.9 * (w[0] - whole[0]));
    }
  }
}

namespace {

// The lens on nested levels: 32^3 coarse cells over the cube, level 1 over
// the middle half (2 sigma either way of the centre).
LevelMedium levelLens() {
  const Lens lens;
  LevelHierarchy h;
  h.origin = {-4e-3, -4e-3, -4e-3};
  h.spacing0 = {0.25e-3, 0.25e-3, 0.25e-3};
  h.cells0 = {32, 32, 32};
  const auto box = [&](int level, int lo, int cells) {
    LevelBox b;
    b.lo = {lo, lo, lo};
    b.cells = {cells, cells, cells};
    const Vec3 s = h.spacing(level);
    for (int k = 0; k < cells; ++k)
      for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i) {
          const Vec3 p{h.origin.x + (lo + i + 0.5) * s.x, h.origin.y + (lo + j + 0.5) * s.y,
                       h.origin.z + (lo + k + 0.5) * s.z};
          b.n.push_back(1.0 + lens.A * std::exp(-dot(p, p) / (2 * lens.s * lens.s)));
        }
    return b;
  };
  h.levels = {{box(0, 0, 32)}, {box(1, 16, 32)}};
  return LevelMedium(h, 1.0);
}

} // namespace

TEST(Window, LevelColumnBoundsHoldAndLaunchOnlyWhereLightCanReach) {
  const LevelMedium medium = levelLens();
  const DeflectionColumns cols = medium.deflectionColumns(2);
  ASSERT_EQ(cols.uv, (std::array<int, 2>{0, 1}));
  ASSERT_EQ(cols.tiles, (std::array<int, 2>{32, 32}));
  const double whole = displacementBound(medium.deflectionBound(2), 8e-3, 0.3);
  const std::vector<double> reach = columnDisplacements(cols, 0.3);
  const auto [largest, worstRatio] = landings(traceLattice(medium, cols, 0.3, 64), reach);
  const double most = *std::max_element(reach.begin(), reach.end());
  std::cout << "[Window] levels: largest traced displacement " << largest
            << " m, largest column bound " << most << " m (the whole volume's " << whole
            << " m); worst traced / bound " << worstRatio << "\n";
  EXPECT_LE(worstRatio, 1.0);
  EXPECT_GT(largest, 1e-4);
  EXPECT_LT(most, 3 * largest);
  EXPECT_LE(most, whole * (1 + 1e-6));
  EXPECT_LT(reach[0], 0.05 * most); // a corner column, far from the lens
  // A window in a corner of the film launches fewer beams than the whole
  // volume's bound asks, and makes the full film's pixels.
  const Comparison columns = windowAgainstFull(medium, NAN, 48, 48);
  const Comparison global = windowAgainstFull(medium, whole, 48, 48);
  std::cout << "[Window] levels, window at pixel 48, 48: " << columns.vertices
            << " vertices from the columns' bounds (largest difference from the full film "
            << columns.worst << "), " << global.vertices << " from the whole volume's ("
            << global.worst << ")\n";
  EXPECT_LT(columns.worst, 2e-3);
  EXPECT_LT(columns.vertices, global.vertices);
}
