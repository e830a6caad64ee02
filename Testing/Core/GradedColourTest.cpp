// The graded filter and the colour wheel (Cutoff.h): closed forms against
// brute force, the graded filter's linear response on the calibration lens
// without saturation, the colour wheel's hue against the deflection's
// direction on a Gaussian phase object, power bookkeeping, refused values.
#include "schlieren/imager/Imager.h"
#include "schlieren/modes/Schlieren.h"
#include "schlieren/optics/Optics.h"

#include "PhaseObjects.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

using namespace schlieren;
using schlieren::testing::errorOf;
using schlieren::testing::expectMentions;
using schlieren::testing::triangleMean;

namespace {

SchlierenSetup graded(SourceShape source, double angleDeg, double width) {
  SchlierenSetup s;
  s.lens.focalLength = 1.0;
  s.cutoff.shape = CutoffShape::GradedFilter;
  s.cutoff.angle = angleDeg * kPi / 180;
  s.cutoff.gradedWidth = width;
  s.source.shape = source;
  s.source.size = 1e-3;
  return s;
}

double closure(const PowerBudget& p) {
  return (p.sensed + p.outside + p.blocked + p.failed + p.lost) / p.source - 1.0;
}

// Hue in radians (-pi .. pi] of an RGB colour, red at 0; NaN for grey.
double hueOf(double r, double g, double b) {
  const double hi = std::max({r, g, b}), lo = std::min({r, g, b}), c = hi - lo;
  if (!(c > 1e-12)) return std::nan("");
  double h; // sextants
  if (hi == r)
    h = std::fmod((g - b) / c + 6.0, 6.0);
  else if (hi == g)
    h = (b - r) / c + 2.0;
  else
    h = (r - g) / c + 4.0;
  const double a = h * kPi / 3.0;
  return a > kPi ? a - 2 * kPi : a;
}

double angleBetween(double a, double b) {
  return std::fabs(std::remainder(a - b, 2 * kPi));
}

} // namespace

TEST(GradedFilter, ClosedFormsMatchBruteForce) {
  std::mt19937 gen(17);
  std::uniform_real_distribution<double> u(-2e-3, 2e-3), l(-1.0, 2.0);
  // The clamped linear mean against a midpoint sum over the triangle.
  double worstMean = 0;
  for (int k = 0; k < 200; ++k) {
    const double la = l(gen), lb = l(gen), lc = l(gen);
    const double brute = triangleMean(400, [&](double wa, double wb, double wc) {
      return std::clamp(wa * la + wb * lb + wc * lc, 0.0, 1.0);
    });
    worstMean = std::max(worstMean, std::fabs(cutoffs::clampedLinearMean(la, lb, lc) - brute));
  }
  std::cout << "[graded] clamped linear mean: max |exact - brute force| " << worstMean << "\n";
  EXPECT_LT(worstMean, 1e-3); // the lattice sum resolves a kink to about 1 / 400
  EXPECT_NEAR(cutoffs::clampedLinearMean(0.2, 0.2, 0.2), 0.2, 1e-15);
  // The passing share: the ramp convolved with the slit or the disc.
  for (SourceShape src : {SourceShape::Slit, SourceShape::Circle}) {
    const ResolvedCutoff r = resolveCutoff(graded(src, 30, 1.6e-3));
    const SourceImage& s = r.source();
    EXPECT_NEAR(r.passing({0, 0}), 0.5, 1e-15);
    double worst = 0;
    for (int k = 0; k < 20; ++k) {
      const Point2 shift{u(gen), u(gen)};
      const int n = 600; // midpoints over the image's box
      double sum = 0;
      long count = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const double a = ((i + 0.5) / n - 0.5) * (src == SourceShape::Slit ? s.length : s.size);
          const double b = ((j + 0.5) / n - 0.5) * s.size;
          if (src == SourceShape::Circle && a * a + b * b > 0.25 * s.size * s.size) continue;
          sum += r.transmission({shift.u + a * s.frame.along.u + b * s.frame.normal.u,
                                 shift.v + a * s.frame.along.v + b * s.frame.normal.v});
          ++count;
        }
      worst = std::max(worst, std::fabs(r.passing(shift) - sum / double(count)));
    }
    std::cout << "[graded] passing share, " << (src == SourceShape::Slit ? "slit" : "circle")
              << ": max |exact - brute force| " << worst << "\n";
    EXPECT_LT(worst, 2e-4);
    EXPECT_TRUE(r.acrossOnly());
  }
  // The beam share is the exact mean of the transmission over the triangle.
  const ResolvedCutoff r = resolveCutoff(graded(SourceShape::Slit, 0, 1e-3));
  const double lv = 0.5 + 1e-4 / 1e-3;
  EXPECT_NEAR(r.beam({0, 1e-4}, {1e-3, 1e-4}, {0, 1e-4}), lv, 1e-12);
  EXPECT_NEAR(r.transmission({0, 1e-4}), lv, 1e-15);
  EXPECT_EQ(r.transmission({0, 1e-3}), 1.0);
  EXPECT_EQ(r.transmission({0, -1e-3}), 0.0);
}

// Linear across its width: I / 0.5 - 1 = 2 f2 eps . normal / W while the
// shifted source image stays inside the ramp, over the whole calibration lens.
TEST(GradedFilter, LinearResponseWithoutSaturationOnCalibrationLens) {
  const schlieren::testing::CalibrationSlab lens;
  const double g = lens.gain(), f2 = 1.0, W = 4e-3;
  ShadowgraphConfig cfg;
  cfg.window = {-0.009, -0.009, 0.009, 0.009};
  cfg.width = cfg.height = 40;
  cfg.trace.stepSize = 5e-4;
  cfg.sourceMap = false;
  for (SourceModel model : {SourceModel::Analytic, SourceModel::Sampled})
    for (double angle : {0.0, 30.0}) {
      SchlierenSetup s = graded(SourceShape::Slit, angle, W);
      s.source.model = model;
      s.source.samples = 64;
      const ShadowgraphImage img = renderSchlieren(lens, cfg, s);
      const double nu = -std::sin(s.cutoff.angle), nv = std::cos(s.cutoff.angle);
      const double slope = -2.0 * f2 * g / W;
      double sxx = 0, sxc = 0, lo = 1, hi = 0;
      for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i) {
          const double q =
              (img.origin[0] + i * img.spacing[0]) * nu + (img.origin[1] + j * img.spacing[1]) * nv;
          const double I = img.irradiance[std::size_t(j * img.width + i)];
          sxx += q * q;
          sxc += q * (I / 0.5 - 1.0);
          lo = std::min(lo, I);
          hi = std::max(hi, I);
        }
      const double measured = sxc / sxx;
      double residual = 0;
      for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i) {
          const double q =
              (img.origin[0] + i * img.spacing[0]) * nu + (img.origin[1] + j * img.spacing[1]) * nv;
          const double C = img.irradiance[std::size_t(j * img.width + i)] / 0.5 - 1.0;
          residual = std::max(residual, std::fabs(C - measured * q));
        }
      const double err = measured / slope - 1.0;
      std::cout << "[graded] " << (model == SourceModel::Analytic ? "analytic" : "sampled(64)")
                << " " << angle << " deg: slope " << measured << " 1/m, expected " << slope
                << ", relative error " << err << "; max |C - fit| " << residual << "; irradiance "
                << lo << " .. " << hi << "\n";
      EXPECT_LT(std::fabs(err), 1e-3);
      EXPECT_LT(residual, 2e-3); // linear everywhere: no pixel saturates
      EXPECT_GT(lo, 0.05);
      EXPECT_LT(hi, 0.95);
      EXPECT_GT(hi - lo, 0.4); // the response spans much of the ramp
      EXPECT_NEAR(closure(img.power), 0.0, 1e-12);
    }
}

// A ramp far wider than any shift (1e9 m): every beam passes half its light,
// so the film is a uniform 0.5 in both source models (the closed form's
// difference of two ramp integrals cancelled to a std of 0.018 here).
TEST(GradedFilter, AVeryWideRampPassesHalfEverywhere) {
  const schlieren::testing::CalibrationSlab lens;
  ShadowgraphConfig cfg;
  cfg.window = {-0.009, -0.009, 0.009, 0.009};
  cfg.width = cfg.height = 24;
  cfg.trace.stepSize = 5e-4;
  cfg.sourceMap = false;
  for (SourceShape shape : {SourceShape::Slit, SourceShape::Circle}) {
    std::vector<double> films[2];
    for (SourceModel model : {SourceModel::Analytic, SourceModel::Sampled}) {
      SchlierenSetup s = graded(shape, 30, 1e9);
      s.source.model = model;
      s.source.samples = 16;
      const ShadowgraphImage img = renderSchlieren(lens, cfg, s);
      double worst = 0;
      for (double I : img.irradiance)
        worst = std::max(worst, std::fabs(I - 0.5));
      std::cout << "[graded] 1e9 m wide, " << (shape == SourceShape::Slit ? "slit" : "circle")
                << ", " << (model == SourceModel::Analytic ? "analytic" : "sampled(16)")
                << ": max |I - 0.5| " << worst << "\n";
      EXPECT_LT(worst, 1e-6);
      films[model == SourceModel::Analytic ? 0 : 1] = img.irradiance;
    }
    double apart = 0;
    for (std::size_t k = 0; k < films[0].size(); ++k)
      apart = std::max(apart, std::fabs(films[0][k] - films[1][k]));
    EXPECT_LT(apart, 1e-6) << "the sampled and analytic models agree";
  }
}

TEST(GradedFilter, BadWidthOrRadiusRefusedByName) {
  for (double bad : {0.0, -1e-3, std::nan(""), double(INFINITY)}) {
    SchlierenSetup s = graded(SourceShape::Slit, 0, bad);
    expectMentions(errorOf([&] { s.validate(); }), {"GradedWidth", "> 0"});
    expectMentions(errorOf([&] { resolveCutoff(s); }), {"GradedWidth"});
    s.cutoff.shape = CutoffShape::ColourWheel;
    s.cutoff.colourWheelRadius = bad;
    expectMentions(errorOf([&] { s.validate(); }), {"ColourWheelRadius", "> 0"});
    // Each is checked only with its own shape.
    s.cutoff.shape = CutoffShape::KnifeEdge;
    EXPECT_EQ(errorOf([&] { s.validate(); }), "");
  }
  EXPECT_STREQ(cutoffName(CutoffShape::GradedFilter), "Graded Filter");
  EXPECT_STREQ(cutoffName(CutoffShape::ColourWheel), "Colour Wheel");
}

TEST(ColourWheel, ColourIsHueOfTheShiftSaturatedAtTheRadius) {
  SchlierenSetup s = graded(SourceShape::Circle, 0, 1e-3);
  s.cutoff.shape = CutoffShape::ColourWheel;
  s.cutoff.colourWheelRadius = 1e-3;
  const cutoffs::ColourWheel w(s.cutoff, SourceImage{});
  const auto red = w.colour({2e-3, 0}), white = w.colour({0, 0}), pale = w.colour({0, 5e-4});
  EXPECT_EQ(red[0], 1.0);
  EXPECT_EQ(red[1], 0.0);
  EXPECT_EQ(red[2], 0.0);
  EXPECT_EQ(white[0] + white[1] + white[2], 3.0);
  EXPECT_NEAR(hueOf(pale[0], pale[1], pale[2]), kPi / 2, 1e-12);
  EXPECT_NEAR(1.0 - std::min({pale[0], pale[1], pale[2]}), 0.5, 1e-12); // saturation
  // The analytic model's quadrature keeps undisturbed light neutral.
  SourceImage disc;
  disc.shape = SourceShape::Circle;
  disc.size = 1.5e-3;
  const auto grey = cutoffs::ColourWheel(s.cutoff, disc).meanColour({0, 0});
  EXPECT_NEAR(grey[0], grey[1], 1e-14);
  EXPECT_NEAR(grey[1], grey[2], 1e-14);
  EXPECT_LT(grey[0], 1.0);
  for (double a = -3.0; a < 3.1; a += 0.25) {
    const auto c = w.colour({1e-3 * std::cos(a), 1e-3 * std::sin(a)});
    EXPECT_LT(angleBetween(hueOf(c[0], c[1], c[2]), a), 1e-12) << a;
  }
}

// On a Gaussian phase object the hue of each pixel's light is the direction
// of its deflection (the source map's), for both source models.
TEST(ColourWheel, HueFollowsTheDeflectionsDirection) {
  const schlieren::testing::GaussianBall ball;
  ShadowgraphConfig cfg;
  cfg.window = {-6e-3, -6e-3, 6e-3, 6e-3};
  cfg.width = cfg.height = 32;
  cfg.trace.stepSize = 4e-4;
  for (SourceModel model : {SourceModel::Analytic, SourceModel::Sampled}) {
    SchlierenSetup s = graded(SourceShape::Circle, 0, 1e-3);
    s.cutoff.shape = CutoffShape::ColourWheel;
    s.cutoff.colourWheelRadius = 1e-4;
    s.source.size = 1e-4;
    s.source.model = model;
    s.source.samples = 64;
    const ShadowgraphImage img = renderSchlieren(ball, cfg, s);
    ASSERT_EQ(img.colour.size(), 3 * img.irradiance.size());
    double worst = 0, sum = 0;
    int counted = 0;
    for (std::size_t k = 0; k < img.irradiance.size(); ++k) {
      const double du = img.deflection[2 * k], dv = img.deflection[2 * k + 1];
      if (std::hypot(du, dv) * s.lens.focalLength < 0.5 * s.cutoff.colourWheelRadius) continue;
      const double I = img.irradiance[k];
      const double h =
          hueOf(img.colour[3 * k] / I, img.colour[3 * k + 1] / I, img.colour[3 * k + 2] / I);
      const double e = angleBetween(h, std::atan2(dv, du));
      worst = std::max(worst, e);
      sum += e;
      ++counted;
    }
    std::cout << "[colour] " << (model == SourceModel::Analytic ? "analytic" : "sampled(64)")
              << ": " << counted << " pixels, hue against atan2(deflection) max "
              << worst * 180 / kPi << " deg, mean " << sum / counted * 180 / kPi << " deg\n";
    EXPECT_GT(counted, 150);
    EXPECT_LT(worst * 180 / kPi, 3.0);
    EXPECT_NEAR(closure(img.power), 0.0, 1e-12);
    EXPECT_EQ(img.power.blocked, 0.0); // a clear filter
  }
}
