#pragma once
// Nested levels of refinement cut into pieces for a distributed trace: level
// 0's cells split as the uniform route's samples are (splitPieces), each
// piece grown by ghost layers, and every level's boxes clipped to the grown
// piece, in the whole's cell indices, so that a rank holds only the samples
// its piece's lookups can reach.
#include "schlieren/medium/LevelMedium.h"
#include "schlieren/rays/PieceTrace.h"
#include "schlieren/support/Summation.h"

#include <cstddef>

#include <vector>

namespace schlieren {

// Level-0 cells of ghosts around a piece: level 0's coefficients at the
// owned cells' lookups are the whole's (kLevelCoefficientCells of level 0,
// fewer of a finer level's), with room for the finer levels' ghosts and
// blend bands (LevelMedium::kGhostCells, kFullWeightCells), which lie within
// 3 of a level's cells.
inline constexpr int kLevelGhostCells = kLevelCoefficientCells + 3;

// Owned level-0 cells of each of `pieces` pieces (splitPieces, unaligned);
// empty ones where the domain is too small to split.
std::vector<PieceExtent> levelPieces(const LevelHierarchy& whole, int pieces);

// The piece `region` (level-0 cells, within the domain) of the whole: every
// level's boxes clipped to it, boxes outside it left out, the region recorded
// (LevelHierarchy::regionLo, regionHi). Throws InvalidInput for an empty
// region or one outside the domain.
LevelHierarchy cutLevels(const LevelHierarchy& whole, const PieceExtent& region);

// n over the level-0 cells of `owned` (within the piece's region) that lie
// on the domain's faces, summed exactly, and their count: the pieces' sums
// merged (ExactSum::add, or their parts() added over the ranks) over their
// counts give the whole's ambient index (boundaryMeanIndex) to the bit.
ExactSum levelFaceSum(const LevelHierarchy& piece, const PieceExtent& owned, std::size_t& count);

} // namespace schlieren
