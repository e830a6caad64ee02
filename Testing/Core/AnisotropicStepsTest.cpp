// Steps on cells thinner along one axis (TraceSettings::cellScale): a ray
// steps StepSize cells of the axis it crosses fastest, so a view across the
// thin cells takes the coarse spacing and one along them the thin one, and
// both land where steps of the thinnest spacing land them.
#include "schlieren/medium/Ambient.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/rays/Trace.h"
#include "schlieren/render/Render.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace schlieren;

namespace {

// Cells of 0.1 x 10 x 10 mm: 4.8 mm across x, 80 mm along y, 160 mm along z.
UniformGrid slabGrid() {
  UniformGrid g;
  g.dims = {49, 9, 17};
  g.spacing = {1e-4, 1e-2, 1e-2};
  g.origin = {-2.4e-3, -0.04, -0.08};
  return g;
}

// A sheet of higher n, thin across x (sigma 10 cells) and smooth along y and
// z (sigma 3 cells), ambient at the faces.
std::vector<double> sheet(const UniformGrid& g) {
  return schlieren::testing::sampleOn(g, [](const Vec3& p) {
    const double x = p.x - 2e-4;
    return 1.0003 + 2e-5 * std::exp(-x * x / (2 * 1e-3 * 1e-3) -
                                    (p.y * p.y + p.z * p.z) / (2 * 0.03 * 0.03));
  });
}

class SheetInput final : public SceneInput {
public:
  explicit SheetInput(const UniformGrid& g) : grid_(g), n_(sheet(g)) {}
  SampleGrid describe(double) override {
    SampleGrid s;
    s.grid = grid_;
    s.dims = grid_.dims;
    s.bounds = grid_.bounds();
    s.cellSize = std::min({grid_.spacing.x, grid_.spacing.y, grid_.spacing.z});
    s.kind = "test grid";
    return s;
  }
  bool bySlabs() const override { return false; }
  void slab(int, double*, bool) override {}
  std::vector<double> all(std::string&) override { return n_; }
  double valuesPerSample() const override { return 1.0; }

private:
  UniformGrid grid_;
  std::vector<double> n_;
};

SplineMedium<float> sheetMedium() {
  const UniformGrid g = slabGrid();
  const std::vector<double> n = sheet(g);
  return SplineMedium<float>(g, n.data(), n.size(), boundaryMeanIndex(n.data(), g.dims));
}

// Standard's trace in cells of 0.1 mm.
TraceSettings standard() {
  TraceSettings ts;
  ts.tolerance = 1e-7;
  ts.stepSize = ts.longestStep = 1e-4;
  return ts;
}

} // namespace

// Along z through the thin-x cells: about one step per 10 mm cell instead of
// one per 0.1 mm, and the exit directions those of the fine steps; along x
// the same steps as before, bit for bit.
TEST(AnisotropicSteps, ARayStepsInCellsOfTheAxisItCrossesFastest) {
  const SplineMedium<float> medium = sheetMedium();
  const TraceSettings fine = standard();
  TraceSettings cells = fine;
  cells.cellScale = {1, 100, 100};
  const Box b = medium.bounds();
  const double depth = b.hi.z - b.lo.z;
  for (double x : {-1.3e-3, 2e-4, 1.1e-3})
    for (double y : {-0.011, 0.004}) {
      const Ray ray{{x, y, b.lo.z - 0.01}, {0, 0, 1}, 0};
      const TraceResult f = traceRay(medium, fine, ray), c = traceRay(medium, cells, ray);
      ASSERT_EQ(f.status, RayStatus::Exited);
      ASSERT_EQ(c.status, RayStatus::Exited);
      EXPECT_GE(double(f.steps), depth / 1e-4); // the thinnest spacing along the whole ray
      EXPECT_LE(double(c.steps), 2 * depth / 1e-2) << x << " " << y;
      const double bent = std::hypot(f.ray.w.x, f.ray.w.y);
      EXPECT_GT(bent, 1e-6); // the sheet bends it
      EXPECT_LT(length(c.ray.w - f.ray.w), 1e-3 * bent) << x << " " << y;
      EXPECT_LT(length(c.ray.r - f.ray.r), 1e-9);
    }
  for (double y : {-0.011, 0.004}) {
    const Ray ray{{b.lo.x - 0.01, y, 0.012}, {1, 0, 0}, 0};
    const TraceResult f = traceRay(medium, fine, ray), c = traceRay(medium, cells, ray);
    EXPECT_EQ(c.steps, f.steps);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(c.ray.w[a], f.ray.w[a]);
      EXPECT_EQ(c.ray.r[a], f.ray.r[a]);
    }
    EXPECT_EQ(c.ray.opl, f.ray.opl);
  }
  // A ray tilted 10 % towards x crosses x cells fastest: steps of 1 / 0.1 x cells.
  const Vec3 tilted = normalize(Vec3{0.1, 0, 1});
  EXPECT_NEAR(cells.stepScale(tilted), 1 / tilted.x, 1e-12);
  EXPECT_NEAR(cells.stepScale(Vec3{0, 0, 1}), 100, 1e-12);
  EXPECT_EQ(cells.stepScale(Vec3{1, 0, 0}), 1.0);
  EXPECT_EQ(fine.stepScale(Vec3{0, 0, 1}), 1.0);
}

// renderScene on the thin-x cells: the view along z steps in z cells and its
// film is the one steps of the x spacing give; the view along x is unchanged.
TEST(AnisotropicSteps, TheSceneStepsInCellsAlongTheView) {
  const UniformGrid g = slabGrid();
  const SplineMedium<float> medium = sheetMedium();
  for (int view : {4, 0}) { // +Z, then +X
    Scene scene;
    scene.mode = ImagingMode::Shadowgraph;
    scene.viewAxis = view;
    scene.imageResolution = view == 4 ? std::array<int, 2>{12, 128} : std::array<int, 2>{64, 128};
    scene.screenDistance = 2.0;
    SheetInput input(g);
    const RenderOutputs out = renderScene(scene, input, RenderOptions{});
    // Before: every step in the 0.1 mm cells.
    const ResolvedScene r = resolveScene(scene, g.spacing.x, {0, 0, 0}, medium.bounds());
    EXPECT_FALSE(r.config.trace.anisotropic());
    const ShadowgraphImage before = renderShadowgraph(medium, r.config);
    const double steps = double(out.image.vertexRays.steps) / double(out.image.tracedRays);
    const double stepsBefore = double(before.vertexRays.steps) / double(before.tracedRays);
    ASSERT_EQ(out.image.irradiance.size(), before.irradiance.size());
    double contrast = 0, diff = 0;
    for (std::size_t i = 0; i < before.irradiance.size(); ++i) {
      contrast = std::max(contrast, std::fabs(before.irradiance[i] - 1.0));
      diff = std::max(diff, std::fabs(out.image.irradiance[i] - before.irradiance[i]));
    }
    std::cout << "[anisotropic] view " << view << ": " << steps << " steps a ray (before "
              << stepsBefore << "), film contrast " << contrast << ", largest change " << diff
              << "\n";
    if (view == 4) {
      EXPECT_LT(steps, stepsBefore / 20);
      EXPECT_GT(contrast, 0.05);
      EXPECT_LT(diff, 1e-3 * contrast);
    } else {
      EXPECT_EQ(out.image.vertexRays.steps, before.vertexRays.steps);
      EXPECT_EQ(out.image.irradiance, before.irradiance);
    }
  }
}

TEST(AnisotropicSteps, RefusesACellScaleThatIsNotPositiveAndFinite) {
  TraceSettings ts = standard();
  ts.cellScale = {1, 100, 100};
  EXPECT_NO_THROW(ts.validate());
  for (double bad : {0.0, -1.0, double(INFINITY), std::nan("")}) {
    ts.cellScale = {1, bad, 100};
    schlieren::testing::expectThrowsWith([&] { ts.validate(); },
                                         {"cell scale along axis 1", "finite and positive"});
  }
}
