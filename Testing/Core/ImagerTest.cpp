// The film-plane imager against exact shadowgraphs (docs/numerics.md section 2):
// uniform light, affine maps (S4), the linear ramp (S3), power bookkeeping (S5),
// the Gaussian phase object (S1) and its caustics (S2).
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace schlieren;

namespace {

// n = 1 + A exp(-|r|^2 / (2 s^2)): a thin-lens-like phase object with
// Phi0 = A sqrt(2 pi) s (n_inf = 1).
struct GaussianBump : GaussianBumpMedium {
  GaussianBump() { box = {{-4e-3, -4e-3, -5e-3}, {4e-3, 4e-3, 5e-3}}; }
};

// A paraxial ideal thin lens at the ray's exit point, for light along +z.
struct ParaxialLens {
  double f;
  bool apply(Ray& r) const {
    r.w = normalize({r.w.x / r.w.z - r.r.x / f, r.w.y / r.w.z - r.r.y / f, 1.0});
    return true;
  }
};

// A thin deflector: slope +eps0 along x for rays with x in [0, width].
struct RampDeflector {
  double eps0, width;
  bool apply(Ray& r) const {
    if (r.r.x >= 0 && r.r.x <= width) r.w = normalize({r.w.x / r.w.z + eps0, r.w.y / r.w.z, 1.0});
    return true;
  }
};

// Blocks everything with x above a threshold (an opaque stop).
struct HalfStop {
  double x;
  bool apply(Ray& r) const { return r.r.x <= x; }
};

ShadowgraphConfig baseConfig(int w, int h, double L, double step) {
  ShadowgraphConfig c;
  c.width = w;
  c.height = h;
  c.screenDistance = L;
  c.trace.stepSize = step;
  c.sourceMap = false;
  return c;
}

double relSum(const PowerBudget& p) {
  return (p.sensed + p.outside + p.blocked + p.failed + p.lost) / p.source - 1.0;
}

// Thin-object exact irradiance of the Gaussian phase object at film radius R:
// the pre-image r of R = r + L Phi'(r), then 1 / ((1 + L Phi'') (1 + L Phi' / r)).
double gaussianIrradiance(double Phi0, double s, double L, double R) {
  auto d1 = [&](double r) { return -r / (s * s) * Phi0 * std::exp(-r * r / (2 * s * s)); };
  auto d2 = [&](double r) {
    return (r * r / (s * s) - 1.0) / (s * s) * Phi0 * std::exp(-r * r / (2 * s * s));
  };
  double r = R / (1.0 - L * Phi0 / (s * s));
  for (int it = 0; it < 50; ++it)
    r -= (r + L * d1(r) - R) / (1.0 + L * d2(r));
  const double tangential = r > 0 ? 1.0 + L * d1(r) / r : 1.0 - L * Phi0 / (s * s);
  return 1.0 / ((1.0 + L * d2(r)) * tangential);
}

// Its average over the pixel [u0, u1] x [v0, v1], by 8 x 8 Gauss-Legendre.
double gaussianPixelAverage(double Phi0, double s, double L, double u0, double v0, double u1,
                            double v1) {
  const double x[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                       -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                       0.7966664774136267,  0.9602898564975363};
  const double w[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                       0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                       0.2223810344533745, 0.1012285362903763};
  double sum = 0;
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b) {
      const double u = 0.5 * (u0 + u1) + 0.5 * (u1 - u0) * x[a];
      const double v = 0.5 * (v0 + v1) + 0.5 * (v1 - v0) * x[b];
      sum += w[a] * w[b] * gaussianIrradiance(Phi0, s, L, std::hypot(u, v));
    }
  return sum / 4.0;
}

} // namespace

TEST(Imager, UniformMediumGivesExactlyOneInEveryView) {
  LinearGradientMedium m;
  m.n0 = 1.0003;
  m.box = {{-0.01, -0.02, -0.015}, {0.01, 0.02, 0.015}};
  for (int axis = 0; axis < 3; ++axis)
    for (bool neg : {false, true}) {
      ShadowgraphConfig c = baseConfig(37, 23, 0.1, 1e-3);
      c.axis = axis;
      c.negativeDirection = neg;
      const ShadowgraphImage img = renderShadowgraph(m, c);
      double worst = 0;
      for (double e : img.irradiance)
        worst = std::max(worst, std::fabs(e - 1.0));
      EXPECT_LT(worst, 1e-12) << "axis " << axis << (neg ? " -" : " +");
      EXPECT_EQ(img.foldedBeams, 0u);
      EXPECT_NEAR(relSum(img.power), 0.0, 1e-12);
      const auto ax = imageAxes(axis);
      EXPECT_NEAR(img.origin[0], m.box.lo[ax[0]] + 0.5 * img.spacing[0], 1e-15);
      EXPECT_NEAR(img.spacing[1] * 23, m.box.hi[ax[1]] - m.box.lo[ax[1]], 1e-15);
    }
}

TEST(Imager, S4_IdealLensAffineMapIsExact) {
  LinearGradientMedium m; // uniform: only the lens acts
  m.box = {{-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01}};
  ShadowgraphConfig c = baseConfig(41, 41, 0.05, 1e-3);
  const double f = 0.2, D = 0.05 - 0.01; // lens on the exit face z = 0.01
  const ShadowgraphImage img = renderShadowgraph(m, c, nullptr, ParaxialLens{f});
  const double expected = 1.0 / ((1 - D / f) * (1 - D / f));
  double worst = 0;
  for (int j = 8; j < 33; ++j)
    for (int i = 8; i < 33; ++i)
      worst = std::max(worst, std::fabs(img.irradiance[std::size_t(j * 41 + i)] / expected - 1));
  std::cout << "[S4] ideal lens I = " << expected << ", max relative error " << worst << "\n";
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(relSum(img.power), 0.0, 1e-12);
}

TEST(Imager, S3_LinearRampBands) {
  LinearGradientMedium m;
  m.box = {{-0.01, -0.005, -0.01}, {0.03, 0.005, 0.01}};
  const double eps0 = 0.1, width = 0.01, D = 0.05 - 0.01, shift = eps0 * D; // 4e-3
  double excess[2] = {0, 0};
  for (int sub : {2, 4}) {
    ShadowgraphConfig c = baseConfig(200, 10, 0.05, 1e-3);
    c.beamSubdivision = sub;
    const ShadowgraphImage img = renderShadowgraph(m, c, nullptr, RampDeflector{eps0, width});
    const double margin = 3 * img.spacing[0];
    double worstOne = 0, dark = 0, bright = 0;
    for (int j = 2; j < 8; ++j)
      for (int i = 0; i < 200; ++i) {
        const double x = img.origin[0] + i * img.spacing[0],
                     e = img.irradiance[std::size_t(j * 200 + i)];
        auto in = [&](double a, double b) { return x > a + margin && x < b - margin; };
        if (in(-1, 0) || in(shift, width) || in(width + shift, 1))
          worstOne = std::max(worstOne, std::fabs(e - 1));
        if (in(0, shift)) dark = std::max(dark, e);
        if (in(width, width + shift)) bright = std::max(bright, e - 2.0);
      }
    std::cout << "[S3] subdivision " << sub << ": max |I - 1| in the unit bands " << worstOne
              << ", dark band max " << dark << ", bright band max excess " << bright << "\n";
    EXPECT_LT(worstOne, 1e-12);
    EXPECT_GE(bright, -1e-12);
    excess[sub == 2 ? 0 : 1] = std::max(dark, bright);
    EXPECT_NEAR(relSum(img.power), 0.0, 1e-12);
  }
  // Beams straddling the jumps in eps are stretched across the dark and bright
  // bands: their light there falls as the mesh is refined (first order).
  EXPECT_LT(excess[0], 0.1);
  EXPECT_GT(excess[0] / excess[1], 1.6);
}

TEST(Imager, S5_PowerBookkeepingCloses) {
  const GaussianBump m;
  ShadowgraphConfig c = baseConfig(30, 30, 0.3, 5e-5);
  c.window = {-2e-3, -2e-3, 2e-3, 2e-3}; // light falls off the film as well
  const ShadowgraphImage a = renderShadowgraph(m, c);
  const ShadowgraphImage b = renderShadowgraph(m, c, nullptr, HalfStop{1e-3});
  std::cout << "[S5] source " << a.power.source << " sensed " << a.power.sensed << " outside "
            << a.power.outside << "; with a stop: blocked " << b.power.blocked
            << "; relative closure " << relSum(a.power) << ", " << relSum(b.power) << "\n";
  EXPECT_GT(a.power.outside, 0.05 * a.power.source);
  EXPECT_GT(b.power.blocked, 0.05 * b.power.source);
  EXPECT_NEAR(relSum(a.power), 0.0, 1e-12);
  EXPECT_NEAR(relSum(b.power), 0.0, 1e-12);
}

// The on-axis irradiance of the thick object relative to the thin-object law:
// 1 / (R'(0))^2 from one traced paraxial ray, R(r0) its film position.
double thickToThinRatio(const GaussianBump& m, double Phi0, double L) {
  TraceSettings ts;
  ts.stepSize = m.s / 200;
  const double r0 = 1e-3 * m.s;
  const TraceResult r = traceRay(m, ts, Ray{{r0, 0, m.box.lo.z}, {0, 0, 1}, 0});
  const double R = r.ray.r.x + (L - r.ray.r.z) * r.ray.w.x / r.ray.w.z;
  return std::pow(r0 / R, 2) * std::pow(1.0 - L * Phi0 / (m.s * m.s), 2);
}

TEST(Imager, S1_GaussianCentreIrradianceConverges) {
  const double s = 1e-3, L = 0.1;
  for (double Phi0 : {2e-6, -2e-6}) {
    GaussianBump m;
    m.s = s;
    m.A = Phi0 / (std::sqrt(2 * kPi) * s);
    const double thinLens = 1.0 / std::pow(1.0 - L * Phi0 / (s * s), 2);
    const double thick = thickToThinRatio(m, Phi0, L);
    const int subs[4] = {1, 2, 4, 8};
    double err[4], reference = 0, vsThin = 0;
    for (int q = 0; q < 4; ++q) {
      ShadowgraphConfig c = baseConfig(33, 33, L, s / 20);
      c.beamSubdivision = subs[q];
      const ShadowgraphImage img = renderShadowgraph(m, c);
      const double du = img.spacing[0];
      // The centre pixel's exact mean irradiance (thin-object law averaged over
      // the pixel), scaled by the object's thickness effect on axis.
      reference = thick * gaussianPixelAverage(Phi0, s, L, -du / 2, -du / 2, du / 2, du / 2);
      const double value = img.irradiance[16 * 33 + 16];
      err[q] = value / reference - 1.0;
      vsThin = value / thinLens - 1.0;
    }
    std::cout << "[S1] Phi0=" << Phi0 << " thin-lens I(0)=" << thinLens
              << ", thickness effect on axis " << thick - 1 << ", centre-pixel reference "
              << reference << "; relative errors sub 1/2/4/8: " << err[0] << " " << err[1] << " "
              << err[2] << " " << err[3] << "; orders " << std::log2(err[0] / err[1]) << " "
              << std::log2(err[1] / err[2]) << " " << std::log2(err[2] / err[3])
              << "; sub 8 against the bare thin-lens value " << vsThin << "\n";
    EXPECT_LT(std::fabs(err[3]), 1e-3);
    EXPECT_LT(std::fabs(err[3]), std::fabs(err[0]) / 16);
    const double order = std::log2(err[0] / err[3]) / 3.0; // mean over three halvings
    EXPECT_GT(order, 1.7);
    EXPECT_LT(order, 2.6);
  }
}

TEST(Imager, S2_CausticOnsetDistances) {
  const double s = 1e-3;
  for (double Phi0 : {2e-6, -2e-6}) {
    GaussianBump m;
    m.s = s;
    m.A = Phi0 / (std::sqrt(2 * kPi) * s);
    const double expected = Phi0 > 0 ? s * s / Phi0 : std::exp(1.5) * s * s / (2 * std::fabs(Phi0));
    auto folds = [&](double L) {
      ShadowgraphConfig c = baseConfig(24, 24, L, s / 20);
      c.beamSubdivision = 6;
      return renderShadowgraph(m, c).foldedBeams > 0;
    };
    double lo = 0.5 * expected, hi = 1.5 * expected;
    ASSERT_FALSE(folds(lo));
    ASSERT_TRUE(folds(hi));
    for (int it = 0; it < 12; ++it) {
      const double mid = 0.5 * (lo + hi);
      (folds(mid) ? hi : lo) = mid;
    }
    const double Lc = 0.5 * (lo + hi);
    std::cout << "[S2] Phi0=" << Phi0 << " first fold at L = " << Lc << " (exact " << expected
              << ", relative " << Lc / expected - 1 << ")\n";
    EXPECT_NEAR(Lc / expected, 1.0, 0.01);
  }
}

TEST(Imager, DeterministicForAnyThreadCountAndProgress) {
  const GaussianBump m;
  ShadowgraphConfig c = baseConfig(40, 40, 0.2, 1e-4);
  c.sourceMap = true;
  c.execution = {1, true, 64};
  const ShadowgraphImage a = renderShadowgraph(m, c);
  c.execution = {2, false, 16};
  const ShadowgraphImage b = renderShadowgraph(m, c);
  ASSERT_EQ(a.irradiance.size(), b.irradiance.size());
  for (std::size_t k = 0; k < a.irradiance.size(); ++k) {
    ASSERT_EQ(a.irradiance[k], b.irradiance[k]);
    ASSERT_EQ(a.opticalPathDifference[k], b.opticalPathDifference[k]);
  }
  EXPECT_EQ(a.power.sensed, b.power.sensed);
  // The source map: OPD at the centre is Phi0 = A sqrt(2 pi) s (truncated by
  // the box to erf(5 / sqrt 2)); deflection vanishes there by symmetry.
  const std::size_t centre = 20 * 40 + 20; // pixel centre nearest the axis
  const double phi0 = m.A * std::sqrt(2 * kPi) * m.s * std::erf(5.0 / std::sqrt(2.0));
  const double r = std::hypot(a.origin[0] + 20 * a.spacing[0], a.origin[1] + 20 * a.spacing[1]);
  EXPECT_NEAR(a.opticalPathDifference[centre], phi0 * std::exp(-r * r / (2 * m.s * m.s)),
              1e-3 * phi0);
}

// Progress and cancellation act per block of vertex rays, not per image row:
// on a one-column image (whose beam mesh follows the short pixel side, so it
// holds about 9 x 10^4 vertices here) a cancel at the first report of tracing
// progress stops the trace after one block, as on a one-row image.
TEST(Imager, CancelActsWithinABlockOfRaysWhateverTheImageShape) {
  struct CancelAtFirst : ProgressObserver {
    int calls = 0;
    bool report(double f) override {
      calls += f > 0;
      return !(f > 0);
    }
  };
  const GaussianBump m;
  for (const auto& shape : {std::array<int, 2>{1, 128}, std::array<int, 2>{128, 1}}) {
    ShadowgraphConfig c = baseConfig(shape[0], shape[1], 0.0, 1e-4);
    c.execution = {1, true, 64};
    CancelAtFirst stop;
    const ShadowgraphImage img = renderShadowgraph(m, c, &stop);
    const BatchStats& st = img.vertexRays;
    const std::size_t traced = st.exited + st.nonFinite + st.reversed;
    std::cout << "[cancel] " << shape[0] << " x " << shape[1] << ": " << img.vertices
              << " vertices, " << traced << " traced\n";
    EXPECT_TRUE(img.cancelled);
    EXPECT_EQ(stop.calls, 1);
    EXPECT_GT(img.vertices, 50000u);
    EXPECT_EQ(traced, c.execution.blockSize);
    EXPECT_EQ(st.stepLimit, img.vertices - traced); // the rest is left untraced
  }
}

// An abort before the trace acts while the beam mesh is laid: a one-column
// or one-row image's mesh follows the short pixel side (here 1.2 x 10^6
// vertices, which were all laid, linked and set up as rays before the first
// poll), and the render returns within one poll's vertices, none traced.
TEST(Imager, CancelActsWhileAThinImagesMeshIsLaid) {
  struct CancelAtOnce : ProgressObserver {
    int calls = 0;
    bool report(double) override {
      ++calls;
      return false;
    }
  };
  const GaussianBump m;
  for (const auto& shape : {std::array<int, 2>{1, 512}, std::array<int, 2>{512, 1}}) {
    ShadowgraphConfig c = baseConfig(shape[0], shape[1], 0.0, 1e-4);
    c.refinement.mode = BeamRefinementMode::Adaptive;
    c.sourceMap = true;
    CancelAtOnce stop;
    const ShadowgraphImage img = renderShadowgraph(m, c, &stop);
    const auto& l = img.launched;
    const double whole = beamMeshSize(l[0], l[1], l[2], l[3], 8e-3 / 512 / 2).vertices();
    std::cout << "[cancel] " << shape[0] << " x " << shape[1] << ": " << img.vertices
              << " vertices laid of " << whole << "\n";
    EXPECT_GT(whole, 10.0 * double(kBeamMeshPoll));
    EXPECT_TRUE(img.cancelled);
    EXPECT_EQ(stop.calls, 1);
    EXPECT_LE(img.vertices, kBeamMeshPoll);
    EXPECT_EQ(img.vertexRays.steps, 0u);
  }
}

TEST(Imager, RejectsBadConfigurations) {
  const GaussianBump m;
  ShadowgraphConfig c = baseConfig(10, 10, 0.0, 1e-4);
  c.width = 0;
  EXPECT_THROW(renderShadowgraph(m, c), InvalidInput);
  c.width = 10;
  c.beamSubdivision = 0;
  EXPECT_THROW(renderShadowgraph(m, c), InvalidInput);
  c.beamSubdivision = 2;
  c.screenDistance = INFINITY;
  EXPECT_THROW(renderShadowgraph(m, c), InvalidInput);
  c.screenDistance = 0;
  c.trace.stepSize = 0;
  EXPECT_THROW(renderShadowgraph(m, c), InvalidInput);
  c.trace.stepSize = 1e-4;
  c.width = c.height = 60000;
  c.beamSubdivision = 8;
  try {
    c.validate();
    ADD_FAILURE() << "no InvalidInput for a render that cannot fit in memory";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("GB"), std::string::npos) << e.what();
  }
}
