#pragma once
// Accuracy presets, so a user need not tune numerics: each fixes the trace's
// direction-error tolerance (adaptive RK4 steps, which follow the field), the
// beam subdivision and refinement, and the extended source's sample count.
// Every preset refines its beams adaptively. On a thin shell with caustics
// (the beam-adaptive benchmark, against uniform subdivision 16) that gives
// Draft 1.3e-2 RMS (7.5e-2 uniform), Standard 6.1e-3 (1.6e-2) in 7 % of
// uniform subdivision 8's time and Reference 5.9e-4 (3.8e-3), below
// subdivision 8's 7.7e-4 (see Benchmarks/README.md).
#include "schlieren/imager/ImagerSettings.h"
#include "schlieren/optics/BenchSettings.h"

namespace schlieren {

enum class Accuracy {
  Draft,     // coarse and quick
  Standard,  // the default
  Reference, // for comparisons
  Custom,    // the numerics as the user sets them (Scene::custom)
};

// The numbers of each preset, in the order of Accuracy's values.
struct AccuracyPreset {
  double tolerance;    // the trace's direction error, rad
  double stepCells;    // first step, cells, and the largest where the medium has no step bounds
  double longestCells; // the largest step, cells, where the medium's bricks allow it
  int beamSubdivision;
  double refineTo;  // beams bisected to this estimated error of the background
  int refineLevels; // within this many levels
  int sourceSamples;
};
// Draft's steps start at 2 cells and, in a spline medium's bricks whose
// bound allows (SplineMedium::boundedStep), grow to 8; where a medium has no
// bounds they stop at 2. Standard's and Reference's stop at 1, where each
// step integrates one spline piece (Trace.h's alignedStep). Standard at 8
// cells gave the same errors everywhere measured but took 0.65 times the CPU
// only on the bump at 121^3: 1.15 times at 61^3 and 1.2 times on the demo
// volume, where few bricks allow more than a cell and the walk costs
// (Benchmarks README); Custom's LongestStep sets it.
inline constexpr AccuracyPreset kAccuracyPresets[3] = {
    {1e-5, 2.0, 8.0, 1, 0.1, 2, 64},     // Draft
    {1e-7, 1.0, 1.0, 2, 0.03, 1, 256},   // Standard
    {1e-9, 1.0, 1.0, 4, 0.003, 2, 1024}, // Reference
};

// Sets config.trace (scheme RK4, no BFEC, adaptive with the preset's
// tolerance and first and largest step in cells of `cellSize` metres),
// config.beamSubdivision and refinement and, if given, the source's sample
// count. Custom leaves them as they are.
inline void applyAccuracy(Accuracy a, double cellSize, ShadowgraphConfig& config,
                          SchlierenSetup* bench = nullptr) {
  const int k = int(a);
  if (k < 0 || k > 2) return;
  const AccuracyPreset& p = kAccuracyPresets[k];
  config.trace.scheme = StepScheme::RK4;
  config.trace.bfec = false;
  config.trace.tolerance = p.tolerance;
  config.trace.stepSize = p.stepCells * cellSize;
  config.trace.longestStep = p.longestCells * cellSize;
  config.beamSubdivision = p.beamSubdivision;
  config.refinement = {BeamRefinementMode::Adaptive, p.refineTo, p.refineLevels};
  if (bench) bench->source.samples = p.sourceSamples;
}

} // namespace schlieren
