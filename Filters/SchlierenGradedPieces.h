#pragma once
// A graded unstructured mesh over several ranks reconstructed on nested
// levels in pieces (schlieren/rays/GradedPieces.h): the ranks merge the
// bricks their samples ask for into the whole's levels, level 0's cells are
// cut as the AMR route cuts them, each rank fits its piece's cells from the
// samples that reach them, and the levels are traced over the ranks
// (TraceLevelPieces). No rank holds every sample or every level's cells.
// Internal to the filter.
#include "SchlierenDistributed.h"

#include "schlieren/medium/LevelMedium.h"
#include "schlieren/medium/ScatteredFit.h"
#include "schlieren/rays/PieceTrace.h"

#include <string>
#include <vector>

namespace schlierenvtk {

struct GradedPieces {
  bool Fitted = false;                       // false: the rank-0 route, for `Reason`
  std::string Reason;                        // why not (every rank alike)
  schlieren::LevelHierarchy Shape;           // the whole's boxes, no values
  std::vector<schlieren::PieceExtent> Owned; // every rank's owned level-0 cells
  schlieren::LevelHierarchy Piece;           // this rank's piece, fitted
  std::vector<double> Held;                  // per rank: samples held, cells fitted
  std::string ReducedText;                   // the fit's reducedFitWarning, as one rank says it
};

// Collective: the levels (level 0 at `spacing`, metres, at most `maxLevels`)
// planned from every rank's samples `mine` and fitted in pieces, the samples
// taken about `reference` (the whole's mean, exact). Not fitted, on every
// rank alike, where level 0 is too small to give every rank a piece or some
// cell no sample reaches (the whole's fill continues those over each box).
// `sentSamples`, `sentBytes`: this rank's samples and bytes to the others.
// Throws the agreed error (a bad level count) on every rank.
GradedPieces FitGradedPieces(ControllerExchange& exchange, schlieren::ScatteredSamples mine,
                             const schlieren::Box& bounds, double spacing, int maxLevels,
                             double reference, const std::string& kind, bool countSamples,
                             double& sentSamples, double& sentBytes);

} // namespace schlierenvtk
