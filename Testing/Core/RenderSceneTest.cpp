// The render skeleton and the core's entry point (render/Render.h): a mode
// defined outside the core renders through the skeleton with no other file
// touched; renderScene builds the medium from a front end's samples as a
// caller building it by hand would (bitwise), checks the settings before it
// asks for the grid or the samples, and
// says when a mode does not honour refinement.
#include "schlieren/imager/RenderSkeleton.h"
#include "schlieren/medium/Ambient.h"
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/medium/Lattice.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Interferometer.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/render/Render.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

using namespace schlieren;
using schlieren::testing::errorOf;
using schlieren::testing::expectMentions;

namespace {

// A trivial mode: every beam passes a fixed share of its light. It is all a
// new mode needs to render: this type, in this file.
struct HalfLight : detail::OnePass {
  static constexpr bool kRefines = true;
  static constexpr bool kMapFromVertices = true;
  double share = 0.5;
  ShadowgraphConfig configure(const ShadowgraphConfig& c, const Box&) const { return c; }
  detail::Fate classify(const detail::RenderPlan&, Ray&, std::size_t, detail::VertexResult&) {
    return detail::Fate::Ok;
  }
  template <class P> bool deposit(P& pass) {
    auto half = [this](std::size_t) { return share; };
    return pass.refine(half) && pass.deposit(half);
  }
  template <class M> void finish(const M& m, detail::FinishInputs& end, ShadowgraphImage& img) {
    detail::finishFilm(m, end, img);
  }
};

ShadowgraphConfig smallFilm() {
  ShadowgraphConfig c;
  c.width = 24;
  c.height = 20;
  c.trace.stepSize = 1e-3;
  return c;
}

// A Gaussian bump of n on a 16^3 grid of 1 mm cells.
UniformGrid bumpGrid() {
  UniformGrid g;
  g.dims = {16, 16, 16};
  g.spacing = {1e-3, 1e-3, 1e-3};
  g.origin = {-7.5e-3, -7.5e-3, -7.5e-3};
  return g;
}
std::vector<double> bumpSamples(const UniformGrid& g) {
  return schlieren::testing::sampleOn(g, [](const Vec3& p) {
    return 1.0 + 2e-3 * std::exp(-(p.x * p.x + p.y * p.y + p.z * p.z) / (3e-3 * 3e-3));
  });
}

// A small shadowgraph of the bump.
Scene bumpShadowgraph() {
  Scene scene;
  scene.mode = ImagingMode::Shadowgraph;
  scene.imageResolution = {24, 20};
  scene.screenDistance = 0.2;
  return scene;
}

SampleGrid sampleGrid(const UniformGrid& g) {
  SampleGrid s;
  s.grid = g;
  s.dims = g.dims;
  s.bounds = g.bounds();
  s.cellSize = g.spacing.x;
  s.kind = "test grid";
  return s;
}

// The samples as a front end would give them, counting what was asked.
class VectorSource final : public SceneInput {
public:
  VectorSource(std::vector<double> n, const UniformGrid& g, bool slabs)
      : n_(std::move(n)), grid_(g), slabs_(slabs) {}
  SampleGrid describe(double) override {
    ++described;
    return sampleGrid(grid_);
  }
  bool bySlabs() const override { return slabs_; }
  void slab(int k, double* out, bool) override {
    ++slabReads;
    const std::size_t s = std::size_t(grid_.dims[0]) * std::size_t(grid_.dims[1]);
    std::copy(n_.begin() + std::ptrdiff_t(s * std::size_t(k)),
              n_.begin() + std::ptrdiff_t(s * std::size_t(k + 1)), out);
  }
  std::vector<double> all(std::string&) override {
    ++wholeReads;
    return n_;
  }
  double valuesPerSample() const override { return 2.0; }
  int described = 0, slabReads = 0, wholeReads = 0;

private:
  std::vector<double> n_;
  UniformGrid grid_;
  bool slabs_;
};

} // namespace

TEST(RenderSkeleton, RendersAModeDefinedOutsideTheCore) {
  LinearGradientMedium uniform; // g = 0: undisturbed light everywhere
  uniform.box = {{-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01}};
  HalfLight mode;
  const ShadowgraphImage img = detail::renderWith(uniform, smallFilm(), mode);
  ASSERT_EQ(img.irradiance.size(), 24u * 20u);
  for (double e : img.irradiance)
    EXPECT_NEAR(e, 0.5, 1e-12);
  EXPECT_NEAR(img.power.blocked, 0.5 * img.power.source, 1e-12 * img.power.source);
  EXPECT_EQ(img.tracedRays, img.vertices);
}

TEST(RenderScene, BuildsTheMediumAsACallerWouldAndRendersTheSameBits) {
  const UniformGrid g = bumpGrid();
  const std::vector<double> n = bumpSamples(g);
  const Scene scene = bumpShadowgraph();
  for (bool slabs : {false, true}) {
    VectorSource source(n, g, slabs);
    const RenderOutputs out = renderScene(scene, source, RenderOptions{});
    EXPECT_EQ(slabs ? 0 : 1, source.wholeReads);
    EXPECT_EQ(slabs, source.slabReads > 0);
    const double ambient = slabs ? std::nan("") : boundaryMeanIndex(n.data(), g.dims);
    const std::unique_ptr<SplineMedium<float>> medium =
        slabs ? splineFromSamples(scene, g, n, ambient, true)
              : std::make_unique<SplineMedium<float>>(g, n.data(), n.size(), ambient);
    const ResolvedScene r = resolveScene(scene, g.spacing.x, {0, 0, 0}, medium->bounds());
    const ShadowgraphImage direct = renderShadowgraph(*medium, r.config);
    EXPECT_EQ(direct.irradiance, out.image.irradiance) << (slabs ? "by slabs" : "whole");
    EXPECT_EQ(out.layout.window, imageLayout(medium->bounds(), r.config).window);
  }
}

// A rank's piece built by slabs holds no n whole: its memory check counts the
// float coefficients' build alone (4.4 bytes a sample), as one rank's does.
TEST(RenderScene, BudgetsAPieceBuiltBySlabsForItsCoefficientsAlone) {
  const UniformGrid g = bumpGrid();
  const std::vector<double> n = bumpSamples(g);
  const Scene scene = bumpShadowgraph();
  const SampleGrid grid = sampleGrid(g);
  VectorSource slabs(n, g, true), whole(n, g, false);
  const double held = 1e8; // a rank's piece, samples
  EXPECT_DOUBLE_EQ(held * 1.1 * 4, estimatedMediumBytes(scene, grid, slabs, held));
  EXPECT_DOUBLE_EQ(held * (8.0 * 2.0 + 1.1 * 4), estimatedMediumBytes(scene, grid, whole, held));
  setenv("SCHLIEREN_MEMORY_BUDGET", "1e9", 1); // 0.44 GB by slabs, 2.04 GB read whole
  EXPECT_NO_THROW(planScene(scene, grid, slabs, held));
  expectMentions(errorOf([&] { planScene(scene, grid, whole, held); }),
                 {"this rank's piece: 100000000 samples", "SCHLIEREN_MEMORY_BUDGET"});
  unsetenv("SCHLIEREN_MEMORY_BUDGET");
  EXPECT_EQ(0, slabs.slabReads + slabs.wholeReads + whole.wholeReads);
}

TEST(RenderScene, RefusesABadSettingBeforeReadingTheSamples) {
  const UniformGrid g = bumpGrid();
  VectorSource source(bumpSamples(g), g, false);
  Scene scene;
  scene.lengthScale = -1;
  expectMentions(errorOf([&] { renderScene(scene, source, RenderOptions{}); }), {"LengthScale"});
  EXPECT_EQ(0, source.described);
  EXPECT_EQ(0, source.wholeReads);
  EXPECT_EQ(0, source.slabReads);
}

TEST(RenderScene, SaysWhenAModeDoesNotRefineItsBeams) {
  const UniformGrid g = bumpGrid();
  for (ImagingMode mode : {ImagingMode::Interferometry, ImagingMode::Shadowgraph}) {
    VectorSource source(bumpSamples(g), g, false);
    Scene scene;
    scene.mode = mode;
    scene.imageResolution = {16, 16};
    scene.accuracy = Accuracy::Custom;
    scene.custom.refinement.mode = BeamRefinementMode::Adaptive;
    std::vector<std::string> said;
    RenderOptions options;
    options.warn = [&](const std::string& s) { said.push_back(s); };
    renderScene(scene, source, options);
    if (mode == ImagingMode::Interferometry) {
      // And, at 16 x 16, that the bump's fringes (5.5 waves a pixel) alias.
      ASSERT_EQ(2u, said.size());
      expectMentions(said[0], {"BeamRefinement", "Interferometry", "BeamSubdivision"});
      expectMentions(said[1], {"fringes are aliased", "ImageResolution"});
    } else {
      // The default ScreenDistance 0: a uniform film, and why.
      ASSERT_EQ(1u, said.size());
      expectMentions(said[0], {"less than one grey level", "ScreenDistance 0"});
    }
  }
}

// A film that shows nothing says why: at ScreenDistance 0, where no shadow
// forms; elsewhere, an index that barely varies (normalised solver units).
// One that shows the flow says nothing.
TEST(RenderScene, SaysWhenTheFilmIsUniform) {
  const UniformGrid g = bumpGrid();
  auto warnings = [&](double screen, double scale, SensorType sensor = SensorType::Irradiance) {
    std::vector<double> n = bumpSamples(g);
    for (double& v : n)
      v = 1.0 + (v - 1.0) * scale;
    VectorSource source(n, g, false);
    Scene scene;
    scene.imageResolution = {32, 32};
    scene.screenDistance = screen;
    scene.sensor = sensor;
    std::vector<std::string> said;
    RenderOptions options;
    options.warn = [&](const std::string& s) { said.push_back(s); };
    renderScene(scene, source, options);
    return said;
  };
  const auto weak = warnings(1.0, 1e-6);
  ASSERT_EQ(1u, weak.size());
  expectMentions(weak[0], {"less than one grey level", "normalised units", "GasConstant"});
  EXPECT_TRUE(warnings(1.0, 1.0).empty());
  // The camera's counts span its full scale; the irradiance's spread is
  // still measured against the irradiance's own grey range.
  EXPECT_TRUE(warnings(1.0, 1.0, SensorType::Camera).empty());
  EXPECT_EQ(1u, warnings(1.0, 1e-6, SensorType::Camera).size());
}
