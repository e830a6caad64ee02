#pragma once
// The core's entry for nested levels of refinement (block AMR): the scene
// rendered through the levels' own multi-resolution medium (LevelMedium.h),
// with no lattice at the finest spacing. A front end passes each level's
// boxes of n (cell data) in metres, as the scene's LengthScale makes them.
#include "schlieren/medium/LevelMedium.h"
#include "schlieren/rays/PieceTrace.h"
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

// renderLevels' plan of the scene over the levels' domain, with the levels'
// checks and the memory of building them (a piece's, on its rank). Throws
// InvalidInput as renderLevels does.
ResolvedScene planLevels(const Scene& scene, const LevelHierarchy& levels,
                         const std::array<double, 3>& centre);

// The levels traced over ranks (LevelPieces.h): each rank builds the medium
// of its piece (cutLevels of levelPieces grown by levelRegion) with the
// whole's ambient index; these collectives give it the whole's residuals and
// bounds, then renderThrough (Render.h) traces the film one rank traces.
// Collective: the whole's ambient index from the pieces' owned face cells
// (levelFaceSum, merged exactly).
double wholeLevelAmbient(PieceExchange& exchange, const LevelHierarchy& piece);
// Collective: the whole's residuals set on `piece` (the pieces' maxima),
// then the whole's deflection bound along `axis` (INFINITY along the others)
// and column bounds across it, from the pieces' owned cells by maxima.
std::array<double, 3> wholeLevelBounds(PieceExchange& exchange, LevelMedium& piece, int axis,
                                       DeflectionColumns& columns);

} // namespace schlieren
