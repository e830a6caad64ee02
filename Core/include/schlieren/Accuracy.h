#pragma once
// Accuracy presets, so a user need not tune numerics: each fixes the trace's
// direction-error tolerance (adaptive RK4 steps, which follow the field), the
// beam subdivision and refinement, and the extended source's sample count.
// Draft refines its beams adaptively: on a thin shell with caustics (the
// beam-adaptive benchmark) that takes its error from 7.5e-2 to 1.3e-2 for
// 3.4 times its time, less than Standard's error and time; for Standard and
// Reference refinement did not pay in time there (see Benchmarks/README.md).
#include "schlieren/Imager.h"

namespace schlieren {

enum class Accuracy {
  Draft,     // tolerance 1e-5 rad, 1 vertex per pixel edge refined adaptively, 64 source samples
  Standard,  // tolerance 1e-7 rad, 2 vertices per pixel edge, 256 source samples (default)
  Reference, // tolerance 1e-9 rad, 4 vertices per pixel edge, 1024 source samples
  Custom,    // the numerics as the user sets them (Scene::custom)
};

// Sets config.trace (scheme RK4, no BFEC, adaptive with the preset's tolerance,
// first and largest step 2 cells of `cellSize` metres), config.beamSubdivision
// and refinement and, if given, the source's sample count. Custom leaves them
// as they are.
inline void applyAccuracy(Accuracy a, double cellSize, ShadowgraphConfig& config,
                          SchlierenSetup* bench = nullptr) {
  const double tolerance[3] = {1e-5, 1e-7, 1e-9};
  const int subdivision[3] = {1, 2, 4}, samples[3] = {64, 256, 1024};
  const int k = int(a);
  if (k < 0 || k > 2) return;
  config.trace.scheme = StepScheme::RK4;
  config.trace.bfec = false;
  config.trace.tolerance = tolerance[k];
  config.trace.stepSize = 2.0 * cellSize;
  config.beamSubdivision = subdivision[k];
  // Draft: bisect to an estimated error of 0.1 of the background, 2 levels.
  config.refinement = a == Accuracy::Draft
                          ? BeamRefinementSettings{BeamRefinementMode::Adaptive, 0.1, 2}
                          : BeamRefinementSettings{};
  if (bench) bench->source.samples = samples[k];
}

} // namespace schlieren
