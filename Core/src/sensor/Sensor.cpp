#include "schlieren/sensor/Sensor.h"
#include "support/Describe.h"

#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Parallel.h"

#include <cmath>
#include <sstream>

namespace schlieren {

namespace {

constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
constexpr double kMaxFullWell = 1e9;

// SplitMix64's output function: a bijection that scrambles every bit.
std::uint64_t scramble(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

[[noreturn]] void refuse(const char* name, const char* range, double value) {
  std::ostringstream s;
  s << name << " must be " << range << ", got " << detail::formatValue(value);
  throw InvalidInput(s.str());
}

// log(k!) without std::lgamma, which writes the global signgam (a data race
// across threads): the product below 16, Stirling's series above (error below
// 1e-13 there).
double logFactorial(double k) {
  if (k < 16) {
    double p = 1.0;
    for (int i = 2; i <= int(k); ++i)
      p *= i;
    return std::log(p);
  }
  const double r = 1.0 / k, r2 = r * r;
  return k * std::log(k) - k + 0.5 * std::log(2.0 * kPi * k) +
         r * (1.0 / 12.0 - r2 * (1.0 / 360.0 - r2 / 1260.0));
}

} // namespace

void SensorSettings::validate() const {
  if (bitDepth != 8 && bitDepth != 10 && bitDepth != 12 && bitDepth != 14 && bitDepth != 16)
    refuse("BitDepth", "8, 10, 12, 14 or 16 bits", bitDepth);
  if (!(fullWellCapacity > 0 && fullWellCapacity <= kMaxFullWell))
    refuse("FullWellCapacity", "> 0 and <= 1e9 electrons", fullWellCapacity);
  if (!(backgroundLevel > 0 && backgroundLevel <= 1))
    refuse("BackgroundLevel", "> 0 and <= 1 (a share of full scale)", backgroundLevel);
  if (!(std::isfinite(gamma) && gamma > 0)) refuse("Gamma", "finite and > 0", gamma);
  if (!(std::isfinite(readNoise) && readNoise >= 0))
    refuse("ReadNoise", "finite and >= 0 electrons RMS", readNoise);
  if (!(fillFactor > 0 && fillFactor <= 1))
    refuse("FillFactor", "> 0 and <= 1 (a share of the pixel's area)", fillFactor);
}

PixelNoise::PixelNoise(int seed, std::uint64_t pixel, std::uint64_t channel)
    : key_(scramble(scramble(scramble(std::uint64_t(std::uint32_t(seed)) + kGolden) ^ pixel) +
                    channel * kGolden)) {}

double PixelNoise::uniform() {
  // SplitMix64 from the key: draw k is scramble(key + (k + 1) golden).
  const std::uint64_t x = scramble(key_ + (++counter_) * kGolden);
  return (double(x >> 11) + 0.5) * 0x1p-53;
}

double PixelNoise::normal() {
  const double r = std::sqrt(-2.0 * std::log(uniform()));
  return r * std::cos(2.0 * kPi * uniform());
}

double PixelNoise::poisson(double mean) {
  if (!(mean > 0)) return 0.0;
  if (mean < 10) { // inversion: the first k whose cumulative probability reaches u
    const double u = uniform();
    double p = std::exp(-mean), cumulative = p;
    int k = 0;
    while (u > cumulative && k < 200) {
      ++k;
      p *= mean / k;
      cumulative += p;
    }
    return k;
  }
  // Hormann (1993), "The transformed rejection method for generating Poisson
  // random variables", algorithm PTRS: exact for mean >= 10.
  const double s = std::sqrt(mean), logMean = std::log(mean);
  const double b = 0.931 + 2.53 * s, a = -0.059 + 0.02483 * b;
  const double invAlpha = 1.1239 + 1.1328 / (b - 3.4), vr = 0.9277 - 3.6224 / (b - 2.0);
  for (;;) {
    const double u = uniform() - 0.5, v = uniform(), us = 0.5 - std::fabs(u);
    const double k = std::floor((2.0 * a / us + b) * u + mean + 0.43);
    if (us >= 0.07 && v <= vr) return k;
    if (k < 0 || (us < 0.013 && v > us)) continue;
    if (std::log(v * invAlpha / (a / (us * us) + b)) <= -mean + k * logMean - logFactorial(k))
      return k;
  }
}

double pixelElectrons(const SensorSettings& s, double irradiance, std::uint64_t pixel) {
  const double mean = s.backgroundLevel * s.fullWellCapacity * irradiance;
  double e = mean;
  // Far above full scale (a mean over 4 x FullWellCapacity + 1000) a Poisson
  // draw falls to full scale with a probability below e^-990: the pixel
  // saturates either way, and the draw's cost and round-off are avoided.
  if (s.shotNoise && mean <= 4.0 * s.fullWellCapacity + 1000.0)
    e = PixelNoise(s.noiseSeed, pixel, 0).poisson(mean);
  if (s.readNoise > 0) e += s.readNoise * PixelNoise(s.noiseSeed, pixel, 1).normal();
  return e;
}

std::uint16_t countsFromElectrons(const SensorSettings& s, double electrons) {
  const double signal = std::fmin(std::fmax(electrons / s.fullWellCapacity, 0.0), 1.0);
  // The clamp keeps NaN out too: fmax(NaN, 0) is 0.
  const double x = double(s.maxCount()) * std::pow(signal, s.gamma);
  // A half rounds up, and so does anything within round-off of one: the
  // irradiance of undisturbed light is 1 to about 1e-15, and 0.5 x 4095 is
  // 2047.5 (lround alone splits such a film between 2047 and 2048).
  const double below = std::floor(x);
  const bool half = std::fabs(x - below - 0.5) <= kHalfCountTolerance * std::fmax(1.0, x);
  return std::uint16_t(half ? below + 1.0 : std::round(x));
}

std::vector<std::uint16_t> recordCounts(const SensorSettings& s,
                                        const std::vector<double>& irradiance,
                                        const ExecutionSettings& ex) {
  s.validate();
  for (std::size_t k = 0; k < irradiance.size(); ++k) {
    if (!(std::isfinite(irradiance[k]) && irradiance[k] >= 0)) {
      std::ostringstream m;
      m << "irradiance at pixel " << k << " must be finite and >= 0, got " << irradiance[k];
      throw InvalidInput(m.str());
    }
  }
  std::vector<std::uint16_t> counts(irradiance.size());
  parallelFor({0, counts.size(), 4096}, ex, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k)
      counts[k] = countsFromElectrons(s, pixelElectrons(s, irradiance[k], k));
  });
  return counts;
}

} // namespace schlieren
