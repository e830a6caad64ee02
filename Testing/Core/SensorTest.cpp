// The camera model (Sensor.h): shot noise against Poisson statistics, read
// noise against its variance, the gamma law, saturation without wrap-around,
// noise that depends on the seed and the pixel only, the fill factor on a sharp
// edge against its exact coverage, and every bad setting refused.
#include "schlieren/sensor/Sensor.h"
#include "schlieren/imager/Imager.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/scene/Scene.h"
#include "schlieren/sensor/Rasterizer.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

using namespace schlieren;
using schlieren::testing::expectThrowsWith;

namespace {

constexpr std::size_t kPixels = 512 * 512;

struct Moments {
  double mean = 0, variance = 0;
};

template <class F> Moments moments(std::size_t n, const F& value) {
  double sum = 0, sum2 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = value(k);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / double(n);
  return {mean, (sum2 - double(n) * mean * mean) / double(n - 1)};
}

// A sensor whose counts are its electrons (16 bits, a full well of 65535,
// gamma 1), so counts carry the noise unscaled.
SensorSettings unitGain() {
  SensorSettings s;
  s.bitDepth = 16;
  s.fullWellCapacity = 65535;
  return s;
}

} // namespace

TEST(Sensor, ShotNoiseIsPoissonOnUndisturbedLight) {
  // The defaults: undisturbed light (I = 1) collects 0.5 x 20000 electrons.
  const SensorSettings s;
  const double mean = s.backgroundLevel * s.fullWellCapacity;
  const Moments e = moments(kPixels, [&](std::size_t k) { return pixelElectrons(s, 1.0, k); });
  // Standard errors of the mean and of the variance for n Poisson samples.
  const double n = double(kPixels), seMean = std::sqrt(mean / n),
               seVar = std::sqrt((mean + 2 * mean * mean * n / (n - 1)) / n);
  std::cout << "[Sensor] shot noise at " << mean << " e: mean " << e.mean << " (Poisson " << mean
            << ", " << (e.mean - mean) / seMean << " s.e.), variance " << e.variance << " ("
            << (e.variance - mean) / seVar << " s.e.), " << kPixels << " pixels\n";
  EXPECT_NEAR(e.mean, mean, 5 * seMean);
  EXPECT_NEAR(e.variance, mean, 5 * seVar);
  // Through the counts at the defaults (12 bits): 4095 / 20000 counts per electron.
  const double gain = 4095.0 / 20000.0;
  const Moments c = moments(kPixels, [&](std::size_t k) {
    return double(countsFromElectrons(s, pixelElectrons(s, 1.0, k)));
  });
  std::cout << "[Sensor] counts: mean " << c.mean << " (expected " << gain * mean << "), variance "
            << c.variance << " (expected " << gain * gain * mean + 1.0 / 12 << " with rounding)\n";
  EXPECT_NEAR(c.mean, gain * mean, 5 * gain * seMean + 0.01);
  EXPECT_NEAR(c.variance, gain * gain * mean + 1.0 / 12, 5 * gain * gain * seVar + 0.1);
}

TEST(Sensor, ShotNoiseIsPoissonAtLowLight) {
  // A mean of 3.7 electrons: the inversion branch, exact integers.
  SensorSettings s = unitGain();
  s.fullWellCapacity = 37;
  s.backgroundLevel = 0.1;
  const double mean = 3.7, n = double(kPixels);
  std::size_t zeros = 0;
  const Moments e = moments(kPixels, [&](std::size_t k) {
    const double x = pixelElectrons(s, 1.0, k);
    EXPECT_EQ(x, std::floor(x));
    zeros += x == 0;
    return x;
  });
  const double p0 = std::exp(-mean), seP0 = std::sqrt(p0 * (1 - p0) / n);
  std::cout << "[Sensor] shot noise at 3.7 e: mean " << e.mean << ", variance " << e.variance
            << ", P(0) " << double(zeros) / n << " (Poisson " << p0 << ")\n";
  EXPECT_NEAR(e.mean, mean, 5 * std::sqrt(mean / n));
  EXPECT_NEAR(e.variance, mean, 5 * std::sqrt((mean + 2 * mean * mean) / n));
  EXPECT_NEAR(double(zeros) / n, p0, 5 * seP0);
}

TEST(Sensor, NeighbouringPixelsAreUncorrelated) {
  const SensorSettings s;
  const double mean = 10000;
  double cov = 0;
  for (std::size_t k = 0; k + 1 < kPixels; ++k)
    cov += (pixelElectrons(s, 1.0, k) - mean) * (pixelElectrons(s, 1.0, k + 1) - mean);
  const double r = cov / double(kPixels - 1) / mean;
  std::cout << "[Sensor] correlation of neighbouring pixels " << r << "\n";
  EXPECT_LT(std::fabs(r), 5.0 / std::sqrt(double(kPixels)));
}

TEST(Sensor, ReadNoiseVariance) {
  SensorSettings s = unitGain();
  s.shotNoise = false;
  s.readNoise = 5.0;
  s.backgroundLevel = 30000.0 / 65535.0;                   // 30000 electrons at I = 1
  const double n = double(kPixels), var = 25.0 + 1.0 / 12; // with the counts' rounding
  const Moments c = moments(kPixels, [&](std::size_t k) {
    return double(countsFromElectrons(s, pixelElectrons(s, 1, k)));
  });
  std::cout << "[Sensor] read noise 5 e RMS: counts mean " << c.mean << ", variance " << c.variance
            << " (expected " << var << ")\n";
  EXPECT_NEAR(c.mean, 30000.0, 5 * std::sqrt(var / n));
  EXPECT_NEAR(c.variance, var, 5 * var * std::sqrt(2 / n));
}

TEST(Sensor, SameSeedSameCountsForAnyThreadCount) {
  SensorSettings s;
  s.readNoise = 3;
  std::vector<double> irradiance(kPixels);
  for (std::size_t k = 0; k < kPixels; ++k)
    irradiance[k] = 1.0 + 0.5 * std::sin(0.001 * double(k));
  ExecutionSettings one, two;
  one.threads = 1;
  two.threads = 2;
  const std::vector<std::uint16_t> a = recordCounts(s, irradiance, one);
  const std::vector<std::uint16_t> b = recordCounts(s, irradiance, two);
  EXPECT_EQ(a, b);
  s.noiseSeed = 1;
  const std::vector<std::uint16_t> c = recordCounts(s, irradiance, two);
  std::size_t differ = 0;
  for (std::size_t k = 0; k < kPixels; ++k)
    differ += a[k] != c[k];
  std::cout << "[Sensor] seeds 0 and 1 differ in " << differ << " of " << kPixels << " pixels\n";
  // About 2 % of pixels agree by chance at 20 counts RMS.
  EXPECT_GT(differ, kPixels * 9 / 10);
}

TEST(Sensor, GammaLaw) {
  SensorSettings s;
  s.shotNoise = false;
  s.backgroundLevel = 1.0;
  // s = I, counts = round(4095 s^gamma): 0.64^0.5 = 0.8, 0.25^0.5 = 0.5.
  s.gamma = 0.5;
  EXPECT_EQ(countsFromElectrons(s, pixelElectrons(s, 0.64, 0)), 3276);
  EXPECT_EQ(countsFromElectrons(s, pixelElectrons(s, 0.25, 0)), 2048); // 2047.5 rounds up
  s.gamma = 2.0;
  EXPECT_EQ(countsFromElectrons(s, pixelElectrons(s, 0.5, 0)), 1024); // 1023.75
  s.gamma = 1.0;
  s.bitDepth = 8;
  EXPECT_EQ(countsFromElectrons(s, pixelElectrons(s, 0.5, 0)), 128); // 127.5
  // Monotonic in I, and gamma < 1 lifts the shadows.
  s.bitDepth = 12;
  for (double gamma : {0.45, 1.0, 2.2}) {
    s.gamma = gamma;
    int last = -1;
    for (int k = 0; k <= 100; ++k) {
      const double I = k / 100.0;
      const int counts = countsFromElectrons(s, pixelElectrons(s, I, 0));
      EXPECT_NEAR(counts, 4095 * std::pow(I, gamma), 0.5 + 1e-9);
      EXPECT_GE(counts, last);
      last = counts;
    }
  }
}

// A uniform film whose irradiance carries round-off about 1 at the default
// level (0.5 x 4095 = 2047.5, a half): one count value, not 2047 and 2048.
TEST(Sensor, HalvesRoundAlikeThroughRoundOff) {
  SensorSettings s;
  s.shotNoise = false;
  const std::vector<double> film = {1.0, 1.0 - 2.2e-16, 1.0 + 2.2e-16, 1.0 - 1e-13, 1.0 + 1e-13};
  const std::vector<std::uint16_t> counts = recordCounts(s, film, ExecutionSettings{});
  for (std::uint16_t c : counts)
    EXPECT_EQ(c, 2048);
  // Beyond round-off the nearest count wins as before.
  EXPECT_EQ(countsFromElectrons(s, pixelElectrons(s, 1.0 - 1e-6, 0)), 2047); // 2047.4980
  EXPECT_EQ(countsFromElectrons(s, pixelElectrons(s, 1.0 + 1e-6, 0)), 2048);
}

TEST(Sensor, ClipsAtFullScaleWithoutWrapAround) {
  for (int bits : {8, 10, 12, 14, 16}) {
    SensorSettings s;
    s.bitDepth = bits;
    s.readNoise = 50;
    const int top = (1 << bits) - 1;
    for (double I : {2.5, 10.0, 1e6, 1e300}) { // 2.5: 25000 e, 33 sigma above full scale
      for (std::uint64_t k = 0; k < 64; ++k)
        ASSERT_EQ(countsFromElectrons(s, pixelElectrons(s, I, k)), top) << bits << " bits, I " << I;
    }
    // In the dark, read noise goes negative: counts stay at 0, not at the top.
    int zeros = 0;
    for (std::uint64_t k = 0; k < 1000; ++k) {
      const int c = countsFromElectrons(s, pixelElectrons(s, 0.0, k));
      ASSERT_LT(c, top / 2) << bits << " bits";
      zeros += c == 0;
    }
    EXPECT_GT(zeros, 400); // half the draws are negative
  }
}

TEST(Sensor, FillFactorOnASharpEdgeAgainstExactCoverage) {
  // Light of irradiance 1 over u < 3.3 pixels (a rectangle as two triangles)
  // on 8 x 4 unit pixels; each pixel senses a centred square of side 0.7.
  PixelGrid g;
  g.width = 8;
  g.height = 4;
  const double edge = 3.3, side = 0.7;
  for (double fill : {1.0, side * side}) {
    g.fillFactor = fill;
    std::vector<double> fb(32, 0.0);
    const Point2 a{-10, -10}, b{edge, -10}, c{edge, 10}, d{-10, 10};
    depositBox(g, a, b, c, signedArea(a, b, c), fb.data(), 0, 4);
    depositBox(g, a, c, d, signedArea(a, c, d), fb.data(), 0, 4);
    const double lo = 0.5 * (1 - std::sqrt(fill));
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 8; ++i) {
        // Irradiance recorded: the lit share of the sensitive square.
        const double exact = std::fmin(std::fmax((edge - (i + lo)) / (1 - 2 * lo), 0.0), 1.0);
        EXPECT_NEAR(fb[std::size_t(j * 8 + i)] / fill, exact, 1e-12) << i << " " << j;
      }
    std::cout << "[Sensor] fill factor " << fill << ": the edge pixel records " << fb[3] / fill
              << "\n";
  }
  // Impulse sampling samples the centre, which every sensitive square holds.
  std::vector<double> fb(32, 0.0);
  const Point2 a{-10, -10}, b{edge, -10}, c{edge, 10};
  depositImpulse(g, a, b, c, signedArea(a, b, c), fb.data(), 0, 4);
  EXPECT_NEAR(fb[0] / g.fillFactor, 1.0, 1e-12);
}

TEST(Sensor, FillFactorKeepsUndisturbedLightAtOne) {
  // A uniform medium: every pixel's sensitive square sees irradiance 1.
  struct Uniform {
    MediumSample sample(const Vec3&) const { return {1.0003, {}}; }
    Box bounds() const { return {{-1e-3, -1e-3, -1e-3}, {1e-3, 1e-3, 1e-3}}; }
    double ambientIndex() const { return 1.0003; }
  };
  ShadowgraphConfig c;
  c.width = c.height = 20;
  c.screenDistance = 0.1;
  c.trace.stepSize = 1e-4;
  c.sourceMap = false;
  c.fillFactor = 0.3;
  const ShadowgraphImage img = renderShadowgraph(Uniform{}, c);
  for (double I : img.irradiance)
    ASSERT_NEAR(I, 1.0, 1e-12);
  const PowerBudget& p = img.power;
  EXPECT_NEAR(p.sensed + p.outside + p.blocked + p.failed + p.lost, p.source, 1e-12 * p.source);
  c.fillFactor = 0.0;
  schlieren::testing::expectThrowsWith([&] { renderShadowgraph(Uniform{}, c); }, {"fill factor"});
}

TEST(Sensor, RefusesBadSettings) {
  auto refused = [](auto change, std::vector<std::string> words) {
    Scene scene;
    scene.sensor = SensorType::Camera;
    change(scene.camera);
    expectThrowsWith([&] { validateScene(scene); }, words);
  };
  refused([](SensorSettings& s) { s.bitDepth = 7; }, {"BitDepth", "8, 10, 12, 14 or 16", "7"});
  refused([](SensorSettings& s) { s.bitDepth = 9; }, {"BitDepth", "9"});
  refused([](SensorSettings& s) { s.fullWellCapacity = -1; }, {"FullWellCapacity", "-1"});
  refused([](SensorSettings& s) { s.fullWellCapacity = NAN; }, {"FullWellCapacity", "nan"});
  refused([](SensorSettings& s) { s.backgroundLevel = 1.5; }, {"BackgroundLevel", "<= 1", "1.5"});
  refused([](SensorSettings& s) { s.backgroundLevel = 0; }, {"BackgroundLevel", "> 0"});
  refused([](SensorSettings& s) { s.gamma = 0; }, {"Gamma", "> 0", "0"});
  refused([](SensorSettings& s) { s.readNoise = -2; }, {"ReadNoise", ">= 0", "-2"});
  refused([](SensorSettings& s) { s.fillFactor = 0; }, {"FillFactor", "> 0", "0"});
  refused([](SensorSettings& s) { s.fillFactor = 1.2; }, {"FillFactor", "<= 1", "1.2"});
  // The irradiance sensor ignores the camera's settings.
  Scene scene;
  scene.camera.bitDepth = 7;
  EXPECT_NO_THROW(validateScene(scene));
  scene.sensor = SensorType(2);
  expectThrowsWith([&] { validateScene(scene); }, {"Sensor", "Camera", "2"});
  // So does the core's own entry point, and a bad irradiance.
  SensorSettings s;
  expectThrowsWith([&] { recordCounts(s, {1.0, NAN}); }, {"irradiance", "pixel 1", "nan"});
  s.bitDepth = 7;
  expectThrowsWith([&] { recordCounts(s, {1.0}); }, {"BitDepth"});
}

TEST(Sensor, GreyRangePutsUndisturbedLightAtMidGrey) {
  Scene scene;
  scene.mode = ImagingMode::Shadowgraph;
  EXPECT_EQ(greyRange(scene), (std::array<double, 2>{0, 2}));
  scene.mode = ImagingMode::Schlieren;
  scene.bench.cutoff.blockedFraction = 0.3; // knife edge, slit: background 0.7
  EXPECT_NEAR(greyRange(scene)[1], 1.4, 1e-12);
  scene.bench.source.shape = SourceShape::Circle;
  EXPECT_NEAR(greyRange(scene)[1], 1.4, 1e-9);
  scene.bench.cutoff.shape = CutoffShape::CircularStop; // dark field
  EXPECT_EQ(greyRange(scene), (std::array<double, 2>{0, 1}));
  scene.bench.cutoff.shape = CutoffShape::None;
  EXPECT_EQ(greyRange(scene), (std::array<double, 2>{0, 2}));
  scene.sensor = SensorType::Camera;
  scene.camera.bitDepth = 10;
  EXPECT_EQ(greyRange(scene), (std::array<double, 2>{0, 1023}));
  scene.camera.bitDepth = 7; // refused: the default range
  EXPECT_EQ(greyRange(scene), (std::array<double, 2>{0, 2}));
}
