#pragma once
// The camera behind the film: a pixel's irradiance (undisturbed light = 1) to
// the counts a sensor records. Electrons e = BackgroundLevel x FullWellCapacity
// x I; with shot noise e is drawn from Poisson(e); Gaussian read noise is added;
// the signal s = clamp(e / FullWellCapacity, 0, 1); counts = round((2^BitDepth
// - 1) s^Gamma). The noise of a pixel is drawn from a counter-based generator
// keyed by (seed, pixel index): it depends on nothing else, so the counts are
// the same for any thread count and any order of the pixels.
#include "schlieren/rays/TraceBatch.h"
#include "schlieren/sensor/SensorSettings.h"

#include <cstdint>
#include <vector>

namespace schlieren {

// Uniform and normal draws of one pixel's stream: draw k of stream (seed,
// pixel, channel) is a hash of those four numbers (SplitMix64's finaliser).
class PixelNoise {
public:
  PixelNoise(int seed, std::uint64_t pixel, std::uint64_t channel);
  double uniform();            // in (0, 1), never 0 or 1
  double normal();             // standard normal, Box-Muller
  double poisson(double mean); // exact: inversion below 10, Hormann's PTRS above

private:
  std::uint64_t key_, counter_ = 0;
};

// The electrons pixel `pixel` collects from irradiance I, noise included.
double pixelElectrons(const SensorSettings& s, double irradiance, std::uint64_t pixel);
// The counts of a pixel holding `electrons` (clamped to 0 .. full scale first).
std::uint16_t countsFromElectrons(const SensorSettings& s, double electrons);

// Counts of every pixel, in the irradiance's order (pixel k's noise keyed by
// k). Throws InvalidInput for bad settings or a non-finite irradiance.
std::vector<std::uint16_t> recordCounts(const SensorSettings& s,
                                        const std::vector<double>& irradiance,
                                        const ExecutionSettings& execution = {});

} // namespace schlieren
