// The image window on a curvilinear grid: the medium's per-column deflection
// bounds hold every traced ray within its column's bound, and a window
// launches only where light can land in it, matching the full film's pixels.
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/render/Render.h"

#include "ColumnLanding.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

using namespace schlieren;
using schlierentest::Traced;

namespace {

// A polar sector (r 6 .. 14 mm, theta -0.5 .. 0.5 rad, z -4 .. 4 mm, 41^3
// points) holding a diverging lens of radius 2.5 mm at (10, 0, 0) mm, n = 1 -
// 1e-3 (1 - |p - c|^2 / R^2)^4: at 0.3 m it pushes light out by a few pixels.
struct PolarLens {
  std::array<int, 3> dims{41, 41, 41};
  std::vector<double> points, n;
  PolarLens() {
    const double R = 2.5e-3;
    for (int k = 0; k < dims[2]; ++k)
      for (int j = 0; j < dims[1]; ++j)
        for (int i = 0; i < dims[0]; ++i) {
          const double r = 6e-3 + 8e-3 * i / 40, th = -0.5 + 1.0 * j / 40,
                       z = -4e-3 + 8e-3 * k / 40;
          const Vec3 p{r * std::cos(th), r * std::sin(th), z}, d = p - Vec3{10e-3, 0, 0};
          points.insert(points.end(), {p.x, p.y, p.z});
          const double q = dot(d, d) / (R * R);
          n.push_back(q < 1 ? 1.0 - 1e-3 * std::pow(1 - q, 4) : 1.0);
        }
  }
  CurvilinearMedium medium() const {
    return CurvilinearMedium(dims, points.data(), points.size(), n.data(), n.size(), 1.0);
  }
};

ShadowgraphConfig film(int w, int h, std::array<double, 4> window) {
  return schlierentest::windowFilm(w, h, window, 0.1e-3);
}

// Where rays launched along +z from a lattice over the projection land on the
// plane z = L, and the tile each was launched from.
std::vector<Traced> traceLattice(const CurvilinearMedium& medium, const DeflectionColumns& cols,
                                 double L, int n) {
  const Box b = medium.bounds();
  return schlierentest::traceLattice(medium, cols, L, n, b.lo, b.hi, 0.1e-3);
}

// Pixels [i0, i0 + 8) x [j0, j0 + 8) of the full 32 x 32 film over the
// projection, rendered as an 8 x 8 window of the same pixels.
struct Comparison {
  double worst = 0;
  std::size_t vertices = 0, fullVertices = 0;
  std::array<double, 4> window{}, launched{};
};
Comparison windowAgainstFull(const CurvilinearMedium& medium, double maxDisplacement, int i0,
                             int j0) {
  const ShadowgraphImage full = renderShadowgraph(medium, film(32, 32, {}));
  const double du = full.spacing[0], dv = full.spacing[1];
  const double u0 = full.origin[0] - 0.5 * du, v0 = full.origin[1] - 0.5 * dv;
  Comparison out;
  out.window = {u0 + i0 * du, v0 + j0 * dv, u0 + (i0 + 8) * du, v0 + (j0 + 8) * dv};
  ShadowgraphConfig c = film(8, 8, out.window);
  c.maxDisplacement = maxDisplacement;
  const ShadowgraphImage part = renderShadowgraph(medium, c);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i)
      out.worst =
          std::max(out.worst, std::fabs(part.irradiance[std::size_t(j * 8 + i)] -
                                        full.irradiance[std::size_t((j0 + j) * 32 + i0 + i)]));
  out.vertices = part.vertices;
  out.fullVertices = full.vertices;
  out.launched = part.launched;
  return out;
}

// The lens's grid as a front end hands it over: metres from its box's centre.
class PolarInput : public SceneInput {
public:
  explicit PolarInput(const PolarLens& l) : lens_(l) {}
  SampleGrid describe(double) override {
    SampleGrid g;
    g.uniform = false;
    g.dims = lens_.dims;
    const CurvilinearMedium m = lens_.medium();
    const Box b = m.bounds();
    g.centre = {0.5 * (b.lo.x + b.hi.x), 0.5 * (b.lo.y + b.hi.y), 0.5 * (b.lo.z + b.hi.z)};
    for (std::size_t q = 0; q < lens_.points.size(); ++q)
      g.points.push_back(lens_.points[q] - g.centre[q % 3]);
    const Vec3 c{g.centre[0], g.centre[1], g.centre[2]};
    g.bounds = {b.lo - c, b.hi - c};
    g.cellSize = 0.2e-3;
    g.kind = "polar sector";
    return g;
  }
  bool bySlabs() const override { return false; }
  void slab(int, double*, bool) override {}
  std::vector<double> all(std::string&) override { return lens_.n; }
  double valuesPerSample() const override { return 1.0; }

private:
  const PolarLens& lens_;
};

} // namespace

TEST(CurvilinearWindow, ColumnBoundsHoldForTracedRays) {
  const PolarLens lens;
  const CurvilinearMedium medium = lens.medium();
  const DeflectionColumns cols = medium.deflectionColumns(2);
  ASSERT_EQ(cols.uv, (std::array<int, 2>{0, 1}));
  ASSERT_GT(cols.tiles[0] * cols.tiles[1], 16);
  const Box b = medium.bounds();
  const double whole = displacementBound(medium.deflectionBound(2), b.hi.z - b.lo.z, 0.3);
  for (double L : {0.3, 0.0, -0.2}) {
    const std::vector<double> reach = columnDisplacements(cols, L);
    const auto [largest, worstRatio] =
        schlierentest::landings(traceLattice(medium, cols, L, 64), reach);
    const double most = *std::max_element(reach.begin(), reach.end());
    std::cout << "[CurvilinearWindow] focus plane at " << L << " m: largest traced displacement "
              << largest << " m, largest column bound " << most
              << " m (the whole volume's at 0.3 m " << whole << " m); worst traced / bound "
              << worstRatio << "\n";
    EXPECT_LE(worstRatio, 1.0); // every ray within its own column's bound
    if (L == 0.3) {
      EXPECT_GT(largest, 1e-4);     // the lens bends light by pixels
      EXPECT_LT(most, 3 * largest); // not vacuous
      EXPECT_LE(most, whole * (1 + 1e-6));
      EXPECT_LT(whole, 6 * largest);
      EXPECT_EQ(reach[0], 0.0); // a corner column, beyond the lens's support's taps
    }
  }
}

TEST(CurvilinearWindow, LaunchesOnlyWhereLightCanReachTheWindow) {
  const PolarLens lens;
  const CurvilinearMedium medium = lens.medium();
  const DeflectionColumns cols = medium.deflectionColumns(2);
  const std::vector<Traced> rays = traceLattice(medium, cols, 0.3, 160);
  // A corner of the film, far from the lens, and beside the lens, where
  // light bent out of it lands.
  for (const std::array<int, 2> at : {std::array<int, 2>{0, 0}, std::array<int, 2>{24, 12}}) {
    const Comparison columns = windowAgainstFull(medium, NAN, at[0], at[1]);
    // Before the medium had bounds: the whole projection, the full film's mesh.
    const Comparison projection = windowAgainstFull(medium, INFINITY, at[0], at[1]);
    std::cout << "[CurvilinearWindow] window at pixel " << at[0] << ", " << at[1] << ": "
              << columns.vertices << " vertices from the columns' bounds (largest difference from "
              << "the full film " << columns.worst << "), " << projection.vertices
              << " over the whole projection (" << projection.worst << "), full film "
              << columns.fullVertices << "\n";
    EXPECT_LT(columns.worst, 2e-3);
    EXPECT_LT(projection.worst, 1e-12);
    EXPECT_LT(columns.vertices, columns.fullVertices);
    EXPECT_EQ(projection.vertices, columns.fullVertices);
    // Every traced ray that lands in the window was launched in the rectangle,
    // with the aperture margin or without.
    const std::array<double, 4>& w = columns.window;
    const std::array<double, 4> bare =
        columnLaunchWindow(cols, medium.bounds(), imageLayout(medium.bounds(), film(8, 8, w)), 0.0);
    const auto [landed, outside, strays, stray] =
        schlierentest::landIn(rays, w, {columns.launched, bare});
    EXPECT_EQ(strays, 0u) << "launched at " << stray.u0 << ", " << stray.v0 << ", landed at "
                          << stray.u << ", " << stray.v;
    EXPECT_GT(landed, 100u);
    if (at[0] == 24) {
      EXPECT_GT(outside, 20u); // light bent in from beside the window
    }
  }
}

// Through renderScene: a 4 x zoom into a quiet corner of the film at the same
// pixels traces about the full film's rays (over the whole projection at its
// pitch it would trace about 16 times as many).
TEST(CurvilinearWindow, ZoomedSceneTracesOnlyItsLight) {
  const PolarLens lens;
  const Box b = lens.medium().bounds();
  Scene scene;
  scene.mode = ImagingMode::Shadowgraph;
  scene.viewAxis = 4; // +Z: u = x, v = y
  scene.imageResolution = {32, 32};
  scene.screenDistance = 0.3;
  PolarInput full(lens);
  const RenderOutputs whole = renderScene(scene, full, RenderOptions{});
  scene.imageWindow = {b.lo.x, b.lo.y, b.lo.x + 0.25 * (b.hi.x - b.lo.x),
                       b.lo.y + 0.25 * (b.hi.y - b.lo.y)};
  PolarInput corner(lens);
  const RenderOutputs zoom = renderScene(scene, corner, RenderOptions{});
  std::cout << "[CurvilinearWindow] renderScene: full film " << whole.image.tracedRays
            << " rays, a 4 x window in its corner " << zoom.image.tracedRays << "\n";
  EXPECT_GT(zoom.image.tracedRays, 0u);
  EXPECT_LT(zoom.image.tracedRays, 2 * whole.image.tracedRays);
}
