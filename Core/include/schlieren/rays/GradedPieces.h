#pragma once
// A graded mesh's levels (GradedLevels.h) fitted in pieces for a distributed
// trace: each rank fits only the cells of every level's boxes clipped to its
// piece and ghosts (cutLevelBoxes), from the samples whose support reaches
// that region, so that no rank holds every sample or every level's cells.
#include "schlieren/medium/GradedLevels.h"
#include "schlieren/rays/LevelPieces.h"

#include <cstddef>

namespace schlieren {

// Whether sample i's support box meets the level-0 cells `region` of
// `plan` (every cell centre of every level there lies inside them).
bool sampleMeetsRegion(const ScatteredSamples& samples, std::size_t i, const LevelHierarchy& plan,
                       const PieceExtent& region);

struct GradedPiece {
  LevelHierarchy levels;     // cutLevels' piece of the filled plan
  std::size_t unreached = 0; // its cells no sample reaches (left NaN)
  GradedFitCounts owned;     // the fit's counts over its owned cells (each cell on one rank)
  bool cancelled = false;
};

// The piece `region` (owning `owned`) of `plan` (planGradedLevels, no
// values), each clipped box's cells fitted on its whole box's lattice
// (gradedBoxLattice), the samples taken about `reference` (fitReference of
// every sample): bit for bit the cells fillGradedLevels gives the whole,
// when `samples` holds every sample whose support reaches the region, in
// canonical order. Cells no sample reaches are counted, not filled: the
// whole's fill continues them over each whole box.
GradedPiece fillGradedPiece(const ScatteredSamples& samples, const LevelHierarchy& plan,
                            const PieceExtent& region, const PieceExtent& owned, double reference,
                            const ExecutionSettings& ex = {}, ProgressObserver* progress = nullptr);

} // namespace schlieren
