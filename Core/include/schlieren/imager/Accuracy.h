#pragma once
// Accuracy presets, so a user need not tune numerics: each fixes the trace's
// direction-error tolerance (adaptive RK4 steps, which follow the field), the
// beam subdivision and refinement, and the extended source's sample count.
// Every preset refines its beams adaptively. On a thin shell with caustics
// (the beam-adaptive benchmark, against uniform subdivision 16) that gives
// Draft 1.3e-2 RMS (7.5e-2 uniform), Standard 6.1e-3 (1.6e-2) in 7 % of
// uniform subdivision 8's time and Reference 5.9e-4 (3.8e-3), below
// subdivision 8's 7.7e-4 (see Benchmarks/README.md).
#include "schlieren/imager/Imager.h"

namespace schlieren {

enum class Accuracy {
  Draft,     // 1e-5 rad, 2-cell steps; 1 vertex per pixel edge, to 0.1 in 2 levels; 64 samples
  Standard,  // 1e-7 rad, 1-cell steps; 2 vertices, to 0.03 in 1 level; 256 samples (default)
  Reference, // 1e-9 rad, 1-cell steps; 4 vertices, to 0.003 in 2 levels; 1024 samples
  Custom,    // the numerics as the user sets them (Scene::custom)
};

// Sets config.trace (scheme RK4, no BFEC, adaptive with the preset's
// tolerance, first and largest step 2 cells of `cellSize` metres for Draft, 1
// otherwise), config.beamSubdivision and refinement and, if given, the
// source's sample count. Custom leaves them as they are.
inline void applyAccuracy(Accuracy a, double cellSize, ShadowgraphConfig& config,
                          SchlierenSetup* bench = nullptr) {
  const double tolerance[3] = {1e-5, 1e-7, 1e-9};
  const int subdivision[3] = {1, 2, 4}, samples[3] = {64, 256, 1024};
  const int k = int(a);
  if (k < 0 || k > 2) return;
  config.trace.scheme = StepScheme::RK4;
  config.trace.bfec = false;
  config.trace.tolerance = tolerance[k];
  // Draft's steps reach 2 cells; Standard's and Reference's stop at 1, where
  // each step integrates one spline piece (Trace.h's alignedStep): the step
  // error estimate does not see what a step across a knot misses.
  config.trace.stepSize = (a == Accuracy::Draft ? 2.0 : 1.0) * cellSize;
  config.beamSubdivision = subdivision[k];
  // Bisect to an estimated error of 0.1, 0.03 and 0.003 of the background,
  // within 2, 1 and 2 levels.
  const double refineTo[3] = {0.1, 0.03, 0.003};
  const int levels[3] = {2, 1, 2};
  config.refinement = {BeamRefinementMode::Adaptive, refineTo[k], levels[k]};
  if (bench) bench->source.samples = samples[k];
}

} // namespace schlieren
