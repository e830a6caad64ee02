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

// Level-0 cells of ghosts around a piece for refinement `ratio`: every
// lookup of the owned cells then gives the whole's n to the bit. Level 0's
// coefficients reach kLevelCoefficientCells, its lookups 2 cells more; a
// finer level's ghosts and gaps are the levels below's spline
// (prolongation), so each level adds its own reach, (kLevelCoefficientCells
// + 2) of its cells: 33 r / (r - 1) level-0 cells over all levels, 66 at a
// ratio of 2; 4 more hold the quiet runs' reach past the owned box.
int levelGhostCells(int ratio);
// The most of any ratio (2).
inline constexpr int kLevelGhostCells = 2 * (kLevelCoefficientCells + 2) + 4;

// Owned level-0 cells of each of `pieces` pieces (splitPieces, unaligned);
// empty ones where the domain is too small to split.
std::vector<PieceExtent> levelPieces(const LevelHierarchy& whole, int pieces);

// The piece `region` (level-0 cells, within the domain) of the whole: every
// level's boxes clipped to it, boxes outside it left out, the region, the
// owned cells (`owned`, the region itself if empty) and the whole's boxes
// (LevelHierarchy::layout) recorded. Boxes that miss the region need no
// values (those another rank holds). Throws InvalidInput for an empty region
// or one outside the domain.
LevelHierarchy cutLevels(const LevelHierarchy& whole, const PieceExtent& region,
                         const PieceExtent& owned = {});

// cutLevels' boxes without their values (n empty); `from`, if given: each
// clipped box's index among its level's boxes in the whole.
LevelHierarchy cutLevelBoxes(const LevelHierarchy& whole, const PieceExtent& region,
                             const PieceExtent& owned = {},
                             std::vector<std::vector<std::size_t>>* from = nullptr);

// The region of the piece owning `owned`: grown by levelGhostCells.
PieceExtent levelRegion(const LevelHierarchy& whole, const PieceExtent& owned);

// Every piece's owned box in metres (the domain's faces the whole's bounds),
// as DistributedMedium takes them; an empty piece's has lo > hi.
std::vector<Box> levelOwnedBoxes(const LevelHierarchy& whole,
                                 const std::vector<PieceExtent>& owned);

// n over the level-0 cells of `owned` (within the piece's region) that lie
// on the domain's faces, summed exactly, and their count: the pieces' sums
// merged (ExactSum::add, or their parts() added over the ranks) over their
// counts give the whole's ambient index (boundaryMeanIndex) to the bit.
ExactSum levelFaceSum(const LevelHierarchy& piece, const PieceExtent& owned, std::size_t& count);

} // namespace schlieren
