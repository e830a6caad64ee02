#pragma once
// The core's entry for nested levels of refinement (block AMR): the scene
// rendered through the levels' own multi-resolution medium (LevelMedium.h),
// with no lattice at the finest spacing. A front end passes each level's
// boxes of n (cell data) in metres, as the scene's LengthScale makes them.
#include "schlieren/medium/LevelMedium.h"
#include "schlieren/render/Render.h"

#include <array>

namespace schlieren {

// Steps are in the finest level's cells, grown to a coarser level's where
// only it shapes n (Trace.h, HasLevelKnots); `centre` (dataset units) is where
// the front end's metres are measured from, for ImageWindow. Throws
// InvalidInput naming the setting, or the level and box at fault.
RenderOutputs renderLevels(const Scene& scene, const LevelHierarchy& levels,
                           const RenderOptions& options, ProgressObserver* progress = nullptr,
                           const std::array<double, 3>& centre = {0, 0, 0});

// Bytes the levels' medium holds at the peak of its build (one level's
// volume of doubles in flight besides the stored coefficients).
double estimatedLevelBuildBytes(const LevelHierarchy& levels);

} // namespace schlieren
