// Background-oriented schlieren (Bos.h): a uniform deflection eps shows the
// background shifted by BackgroundDistance x eps (against the exact pixel
// means of the shifted pattern, and by cross-correlation with the
// reference), undisturbed light shows the reference, the dots do not depend
// on the thread count, an image background, refused settings.
#include "schlieren/modes/Bos.h"
#include "schlieren/medium/AnalyticMedia.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace schlieren;
using schlieren::testing::errorOf;
using schlieren::testing::expectMentions;

namespace {

LinearGradientMedium slab(double gy) {
  LinearGradientMedium m;
  m.g = {0.0, gy, 0.0};
  m.box = {{-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01}};
  return m;
}

ShadowgraphConfig camera(int n) {
  ShadowgraphConfig c;
  c.width = c.height = n;
  c.trace.stepSize = 1e-3;
  c.sourceMap = false;
  return c;
}

// The pattern's exact mean over pixel (i, j)'s square moved by (su, sv).
double shiftedPixelMean(const ShadowgraphImage& img, const CellField& lat, int i, int j, double su,
                        double sv) {
  const double u0 = -0.5 * img.width * img.spacing[0] + i * img.spacing[0] + su;
  const double v0 = -0.5 * img.height * img.spacing[1] + j * img.spacing[1] + sv;
  const double u1 = u0 + img.spacing[0], v1 = v0 + img.spacing[1];
  return 0.5 * (latticeMean({u0, v0}, {u1, v0}, {u1, v1}, lat) +
                latticeMean({u0, v0}, {u1, v1}, {u0, v1}, lat));
}

// The integer shift (du, dv) maximising sum I(x) R(x + d) over the interior,
// refined by a parabola through the peak and its neighbours on each axis.
std::array<double, 2> correlationShift(const ShadowgraphImage& img, int reach) {
  const int w = img.width, h = img.height, border = reach + 2;
  auto score = [&](int du, int dv) {
    double s = 0, mi = 0, mr = 0;
    int n = 0;
    for (int j = border; j < h - border; ++j)
      for (int i = border; i < w - border; ++i) {
        mi += img.irradiance[std::size_t(j * w + i)];
        mr += img.referenceIrradiance[std::size_t((j + dv) * w + i + du)];
        ++n;
      }
    mi /= n, mr /= n;
    for (int j = border; j < h - border; ++j)
      for (int i = border; i < w - border; ++i)
        s += (img.irradiance[std::size_t(j * w + i)] - mi) *
             (img.referenceIrradiance[std::size_t((j + dv) * w + i + du)] - mr);
    return s;
  };
  int bu = 0, bv = 0;
  double best = -1e300;
  for (int dv = -reach; dv <= reach; ++dv)
    for (int du = -reach; du <= reach; ++du)
      if (score(du, dv) > best) best = score(du, dv), bu = du, bv = dv;
  auto peak = [](double m, double c, double p) { return 0.5 * (m - p) / (m - 2 * c + p); };
  return {bu + peak(score(bu - 1, bv), best, score(bu + 1, bv)),
          bv + peak(score(bu, bv - 1), best, score(bu, bv + 1))};
}

} // namespace

// A linear index gradient across the view deflects every ray by eps = g D /
// n0; seen from the camera the background moves by B eps towards the gradient.
TEST(Bos, UniformDeflectionShiftsTheBackgroundByDistanceTimesEps) {
  const int n = 96;
  const double B = 0.5, D = 0.02, pixel = 0.02 / n;
  const double gy = 2.3 * pixel / (B * D); // a shift of 2.3 pixels
  BosSetup setup;
  setup.backgroundDistance = B;
  setup.pattern.seed = 3;
  const ShadowgraphImage img = renderBos(slab(gy), camera(n), setup);
  const double shift = B * gy * D; // B eps, n0 = 1
  const CellField lat = detail::patternLattice(setup.pattern, {-0.01, -0.01, 0.01, 0.01}, pixel);
  double worst = 0, worstRef = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::size_t k = std::size_t(j * n + i);
      // The border pixels hold beams across the slab's side faces, where the
      // shift falls to 0 outside it.
      if (i > 0 && j > 0 && i < n - 1 && j < n - 1)
        worst = std::max(worst,
                         std::fabs(img.irradiance[k] - shiftedPixelMean(img, lat, i, j, 0, shift)));
      worstRef = std::max(
          worstRef, std::fabs(img.referenceIrradiance[k] - shiftedPixelMean(img, lat, i, j, 0, 0)));
    }
  const std::array<double, 2> s = correlationShift(img, 4);
  std::cout << "[bos] eps " << gy * D << " rad, B eps = " << shift / pixel
            << " pixels: max |I - pattern mean over the shifted pixel| " << worst << ", reference "
            << worstRef << "; cross-correlation shift (" << s[0] << ", " << s[1]
            << ") pixels, error " << std::hypot(s[0], s[1] - shift / pixel) << " pixels\n";
  EXPECT_LT(worstRef, 1e-12);
  const PowerBudget& p = img.power;
  EXPECT_NEAR((p.sensed + p.outside + p.failed) / p.source, 1.0, 1e-12);
  EXPECT_NEAR(p.sensed, 0.02 * 0.02, 1e-12 * p.source); // the film, covered once
  EXPECT_LT(worst, 3e-3); // the shift varies by 1e-4 of itself with n across the slab
  // The three-point parabola of the correlation peak locks towards whole pixels.
  EXPECT_LT(std::hypot(s[0], s[1] - shift / pixel), 0.1);
}

TEST(Bos, UndisturbedLightShowsTheReferenceForAnyThreadCount) {
  BosSetup setup;
  setup.pattern.dotSize = 2.5e-4;
  setup.pattern.dotDensity = 0.3;
  setup.pattern.seed = 11;
  const ShadowgraphImage flat = renderBos(slab(0.0), camera(40), setup);
  double worst = 0, mean = 0;
  for (std::size_t k = 0; k < flat.irradiance.size(); ++k) {
    worst = std::max(worst, std::fabs(flat.irradiance[k] - flat.referenceIrradiance[k]));
    mean += flat.referenceIrradiance[k] / double(flat.irradiance.size());
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(mean, 0.7, 0.05); // white where there is no dot
  ShadowgraphConfig serial = camera(40), threads = camera(40);
  serial.execution.threads = 1;
  threads.execution.threads = 2;
  const ShadowgraphImage a = renderBos(slab(0.5), serial, setup);
  const ShadowgraphImage b = renderBos(slab(0.5), threads, setup);
  EXPECT_EQ(a.irradiance, b.irradiance);
  EXPECT_EQ(a.referenceIrradiance, b.referenceIrradiance);
  EXPECT_NE(a.irradiance, a.referenceIrradiance);
}

TEST(Bos, ImageBackgroundIsStretchedOverTheFilm) {
  BosSetup setup;
  setup.pattern.imageWidth = 4;
  setup.pattern.imageHeight = 2;
  setup.pattern.image = {0, 0.25, 0.5, 0.75, 1, 1, 1, 1};
  const ShadowgraphImage img = renderBos(slab(0.0), camera(8), setup);
  // Pixel (i, j) of 8 x 8 lies inside image pixel (i / 2, j / 4).
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i)
      EXPECT_NEAR(img.referenceIrradiance[std::size_t(j * 8 + i)],
                  setup.pattern.image[std::size_t((j / 4) * 4 + i / 2)], 1e-12);
}

TEST(Bos, BadSettingsRefusedByName) {
  const LinearGradientMedium m = slab(0.0);
  auto refused = [&](const BosSetup& s, const std::vector<std::string>& words) {
    expectMentions(errorOf([&] { renderBos(m, camera(8), s); }), words);
  };
  for (double bad : {0.0, -1.0, std::nan(""), double(INFINITY)}) {
    BosSetup s;
    s.backgroundDistance = bad;
    refused(s, {"BackgroundDistance", "> 0"});
  }
  BosSetup inside;
  inside.backgroundDistance = 0.005; // the volume is 0.02 deep
  refused(inside, {"BackgroundDistance", "half the volume's depth", "0.01", "got 0.005"});
  BosSetup s;
  s.pattern.dotSize = -1e-3;
  refused(s, {"DotSize", ">= 0", "-0.001"});
  s.pattern.dotSize = std::nan("");
  refused(s, {"DotSize"});
  s.pattern.dotSize = 1e-300; // far below a pixel: refused, not 1e300 cells
  refused(s, {"DotSize", "1/1000 of a pixel", "1e-300"});
  // Above 1/1000 of a pixel, but 4e8 dots under a 32 x 32 film to clip every
  // beam against (a minute's work): refused by count, with the smallest size.
  s.pattern.dotSize = 1e-6;
  expectMentions(errorOf([&] { renderBos(m, camera(32), s); }),
                 {"DotSize 1e-06 m", "4.0004e+08 dots under the film", "at least 2e-06 m"});

  s = BosSetup{};
  s.pattern.dotDensity = 1.5;
  refused(s, {"DotDensity", "0 .. 1", "1.5"});
  s = BosSetup{};
  s.pattern.seed = -2;
  refused(s, {"PatternSeed", "-2"});
  s = BosSetup{};
  s.pattern.imageWidth = 3;
  s.pattern.imageHeight = 2;
  s.pattern.image = {0.5, 0.5};
  refused(s, {"BackgroundImage", "3 x 2", "2 values"});
  s.pattern.image = {0, 0, 0, 0, 2, 0};
  refused(s, {"BackgroundImage", "0 .. 1", "got 2"});
}
