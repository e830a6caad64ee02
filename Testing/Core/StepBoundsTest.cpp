// Steps bounded per brick (SplineMedium::boundedStep, TraceSettings::
// longestStep): long where the field is smooth, never across a thin feature,
// with the grid's order of convergence kept.
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/rays/TraceBatch.h"
#include "schlieren/support/Error.h"

#include "RayGrid.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

using namespace schlieren;
using schlieren::testing::sampleOn;
using schlieren::testing::unitCubeBump;
using schlierentest::largestTurnError;

namespace {

constexpr int kPoints = 48;
constexpr double kCell = 1.0 / (kPoints - 1);

UniformGrid cube() {
  UniformGrid g;
  g.dims = {kPoints, kPoints, kPoints};
  g.spacing = {kCell, kCell, kCell};
  g.origin = {-0.5, -0.5, -0.5};
  return g;
}

// A spherical shell one cell thick (n = 1 + 1e-3 exp(-((r - R) / (h / 2))^2)),
// its radius `offset` of a cell past 0.3.
SplineMedium<float> shell(double offset) {
  const UniformGrid g = cube();
  const double R = 0.3 + offset * kCell;
  const std::vector<double> n = sampleOn(g, [&](const Vec3& p) {
    const double s = (length(p) - R) / (0.5 * kCell);
    return 1.0 + 1e-3 * std::exp(-s * s);
  });
  return SplineMedium<float>(g, n.data(), n.size(), 1.0);
}

RayBatch rays() {
  return schlierentest::offsetSquareAlongZ(16);
}

struct Traced {
  double error = 0;
  std::uint64_t steps = 0;
};

template <class M> Traced trace(const M& medium, const TraceSettings& ts, const RayBatch& ref) {
  RayBatch b = rays();
  const BatchStats st = traceBatch(medium, ts, b, {1, false, 64});
  EXPECT_EQ(st.exited, b.size());
  return {largestTurnError(b, ref), st.steps};
}

TraceSettings adaptive(double tolerance, double firstCells, double longestCells) {
  TraceSettings ts;
  ts.tolerance = tolerance;
  ts.stepSize = firstCells * kCell;
  ts.longestStep = longestCells * kCell;
  return ts;
}

} // namespace

TEST(StepBounds, AThinShellIsNeverSteppedOver) {
  for (int k = 0; k < 8; ++k) {
    const double offset = k / 8.0;
    const SplineMedium<float> medium = shell(offset);
    RayBatch ref = rays();
    TraceSettings fine;
    fine.stepSize = 0.02 * kCell;
    traceBatch(medium, fine, ref, {1, false, 64});
    for (double tolerance : {1e-5, 1e-7}) {
      // Steps of at most one cell: each integrates one spline piece.
      const Traced oneCell = trace(medium, adaptive(tolerance, 1, 0), ref);
      const Traced bounded = trace(medium, adaptive(tolerance, 1, 8), ref);
      // Eight cells with no bound: the step error estimate alone.
      const Traced free = trace(medium, adaptive(tolerance, 8, 0), ref);
      std::cout << "offset " << offset << ", tolerance " << tolerance << ": 1 cell "
                << oneCell.error << " rad (" << oneCell.steps << " steps), bounded "
                << bounded.error << " (" << bounded.steps << "), unbounded 8 cells " << free.error
                << " (" << free.steps << ")\n";
      EXPECT_LE(bounded.error, 1.5 * oneCell.error + 0.01 * tolerance)
          << "offset " << offset << ", tolerance " << tolerance;
      EXPECT_GT(free.error, 4 * bounded.error) << "offset " << offset;
    }
  }
}

namespace {

// The largest exit-direction error against the analytic bump, over rays
// along +z, and the steps taken, at `longestCells` (0: 1-cell steps at most).
Traced bumpError(int M, double tolerance, double longestCells) {
  const GaussianBumpMedium bump = unitCubeBump();
  UniformGrid g;
  g.dims = {M + 1, M + 1, M + 1};
  g.spacing = {1.0 / M, 1.0 / M, 1.0 / M};
  const std::vector<double> s = sampleOn(g, [&](const Vec3& p) { return bump.sample(p).n; });
  const SplineMedium<double> medium(g, s.data(), s.size(), 1.0);
  TraceSettings exact;
  exact.stepSize = 2e-3;
  TraceSettings ts;
  ts.tolerance = tolerance;
  ts.stepSize = 1.0 / M;
  ts.longestStep = longestCells / M;
  Traced t;
  for (double ox : {0.0, 0.05, 0.1, 0.17})
    for (double oy : {0.0, 0.08}) {
      const Ray start{{0.5 + ox, 0.5 + oy, -0.5}, {0, 0, 1}, 0};
      const TraceResult a = traceRay(medium, ts, start), b = traceRay(bump, exact, start);
      EXPECT_EQ(a.status, RayStatus::Exited);
      t.error = std::max(t.error, length(a.ray.w - b.ray.w));
      t.steps += a.steps;
    }
  return t;
}

} // namespace

TEST(StepBounds, TheGridsOrderIsKeptWithLongerSteps) {
  for (double tolerance : {1e-5, 1e-7, 1e-9}) {
    const Traced capped32 = bumpError(32, tolerance, 0), capped64 = bumpError(64, tolerance, 0);
    const Traced long32 = bumpError(32, tolerance, 8), long64 = bumpError(64, tolerance, 8);
    const double order = std::log2(long32.error / long64.error);
    std::cout << "tolerance " << tolerance << ": M=32 " << long32.error << " (" << long32.steps
              << " steps; 1-cell cap " << capped32.error << ", " << capped32.steps << "), M=64 "
              << long64.error << " (" << long64.steps << "; " << capped64.error << ", "
              << capped64.steps << "), order " << order << "\n";
    EXPECT_GT(order, 3.0) << "tolerance " << tolerance;
    EXPECT_LE(long64.error, 1.5 * capped64.error + tolerance) << "tolerance " << tolerance;
  }
}

TEST(StepBounds, TheSmoothBumpTakesFewerSteps) {
  // Draft's tolerance, first step 2 cells: at most 2 cells before, 8 now. The
  // bump of Benchmarks' ThinDeflection: a gas's 8e-4, sigma 15 cells, +-4 sigma.
  GaussianBumpMedium bump = unitCubeBump();
  bump.A = 8e-4;
  bump.s = 0.125;
  UniformGrid g;
  g.dims = {121, 121, 121};
  g.spacing = {1.0 / 120, 1.0 / 120, 1.0 / 120};
  const std::vector<double> s = sampleOn(g, [&](const Vec3& p) { return bump.sample(p).n; });
  const SplineMedium<float> medium(g, s.data(), s.size(), 1.0);
  ASSERT_TRUE(medium.hasStepBounds());
  TraceSettings ts;
  ts.tolerance = 1e-5;
  ts.stepSize = 2.0 / 120;
  std::uint64_t before = 0, after = 0;
  for (int k = 0; k < 16; ++k) {
    const Ray start{{0.5 + 0.02 * k, 0.45, -0.5}, {0, 0, 1}, 0};
    ts.longestStep = 0;
    before += traceRay(medium, ts, start).steps;
    ts.longestStep = 8.0 / 120;
    after += traceRay(medium, ts, start).steps;
  }
  std::cout << "steps per ray: " << before / 16.0 << " at most 2 cells, " << after / 16.0
            << " at most 8 where the bricks allow\n";
  EXPECT_LT(2 * after, before);
}

TEST(StepBounds, RejectsABadLongestStep) {
  TraceSettings ts;
  ts.stepSize = 0.1;
  for (double bad : {-1.0, 0.05, double(INFINITY), double(NAN)}) {
    ts.longestStep = bad;
    schlieren::testing::expectThrowsWith([&] { ts.validate(); }, {"trace longest step"});
  }
  ts.longestStep = 0.4;
  EXPECT_NO_THROW(ts.validate());
}
