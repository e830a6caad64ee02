// The Mach-Zehnder interferometer (Interferometer.h): the exact cosine
// integral over pixel cells, the infinite-fringe interferogram of a Gaussian
// phase object against cos^2(pi OPD / lambda), finite fringes spaced lambda /
// |t|, the power bookkeeping and the refused settings.
#include "schlieren/modes/Interferometer.h"

#include "PhaseObjects.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <vector>

using namespace schlieren;
using schlieren::testing::errorOf;
using schlieren::testing::expectMentions;

namespace {

ShadowgraphConfig film(int n, double half) {
  ShadowgraphConfig c;
  c.window = {-half, -half, half, half};
  c.width = c.height = n;
  c.trace.stepSize = 2e-4;
  return c;
}

double closure(const PowerBudget& p) {
  return (p.sensed + p.outside + p.blocked + p.failed + p.lost) / p.source - 1.0;
}

// Positions along u (m) where row j of the image crosses `level`, by linear
// interpolation between pixel centres.
std::vector<double> crossings(const ShadowgraphImage& img, int j, double level, bool alongU) {
  std::vector<double> x;
  const int n = alongU ? img.width : img.height;
  auto at = [&](int i) {
    return alongU ? img.irradiance[std::size_t(j * img.width + i)]
                  : img.irradiance[std::size_t(i * img.width + j)];
  };
  const double o = img.origin[alongU ? 0 : 1], d = img.spacing[alongU ? 0 : 1];
  for (int i = 0; i + 1 < n; ++i) {
    const double a = at(i) - level, b = at(i + 1) - level;
    if ((a < 0) != (b < 0)) x.push_back(o + (i + a / (a - b)) * d);
  }
  return x;
}

// Mean spacing of alternate crossings (one fringe), m.
double fringeSpacing(const std::vector<double>& x) {
  return 2.0 * (x.back() - x.front()) / double(x.size() - 1);
}

} // namespace

TEST(Interferometer, CosineIntegralOverPixelsIsExact) {
  std::mt19937 gen(21);
  std::uniform_real_distribution<double> u(0.2, 3.8), ph(-40.0, 40.0);
  PixelGrid g;
  g.width = g.height = 4;
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Point2 a{u(gen), u(gen)}, b{u(gen), u(gen)}, c{u(gen), u(gen)};
    const std::array<double, 3> p{ph(gen), ph(gen), ph(gen)};
    std::vector<double> fb(16, 0.0), brute(16, 0.0);
    depositCosine(g, a, b, c, 1.0, p, fb.data(), 0, 4);
    // Midpoints of a fine grid inside the triangle.
    const int S = 1600;
    const double s = signedArea(a, b, c), cell = 4.0 / S;
    for (int j = 0; j < S; ++j)
      for (int i = 0; i < S; ++i) {
        const Point2 q{(i + 0.5) * cell, (j + 0.5) * cell};
        const double wa = signedArea(q, b, c) / s, wb = signedArea(a, q, c) / s, wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        brute[std::size_t(int(q.v) * 4 + int(q.u))] +=
            std::cos(wa * p[0] + wb * p[1] + wc * p[2]) * cell * cell;
      }
    for (std::size_t k = 0; k < 16; ++k)
      worst = std::max(worst, std::fabs(fb[k] - brute[k]));
  }
  std::cout << "[interferometer] cosine integral: max |exact - brute force| " << worst
            << " pixel areas\n";
  EXPECT_LT(worst, 5e-4); // the midpoint grid's resolution of the triangle's edges
  // Constant phase: cos(phase) x the overlap area.
  std::vector<double> fb(16, 0.0);
  depositCosine(g, {0, 0}, {4, 0}, {0, 4}, 2.0, {0.5, 0.5, 0.5}, fb.data(), 0, 4);
  EXPECT_NEAR(fb[0], 2.0 * std::cos(0.5), 1e-14);
  EXPECT_NEAR(fb[3], 2.0 * std::cos(0.5) * 0.5, 1e-14);
}

// Infinite fringe (t = 0): I = [I_obj + 1 + 2 sqrt(I_obj) cos dphi] / 4 with
// I_obj ~ 1 at the mid-plane is cos^2(pi OPD / lambda), compared pixel by pixel
// with its mean over the pixel for the analytic OPD.
TEST(Interferometer, InfiniteFringeFollowsCosSquaredOfTheOpd) {
  InterferometerSetup setup;
  schlieren::testing::GaussianBall ball;
  ball.A = 2.5 * setup.wavelength / (ball.s * std::sqrt(2 * kPi)); // 2.5 fringes at the peak
  const ShadowgraphConfig cfg = film(96, 6e-3);
  const ShadowgraphImage img = renderInterferogram(ball, cfg, setup);
  const int sub = 8;
  double worst = 0, sq = 0, lo = 1, hi = 0;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      double expected = 0;
      for (int b = 0; b < sub; ++b)
        for (int a = 0; a < sub; ++a) {
          const double x = img.origin[0] + (i - 0.5 + (a + 0.5) / sub) * img.spacing[0];
          const double y = img.origin[1] + (j - 0.5 + (b + 0.5) / sub) * img.spacing[1];
          expected += std::pow(std::cos(kPi * ball.opd(x, y) / setup.wavelength), 2);
        }
      expected /= sub * sub;
      const double I = img.irradiance[std::size_t(j * img.width + i)];
      worst = std::max(worst, std::fabs(I - expected));
      sq += (I - expected) * (I - expected);
      lo = std::min(lo, I);
      hi = std::max(hi, I);
    }
  const double rms = std::sqrt(sq / double(img.irradiance.size()));
  std::cout << "[interferometer] infinite fringe, peak OPD 2.5 lambda: max |I - cos^2(pi OPD / "
               "lambda)| "
            << worst << ", RMS " << rms << "; I " << lo << " .. " << hi << "\n";
  EXPECT_LT(worst, 2e-3);
  EXPECT_LT(hi - lo, 1.0 + 1e-2);
  EXPECT_GT(hi - lo, 0.95); // dark and bright fringes both resolved
  EXPECT_NEAR(closure(img.power), 0.0, 1e-12);
  // The source map's OPD is the analytic one.
  double opdErr = 0;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i)
      opdErr =
          std::max(opdErr, std::fabs(img.opticalPathDifference[std::size_t(j * img.width + i)] -
                                     ball.opd(img.origin[0] + i * img.spacing[0],
                                              img.origin[1] + j * img.spacing[1])));
  std::cout << "[interferometer] source map OPD: max error " << opdErr / setup.wavelength
            << " wavelengths\n";
  EXPECT_LT(opdErr, 0.01 * setup.wavelength);
}

// A tilted reference gives straight fringes spaced lambda / |t| across
// undisturbed light; over whole fringes the mean is 1 / 2.
TEST(Interferometer, FiniteFringesAreSpacedLambdaOverTilt) {
  schlieren::testing::GaussianBall empty;
  empty.A = 0;
  const double half = 6e-3;
  for (const std::array<double, 2> spacing :
       {std::array<double, 2>{1e-3, INFINITY}, std::array<double, 2>{0.8e-3, 1.2e-3}}) {
    InterferometerSetup setup;
    setup.tilt = {setup.wavelength / spacing[0], setup.wavelength / spacing[1]};
    const ShadowgraphImage img = renderInterferogram(empty, film(120, half), setup);
    const double t = std::hypot(setup.tilt[0], setup.tilt[1]);
    const std::vector<double> xu = crossings(img, img.height / 2, 0.5, true);
    const double su = fringeSpacing(xu);
    double measured = su;
    if (setup.tilt[1] > 0) {
      const double sv = fringeSpacing(crossings(img, img.width / 2, 0.5, false));
      measured = 1.0 / std::hypot(1.0 / su, 1.0 / sv); // across the fringes
    }
    const double expected = setup.wavelength / t, err = measured / expected - 1.0;
    double mean = 0;
    for (double I : img.irradiance)
      mean += I / double(img.irradiance.size());
    std::cout << "[interferometer] tilt (" << setup.tilt[0] << ", " << setup.tilt[1]
              << ") rad: fringe spacing " << measured << " m, lambda / |t| " << expected
              << ", relative error " << err << "; mean irradiance " << mean << "\n";
    EXPECT_LT(std::fabs(err), 1e-4);
    EXPECT_NEAR(closure(img.power), 0.0, 1e-12);
    if (setup.tilt[1] == 0) {
      EXPECT_NEAR(mean, 0.5, 1e-9); // 12 whole fringes across the film
    }
  }
  // In phase, undisturbed: 1 everywhere.
  const ShadowgraphImage flat = renderInterferogram(empty, film(16, half), InterferometerSetup{});
  for (double I : flat.irradiance)
    EXPECT_NEAR(I, 1.0, 1e-12);
}

// Fringes the pixels resolve are not counted as aliased; the same ball with
// 100 times the path (250 waves) at 24 x 24 pixels is, and so is a tilt of
// more than half a wave a pixel across undisturbed light.
TEST(Interferometer, AliasedFringesAreCounted) {
  InterferometerSetup setup;
  schlieren::testing::GaussianBall ball;
  ball.A = 2.5 * setup.wavelength / (ball.s * std::sqrt(2 * kPi));
  const ShadowgraphImage resolved = renderInterferogram(ball, film(96, 6e-3), setup);
  EXPECT_EQ(resolved.aliasedFringeBeams, 0u);
  EXPECT_GT(resolved.fringeWavesPerPixel, 0.05);
  EXPECT_LT(resolved.fringeWavesPerPixel, 0.5);
  ball.A *= 100;
  const ShadowgraphImage aliased = renderInterferogram(ball, film(24, 6e-3), setup);
  std::cout << "[interferometer] 250 waves at 24 x 24: " << aliased.aliasedFringeBeams
            << " aliased beams, up to " << aliased.fringeWavesPerPixel << " waves a pixel\n";
  EXPECT_GT(aliased.aliasedFringeBeams, 100u);
  EXPECT_GT(aliased.fringeWavesPerPixel, 5.0);
  schlieren::testing::GaussianBall empty;
  empty.A = 0;
  const ShadowgraphConfig c = film(16, 6e-3); // pixels of 0.75 mm
  setup.tilt = {0.6 * setup.wavelength / 0.75e-3, 0};
  const ShadowgraphImage tilted = renderInterferogram(empty, c, setup);
  EXPECT_GT(tilted.aliasedFringeBeams, 0u);
  EXPECT_NEAR(tilted.fringeWavesPerPixel, 0.6, 1e-9);
  setup.tilt = {0.4 * setup.wavelength / 0.75e-3, 0};
  EXPECT_EQ(renderInterferogram(empty, c, setup).aliasedFringeBeams, 0u);
}

TEST(Interferometer, BadSettingsRefusedByName) {
  schlieren::testing::GaussianBall ball;
  for (double bad : {0.1e-6, 3e-6, std::nan("")}) {
    InterferometerSetup s;
    s.wavelength = bad;
    expectMentions(errorOf([&] { renderInterferogram(ball, film(8, 1e-3), s); }),
                   {"Wavelength", "m, got"});
  }
  for (double bad : {0.2, -1.0, std::nan(""), double(INFINITY)}) {
    InterferometerSetup s;
    s.tilt = {0.0, bad};
    expectMentions(errorOf([&] { renderInterferogram(ball, film(8, 1e-3), s); }),
                   {"ReferenceTilt", "rad, got 0"});
  }
}
