// The gridded spline medium: tracing through a sampled analytic field against
// the analytic field itself, and the errors bad grids and samples must raise.
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/rays/TraceBatch.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <string>

using namespace schlieren;
using schlieren::testing::expectThrowsWith;
using schlieren::testing::sampleOn;
using schlieren::testing::unitCubeBump;

namespace {

UniformGrid unitCubeGrid(int M, Centering centering) {
  UniformGrid g;
  g.centering = centering;
  const int n = centering == Centering::Cell ? M : M + 1;
  g.dims = {n, n, n};
  g.spacing = {1.0 / M, 1.0 / M, 1.0 / M};
  return g;
}

// Largest exit-direction difference between the gridded and the analytic field,
// over rays along +z through the bump at several offsets.
template <class Scalar> double exitDirectionError(int M, Centering c, GradientMethod method) {
  const GaussianBumpMedium bump = unitCubeBump();
  const UniformGrid g = unitCubeGrid(M, c);
  const std::vector<double> s = sampleOn(g, [&](const Vec3& p) { return bump.sample(p).n; });
  const SplineMedium<Scalar> medium(g, s.data(), s.size(), 1.0, method);
  TraceSettings ts;
  ts.stepSize = 2e-3;
  double worst = 0;
  for (double ox : {0.0, 0.05, 0.1, 0.17})
    for (double oy : {0.0, 0.08}) {
      const Ray start{{0.5 + ox, 0.5 + oy, -0.5}, {0, 0, 1}, 0};
      const TraceResult a = traceRay(medium, ts, start), b = traceRay(bump, ts, start);
      EXPECT_EQ(a.status, RayStatus::Exited);
      worst = std::max(worst, length(a.ray.w - b.ray.w));
    }
  return worst;
}

} // namespace

TEST(SplineMedium, TracedExitDirectionConvergesToAnalytic) {
  const GaussianBumpMedium bump = unitCubeBump();
  TraceSettings ts;
  ts.stepSize = 2e-3;
  const TraceResult ref = traceRay(bump, ts, Ray{{0.6, 0.5, -0.5}, {0, 0, 1}, 0});
  std::cout << "[grid] deflection of the analytic trace at x offset 0.1: " << ref.ray.w.x << "\n";
  for (Centering c : {Centering::Point, Centering::Cell})
    for (GradientMethod m : {GradientMethod::SplineDerivative, GradientMethod::GridGradient}) {
      const double e32 = exitDirectionError<double>(32, c, m);
      const double e64 = exitDirectionError<double>(64, c, m);
      const double f64 = exitDirectionError<float>(64, c, m);
      const double order = std::log2(e32 / e64);
      std::cout << "[grid] " << (c == Centering::Cell ? "cell" : "point") << " "
                << (m == GradientMethod::GridGradient ? "grid-gradient" : "spline-derivative")
                << ": max exit-direction error M=32 " << e32 << ", M=64 " << e64 << " (order "
                << order << "); float storage M=64 " << f64 << "\n";
      EXPECT_GT(order, 3.0);
      EXPECT_LT(e64, 2e-5);
      EXPECT_LT(std::fabs(f64 - e64), 1e-6); // single precision costs nothing visible here
    }
}

TEST(SplineMedium, ReproducesAConstantFieldExactly) {
  const UniformGrid g = unitCubeGrid(8, Centering::Cell);
  const std::vector<double> s(g.sampleCount(), 1.0003);
  const SplineMedium<double> m(g, s.data(), s.size(), 1.0);
  const MediumSample q = m.sample({0.01, 0.7, 0.999});
  EXPECT_NEAR(q.n, 1.0003, 1e-15);
  EXPECT_LT(length(q.grad), 1e-12);
  EXPECT_EQ(m.sample({1.5, 0.5, 0.5}).n, 1.0); // outside: ambient
}

TEST(SplineMedium, RejectsBadInput) {
  UniformGrid g = unitCubeGrid(4, Centering::Point);
  std::vector<double> s(g.sampleCount(), 1.0);
  s[g.linearIndex(2, 1, 3)] = std::numeric_limits<double>::quiet_NaN();
  expectThrowsWith(
      [&] { SplineMedium<float>(g, s.data(), s.size(), 1.0); },
      {"refractive index", "sample " + std::to_string(g.linearIndex(2, 1, 3)), "2, 1, 3", "nan"});
  s[g.linearIndex(2, 1, 3)] = std::numeric_limits<double>::infinity();
  expectThrowsWith([&] { SplineMedium<float>(g, s.data(), s.size(), 1.0); }, {"inf"});
  s[g.linearIndex(2, 1, 3)] = -0.5;
  expectThrowsWith([&] { SplineMedium<float>(g, s.data(), s.size(), 1.0); }, {"-0.5", "positive"});
  s[g.linearIndex(2, 1, 3)] = 1.0;
  expectThrowsWith([&] { SplineMedium<float>(g, s.data(), s.size() - 1, 1.0); },
                   {std::to_string(s.size() - 1), std::to_string(s.size())});
  expectThrowsWith([&] { SplineMedium<float>(g, s.data(), s.size(), 0.0); }, {"ambient"});

  UniformGrid thin = g;
  thin.dims = {5, 3, 5};
  expectThrowsWith([&] { thin.validate(); }, {"3 samples along y", "at least 4"});
  UniformGrid flat = g;
  flat.spacing.z = 0.0;
  expectThrowsWith([&] { flat.validate(); }, {"spacing along z", "0"});
  flat.spacing.z = std::numeric_limits<double>::quiet_NaN();
  expectThrowsWith([&] { flat.validate(); }, {"spacing along z", "nan"});
  UniformGrid lost = g;
  lost.origin.x = std::numeric_limits<double>::infinity();
  expectThrowsWith([&] { lost.validate(); }, {"origin along x"});
  UniformGrid huge = g;
  huge.dims = {1 << 20, 1 << 20, 1 << 20};
  expectThrowsWith([&] { huge.validate(); }, {"too large"});
  // The input array is never modified.
  const std::vector<double> before = s;
  SplineMedium<double> ok(g, s.data(), s.size(), 1.0, GradientMethod::GridGradient);
  EXPECT_EQ(s, before);
}

// Rays cross bricks where n is ambient as straight lines: the same result, far
// fewer steps. A compact blob (C3, zero outside radius R) fills a tenth of the box.
TEST(SplineMedium, QuietBricksSkipWithoutChangingTheResult) {
  const double R = std::cbrt(0.1 * 3 / (4 * kPi));
  auto blob = [&](const Vec3& p) {
    const double q = dot(p - Vec3{0.5, 0.5, 0.5}, p - Vec3{0.5, 0.5, 0.5}) / (R * R);
    return q < 1 ? 1.0 + 1e-3 * std::pow(1 - q, 4) : 1.0;
  };
  const UniformGrid g = unitCubeGrid(96, Centering::Point);
  const std::vector<double> s = sampleOn(g, blob);
  SplineMedium<float> plain(g, s.data(), s.size(), 1.0);
  plain.buildQuietMap(8, 0.0); // no skipping
  SplineMedium<float> skipping(g, s.data(), s.size(), 1.0);
  skipping.buildQuietMap(8, 1e-10);
  TraceSettings ts;
  ts.stepSize = 0.5 / 96;
  RayBatch a, b;
  a.resize(64 * 64);
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i)
      a.set(std::size_t(j * 64 + i), Ray{{(i + 0.5) / 64, (j + 0.5) / 64, -0.1}, {0, 0, 1}, 0});
  b = a;
  const BatchStats sa = traceBatch(plain, ts, a), sb = traceBatch(skipping, ts, b);
  const schlieren::testing::RayDifference worst = schlieren::testing::worstDifference(a, b);
  const double worstDir = worst.direction, worstPos = worst.position, worstOpl = worst.opticalPath;
  std::cout << "[quiet bricks] " << skipping.quietFraction() * 100 << " % of bricks quiet; steps "
            << sa.steps << " -> " << sb.steps << " (" << double(sa.steps) / double(sb.steps)
            << " x fewer); max differences: direction " << worstDir << ", position " << worstPos
            << " m, optical path " << worstOpl << " m\n";
  EXPECT_EQ(sb.exited, b.size());
  EXPECT_GT(double(sa.steps) / double(sb.steps), 2.0);
  EXPECT_LT(worstDir, 1e-8);
  EXPECT_LT(worstPos, 1e-8);
  EXPECT_LT(worstOpl, 1e-9);
}
