// The render's budget: memory for any pixel shape, the total ray steps, the
// per-ray step limit, and an allocation that fails anyway.
#include "schlieren/imager/Imager.h"
#include "schlieren/modes/Schlieren.h"
#include "schlieren/modes/Shadowgraph.h"

#include "schlieren/beams/BeamMesh.h"
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Memory.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cmath>
#include <cstdlib>
#include <new>

using namespace schlieren;
using schlieren::testing::expectThrowsWith;

namespace {

// Uniform n in a box of the given size (metres), centred on the origin.
struct Slab {
  Box box;
  explicit Slab(double x, double y, double z)
      : box{{-x / 2, -y / 2, -z / 2}, {x / 2, y / 2, z / 2}} {}
  MediumSample sample(const Vec3&) const { return {1.0, {}}; }
  Box bounds() const { return box; }
  double ambientIndex() const { return 1.0; }
};

// Declares an interface just ahead of every point: the trace cuts each step
// to land on it, so rays creep and never get out.
struct Creeping : Slab {
  using Slab::Slab;
  double step = 1e-3;
  double distanceToInterface(const Vec3&, const Vec3&) const { return 1e-6 * step; }
};

// Runs out of memory while tracing.
struct Exhausting : Slab {
  using Slab::Slab;
  MediumSample sample(const Vec3&) const { throw std::bad_alloc(); }
};

ShadowgraphConfig config(int w, int h, double step) {
  ShadowgraphConfig c;
  c.width = w;
  c.height = h;
  c.trace.stepSize = step;
  c.sourceMap = false;
  return c;
}

} // namespace

// The count without building is the mesh built, for square and thin rectangles.
TEST(RenderBudget, MeshSizeMatchesTheMesh) {
  const double rects[][5] = {{0, 0, 1, 1, 0.1},     {0, 0, 5, 1.001, 0.02}, {-1, -2, 1, 2, 0.3},
                             {0, 0, 1e-3, 1, 1e-4}, {0, 0, 1, 1e-3, 1e-4},  {0, 0, 1, 1, 2.0}};
  for (const auto& r : rects) {
    const BeamMesh mesh = makeBeamMesh(r[0], r[1], r[2], r[3], r[4]);
    const BeamMeshSize size = beamMeshSize(r[0], r[1], r[2], r[3], r[4]);
    EXPECT_EQ(size.vertices(), double(mesh.vertexCount()));
    EXPECT_EQ(size.triangles(), double(mesh.triangles.size()));
  }
}

// The mesh's edge follows the smaller pixel side over the whole film, so a
// 1 x 4000 image of a square film needs a mesh as fine as a 4000 x 4000 one
// (its margin too is in the smaller side); the estimate knows it, and such a
// render is refused before it allocates.
TEST(RenderBudget, ThinPixelsAreEstimatedAndRefused) {
  ShadowgraphConfig c = config(64, 64, 1e-2);
  const std::array<double, 4> film{-0.5, -0.5, 0.5, 0.5};
  const double square = c.estimatedBytes(film);
  c.width = 1;
  c.height = 4000;
  const double thin = c.estimatedBytes(film);
  const BeamMeshSize mesh = beamMeshSize(-0.5005, -0.5005, 0.5005, 0.5005, 1.0 / 4000 / 2);
  EXPECT_GT(thin, mesh.vertices() * 100);
  EXPECT_GT(thin, 1000 * square);
  c.beamSubdivision = 16; // about 4 TB: too much for any machine
  const Slab slab(1, 1, 1);
  expectThrowsWith([&] { renderShadowgraph(slab, c); },
                   {"ImageResolution", "1 x 4000", "BeamSubdivision", "GB", "thin pixels"});
}

// Cells of 2e-4 x 1 x 1 m (cellScale as renderScene sets it): the step
// follows the spacing along the view, so the view along z is cheap; along
// x, 64 m deep in cells of 2e-4 m, is not.
TEST(RenderBudget, StepsAlongTheThinAxisExceedTheStepBudget) {
  const Slab slab(64, 64, 64);
  ShadowgraphConfig c = config(128, 128, 2e-4);
  c.trace.cellScale = {1, 5000, 5000};
  c.axis = 2; // along z: 64 m in steps of 1 m
  const RenderWork w = estimateWork(c, {-32, -32, 32, 32}, slab.bounds(), 1);
  EXPECT_EQ(w.step, 1.0);
  EXPECT_EQ(w.stepsPerRay, 64);
  EXPECT_LT(w.steps(), c.maxRaySteps);
  const ShadowgraphImage img = renderShadowgraph(slab, c);
  ASSERT_EQ(img.irradiance.size(), 128u * 128u);
  EXPECT_GT(img.vertexRays.exited, 0u);
  EXPECT_LE(img.vertexRays.steps, 65 * img.vertexRays.exited);
  for (double e : img.irradiance) // uniform n: the undisturbed light
    EXPECT_NEAR(e, 1.0, 1e-9);
  c.axis = 0; // along x: 3.2e5 steps per ray
  const RenderWork x = estimateWork(c, {-32, -32, 32, 32}, slab.bounds(), 1);
  EXPECT_EQ(x.stepsPerRay, 320000);
  EXPECT_GT(x.steps(), c.maxRaySteps);
  expectThrowsWith([&] { renderShadowgraph(slab, c); },
                   {"ray steps", "budget", "ImageResolution", "BeamSubdivision", "SourceSamples",
                    "StepSize", "cell spacing along the view", "320000 steps"});
  // Without cellScale every view steps in the smallest spacing.
  c.trace.cellScale = {0, 0, 0};
  c.axis = 2;
  EXPECT_EQ(estimateWork(c, {-32, -32, 32, 32}, slab.bounds(), 1).stepsPerRay, 320000);
}

// The sampled source multiplies the work by its directions.
TEST(RenderBudget, ManySourceSamplesExceedTheStepBudget) {
  const Slab slab(0.02, 0.02, 0.01);
  ShadowgraphConfig c = config(64, 64, 5e-4);
  SchlierenSetup bench;
  bench.source.model = SourceModel::Sampled;
  bench.source.samples = 100000;
  expectThrowsWith([&] { renderSchlieren(slab, c, bench); },
                   {"ray steps", "100000 source direction(s) (SourceSamples)"});
  bench.source.samples = 4;
  const ShadowgraphImage img = renderSchlieren(slab, c, bench);
  EXPECT_EQ(img.width, 64);
}

// Rays that stall are stopped at the per-ray limit and counted as failed.
TEST(RenderBudget, StallingRaysFailAtThePerRayLimit) {
  Creeping creep(0.01, 0.01, 0.01);
  ShadowgraphConfig c = config(4, 4, creep.step);
  c.beamSubdivision = 1;
  const RenderWork w = estimateWork(c, {-0.005, -0.005, 0.005, 0.005}, creep.bounds(), 1);
  c.maxRaySteps = 2 * w.steps();
  const std::uint32_t limit = perRayStepLimit(c, w);
  EXPECT_LT(limit, c.trace.maxSteps);
  EXPECT_GE(limit, 1024u);
  const ShadowgraphImage img = renderShadowgraph(creep, c);
  // Every vertex ray inside the box stalls (those of the margin pass it by).
  EXPECT_GT(img.vertexRays.stepLimit, 0u);
  EXPECT_EQ(img.vertexRays.stepLimit + img.vertexRays.exited, img.vertices);
  EXPECT_LE(img.vertexRays.steps, std::uint64_t(img.vertexRays.stepLimit) * limit);
  EXPECT_GE(img.vertexRays.steps, std::uint64_t(img.vertexRays.stepLimit) * (limit - 1));
  const PowerBudget& p = img.power;
  EXPECT_NEAR(p.sensed + p.outside + p.blocked + p.lost + p.failed, p.source, 1e-12 * p.source);
  EXPECT_GT(p.failed, 0.25 * p.source);
  EXPECT_EQ(p.sensed, 0.0); // the film is the box's face: every beam on it touches a stalled ray
  // Small renders keep the trace's own limit.
  EXPECT_EQ(perRayStepLimit(config(4, 4, creep.step), w), c.trace.maxSteps);
}

TEST(RenderBudget, OutOfMemoryBecomesInvalidInput) {
  const Exhausting m(0.01, 0.01, 0.01);
  ShadowgraphConfig c = config(8, 8, 1e-3);
  c.execution.serial = true;
  expectThrowsWith([&] { renderShadowgraph(m, c); },
                   {"out of memory", "ImageResolution 8 x 8", "BeamSubdivision 2", "GB"});
  expectThrowsWith([&] { renderSchlieren(m, c, SchlierenSetup{}); }, {"out of memory"});
}

// The aperture margin is in the smaller pixel side: a 1 x 1000 film of a
// square volume launches about the rays of a 1000 x 1000 one, not five times
// as many (the long side's margin, 2 pixels of the film's width each side).
TEST(RenderBudget, ThinPixelsGetAMarginOfTheirOwnSize) {
  const Slab slab(0.04, 0.04, 0.02);
  const std::array<double, 4> film{-0.02, -0.02, 0.02, 0.02};
  const RenderWork square = estimateWork(config(1000, 1000, 1e-3), film, slab.bounds(), 1);
  const RenderWork thin = estimateWork(config(1, 1000, 1e-3), film, slab.bounds(), 1);
  std::cout << "[budget] 1 x 1000: " << thin.vertexRays
            << " rays, 1000 x 1000: " << square.vertexRays << "\n";
  EXPECT_LT(thin.vertexRays, 1.01 * square.vertexRays);
  EXPECT_GT(thin.vertexRays, 0.99 * square.vertexRays);
  const ShadowgraphImage img = renderShadowgraph(Slab(0.04, 0.04, 0.02), config(1, 40, 1e-3));
  EXPECT_NEAR(img.irradiance[20], 1.0, 1e-12); // still fully lit to the film's edges
  EXPECT_NEAR(img.irradiance[0], 1.0, 1e-12);
}

// A deep zoom where light can come from anywhere in the volume's projection:
// the launched mesh at the film's beam size is counted before it is built,
// and refused naming ImageWindow.
TEST(RenderBudget, ZoomedWindowsLaunchedLightIsCounted) {
  const Slab slab(0.04, 0.04, 0.02);
  ShadowgraphConfig c = config(512, 512, 1e-3);
  c.maxDisplacement = INFINITY;  // light over the whole projection
  c.window = {0, 0, 1e-4, 1e-4}; // 0.1 mm of a 40 mm volume: a 400x zoom
  expectThrowsWith([&] { renderShadowgraph(slab, c); },
                   {"light launched over 0.04", "204804 x 204804 pixels", "1.93735e+11 rays",
                    "widen ImageWindow", "BeamSubdivision", "GB"});
  // A zoom whose launched light fits the memory but not the step budget.
  c = config(64, 64, 1e-3);
  c.maxDisplacement = INFINITY;
  c.window = {0, 0, 4e-3, 4e-3}; // 1.9e6 rays of 60 steps
  c.maxRaySteps = 1e8;
  expectThrowsWith([&] { renderShadowgraph(slab, c); },
                   {"light launched over", "ray steps", "budget of 1e+08", "ImageWindow"});
}

// A pixel size no film can have, through a window: the message names the window.
TEST(RenderBudget, HugeWindowNamesImageWindow) {
  ShadowgraphConfig c = config(8, 8, 1e-3);
  c.window = {-1e300, -1e300, 1e300, 1e300};
  expectThrowsWith([&] { renderShadowgraph(Slab(0.01, 0.01, 0.01), c); },
                   {"ImageWindow", "-1e+300 .. 1e+300", "1e-100 .. 1e+100"});
}

// MaxRefinementLevels beyond beams of 1/1024 pixel is refused with the range
// that BeamSubdivision leaves.
TEST(RenderBudget, RefinementLevelsBoundedByThePixels) {
  ShadowgraphConfig c = config(8, 8, 1e-3);
  c.refinement.mode = BeamRefinementMode::Adaptive;
  c.refinement.tolerance = 1e-12;
  c.refinement.maxLevels = 12;
  expectThrowsWith([&] { renderShadowgraph(Slab(0.01, 0.01, 0.01), c); },
                   {"MaxRefinementLevels", "12", "BeamSubdivision", "2", "1/8192", "0 .. 9"});
  c.beamSubdivision = 16;
  c.refinement.maxLevels = 7;
  expectThrowsWith([&] { renderShadowgraph(Slab(0.01, 0.01, 0.01), c); },
                   {"MaxRefinementLevels", "0 .. 6"});
  c.refinement.maxLevels = 6;
  EXPECT_EQ(renderShadowgraph(Slab(0.01, 0.01, 0.01), c).width, 8);
}

// A tolerance nothing meets, on a caustic: the refinement's new rays are
// counted against half the memory allowance before they are made, it stops
// there and says how many beams it left.
TEST(RenderBudget, RunawayRefinementStopsAtItsMemoryBudget) {
  RadialGrinMedium m; // a Selfoc slab focusing to a caustic
  m.box = {{-0.3, -0.3, 0}, {0.3, 0.3, 0.17}};
  ShadowgraphConfig c = config(16, 16, 1e-2);
  c.screenDistance = 0.085;
  c.refinement.mode = BeamRefinementMode::Adaptive;
  c.refinement.tolerance = 1e-12;
  c.refinement.maxLevels = 9;
  const double budget = 80e6; // bytes: 40 MB for refinement, about 100000 rays
  setenv("SCHLIEREN_MEMORY_BUDGET", "80e6", 1);
  const ShadowgraphImage img = renderShadowgraph(m, c);
  unsetenv("SCHLIEREN_MEMORY_BUDGET");
  ShadowgraphConfig uniform = c;
  uniform.refinement.mode = BeamRefinementMode::Uniform;
  const double initial = double(renderShadowgraph(m, uniform).tracedRays);
  std::cout << "[budget] refined to " << img.tracedRays << " rays (budget " << img.refinementBudget
            << " new), " << img.unrefinedBeams << " beams left\n";
  EXPECT_GT(img.refinementBudget, 0.0);
  EXPECT_LT(img.refinementBudget, 0.5 * budget / 400);
  EXPECT_GT(img.unrefinedBeams, 0u);
  EXPECT_LE(double(img.tracedRays), initial + img.refinementBudget);
  EXPECT_GT(double(img.tracedRays), initial + 0.9 * img.refinementBudget);
}

// A ulimit on the address space counts as this process's memory.
TEST(RenderBudget, AddressSpaceLimitIsThisProcesssMemory) {
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &saved), 0);
  rlimit capped = saved;
  capped.rlim_cur = rlim_t(8) << 30; // 8 GiB
  if (saved.rlim_max != RLIM_INFINITY && saved.rlim_max < capped.rlim_cur)
    capped.rlim_cur = saved.rlim_max;
  ASSERT_EQ(setrlimit(RLIMIT_AS, &capped), 0);
  const double have = processMemoryBytes();
  ShadowgraphConfig c = config(16, 16, 1e-3);
  c.beamSubdivision = 64;
  c.width = c.height = 2048; // about 100 GB... refused either way; 8 GiB names the ulimit
  std::string message;
  try {
    renderShadowgraph(Slab(0.01, 0.01, 0.01), c);
  } catch (const InvalidInput& e) {
    message = e.what();
  }
  setrlimit(RLIMIT_AS, &saved);
  EXPECT_LE(have, double(capped.rlim_cur));
  if (physicalMemoryBytes() > double(capped.rlim_cur)) {
    EXPECT_NE(message.find("memory limit (ulimit)"), std::string::npos) << message;
  }
  EXPECT_FALSE(message.empty());
}
