#include "schlieren/modes/Bos.h"
#include "support/Describe.h"

#include "schlieren/sensor/Sensor.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

namespace schlieren {

namespace {

[[noreturn]] void refuse(const char* property, const std::string& range, double value) {
  std::ostringstream s;
  s << property << " must be " << range << ", got " << detail::formatValue(value);
  throw InvalidInput(s.str());
}

// What DotSize 0 stands for, in words.
std::string dotPixels() {
  std::ostringstream s;
  s << kDefaultDotPixels << " pixels";
  return s.str();
}

// Index i of a lattice mirrored about the edges of [0, n).
long mirrored(long i, long n) {
  const long period = 2 * n;
  long m = i % period;
  if (m < 0) m += period;
  return m < n ? m : period - 1 - m;
}

} // namespace

void BosSetup::validate() const {
  if (!(std::isfinite(backgroundDistance) && backgroundDistance > 0))
    refuse("BackgroundDistance", "finite and > 0 m", backgroundDistance);
  const BackgroundPattern& p = pattern;
  if (!p.image.empty() || p.imageWidth != 0 || p.imageHeight != 0) {
    if (p.imageWidth < 1 || p.imageHeight < 1 ||
        p.image.size() != std::size_t(p.imageWidth) * std::size_t(p.imageHeight)) {
      std::ostringstream s;
      s << "BackgroundImage must have at least 1 x 1 pixels, one value each; got " << p.imageWidth
        << " x " << p.imageHeight << " with " << p.image.size() << " values";
      throw InvalidInput(s.str());
    }
    for (std::size_t k = 0; k < p.image.size(); ++k)
      if (!(p.image[k] >= 0 && p.image[k] <= 1)) {
        std::ostringstream s;
        s << "BackgroundImage values must be in 0 .. 1 (grey levels), got " << p.image[k]
          << " at pixel " << k;
        throw InvalidInput(s.str());
      }
    return;
  }
  if (!(std::isfinite(p.dotSize) && p.dotSize >= 0))
    refuse("DotSize", "finite and >= 0 m (0: about " + dotPixels() + ")", p.dotSize);
  if (!(p.dotDensity >= 0 && p.dotDensity <= 1)) refuse("DotDensity", "in 0 .. 1", p.dotDensity);
  if (p.seed < 0) refuse("PatternSeed", ">= 0", p.seed);
}

namespace detail {

void checkBackgroundView(const BosSetup& setup, const Box& box, const ShadowgraphConfig& config) {
  const double half = 0.5 * std::fabs(box.hi[config.axis] - box.lo[config.axis]);
  if (!(setup.backgroundDistance > half)) {
    std::ostringstream s;
    s << "BackgroundDistance must be more than half the volume's depth along the view, " << half
      << " m (the background lies before the volume), got "
      << detail::formatValue(setup.backgroundDistance);
    throw InvalidInput(s.str());
  }
  const ImageLayout layout = imageLayout(box, config);
  const double pixel = std::min(layout.spacing[0], layout.spacing[1]);
  const double dot = setup.pattern.dotSize;
  if (setup.pattern.image.empty() && dot > 0 && !(dot >= 1e-3 * pixel)) {
    std::ostringstream s;
    s << "DotSize must be 0 (" << dotPixels() << ") or at least 1/1000 of a pixel, " << 1e-3 * pixel
      << " m, got " << detail::formatValue(dot);
    throw InvalidInput(s.str());
  }
  // Each beam's record is clipped against every dot under it: counted before.
  const double width = layout.window[2] - layout.window[0];
  const double height = layout.window[3] - layout.window[1];
  const double dots = dot > 0 ? (width / dot + 1) * (height / dot + 1) : 0;
  if (setup.pattern.image.empty() && dots > kMaxPatternDots) {
    std::ostringstream s;
    s << "DotSize " << detail::formatValue(dot) << " m puts about " << dots
      << " dots under the film of " << width << " x " << height << " m, more than the "
      << kMaxPatternDots << " the background's clipping may take; DotSize must be at least "
      << std::sqrt(width * height / kMaxPatternDots) << " m here (or 0: " << dotPixels() << ")";
    throw InvalidInput(s.str());
  }
}

CellField patternLattice(const BackgroundPattern& p, const std::array<double, 4>& window,
                         double pixelSize) {
  CellField lat;
  lat.u0 = window[0];
  lat.v0 = window[1];
  if (!p.image.empty()) {
    const long w = p.imageWidth, h = p.imageHeight;
    lat.du = (window[2] - window[0]) / double(w);
    lat.dv = (window[3] - window[1]) / double(h);
    const std::vector<double>* image = &p.image;
    lat.value = [image, w, h](long i, long j) {
      return (*image)[std::size_t(mirrored(j, h) * w + mirrored(i, w))];
    };
    return lat;
  }
  lat.du = lat.dv = p.dotSize > 0 ? p.dotSize : kDefaultDotPixels * pixelSize;
  const int seed = p.seed;
  const double density = p.dotDensity;
  lat.value = [seed, density](long i, long j) {
    const std::uint64_t cell = (std::uint64_t(std::uint32_t(i)) << 32) | std::uint32_t(j);
    return PixelNoise(seed, cell, 7).uniform() < density ? 0.0 : 1.0;
  };
  return lat;
}

} // namespace detail

} // namespace schlieren
