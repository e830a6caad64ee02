#pragma once
// A scattered field on a strongly graded mesh (wall-bounded CFD: cells a
// hundred times thinner at the wall than in the far field) as nested levels
// of refinement (LevelMedium.h) instead of one lattice at one spacing: one
// lattice at the typical spacing blurs the wall's layers, one at the finest
// spacing holds the far field a million times over.
//
// Level 0 tiles the samples' bounds at the typical spacing; level l (ratio 2)
// covers, in bricks of kGradedBrick of its cells grown by one brick, the
// samples whose resolving length is below kGradedRefine times level l - 1's
// spacing, and the bricks of level l + 1 (so the levels nest). Each box is
// the moving-least-squares fit (ScatteredFit.h) at its cell centres.
#include "schlieren/medium/Grid.h"
#include "schlieren/medium/LevelMedium.h"
#include "schlieren/medium/ScatteredFit.h"
#include "schlieren/support/Parallel.h"
#include "schlieren/support/Progress.h"

#include <cstdint>
#include <vector>

namespace schlieren {

// Levels at most, level 0 included (a spacing ratio of 128).
inline constexpr int kMaxGradedLevels = 8;
// The automatic route takes levels when the 5th percentile of the samples'
// resolving lengths lies below the median over this (a mesh graded 100:1
// along one axis: about 3).
inline constexpr double kGradedSpread = 2.5;
// A sample asks for level l where its length is below this times level
// l - 1's spacing (it resolves finer than that level by a clear margin).
inline constexpr double kGradedRefine = 0.7;
// Cells per brick side of a level's mask; one brick of margin keeps a level's
// blend band (LevelMedium::kFullWeightCells, twice) off its fine samples.
inline constexpr int kGradedBrick = 8;

// Sample i's resolving length, metres (as typicalSampleSpacing measures it).
double sampleSpacing(const ScatteredSamples& samples, std::size_t i);

// The 5th percentile of the samples' resolving lengths, metres.
double fineSampleSpacing(const ScatteredSamples& samples);

// Whether the spacings differ enough for levels (fineSampleSpacing below
// typicalSampleSpacing / kGradedSpread).
bool samplesAreGraded(const ScatteredSamples& samples);

// The levels' boxes over `bounds` (metres), level 0 at about `spacing0`,
// at most `maxLevels` (1 .. kMaxGradedLevels) levels; the boxes' values are
// left empty (fillGradedLevels). Deterministic. Throws InvalidInput for a
// non-positive spacing or a level count out of range. The same as
// layGradedLevels(shape, gradedBricks(samples, shape, maxLevels)), shape =
// gradedShape(bounds, spacing0): ranks holding parts of the samples merge
// their bricks (a union) and lay the whole's levels alike.
LevelHierarchy planGradedLevels(const ScatteredSamples& samples, const Box& bounds, double spacing0,
                                int maxLevels);

// Level 0 alone over `bounds` at about `spacing0` (the plan's origin, cells
// and faces).
LevelHierarchy gradedShape(const Box& bounds, double spacing0);

// Per level l = 1 .. maxLevels - 1, the bricks (indices into level l's
// brick mask, sorted, each once) that `samples` ask for; the lists end with
// the first empty one (a sample finer than a level is finer than the one
// above it).
using GradedBricks = std::vector<std::vector<std::uint64_t>>;
GradedBricks gradedBricks(const ScatteredSamples& samples, const LevelHierarchy& shape,
                          int maxLevels);

// The levels of `shape` that `bricks` ask for, each grown by one brick and
// holding the next finer one's, as few boxes (n empty).
LevelHierarchy layGradedLevels(LevelHierarchy shape, const GradedBricks& bricks);

// The point lattice of a box's cell centres (level `level` of `plan`), which
// its fit fills.
UniformGrid gradedBoxLattice(const LevelHierarchy& plan, int level, const LevelBox& box);

// Cells over every level's boxes.
double gradedCells(const LevelHierarchy& plan);

// Bytes the fill of `plan` from `samples` holds at its peak besides the
// samples: every level's values, and one box's fit in flight (the largest
// box's, estimatedFitBytes).
double estimatedGradedBytes(const LevelHierarchy& plan, const ScatteredSamples& samples);

// How many cells of the levels' boxes the fit reached, and how many of those
// held fewer terms than the quadratics (LatticeFit::reduced), for
// reducedFitWarning.
struct GradedFitCounts {
  double reached = 0, reduced = 0;
};

// Fills every box of `plan` with the fit at its cell centres (cells no sample
// reaches: continued smoothly from those it does, as the one lattice is).
// Deterministic whatever the threads. Returns false if cancelled. `counts`,
// if given, receives the fit's counts over every level's cells.
bool fillGradedLevels(const ScatteredSamples& samples, LevelHierarchy& plan,
                      const ExecutionSettings& ex = {}, ProgressObserver* progress = nullptr,
                      GradedFitCounts* counts = nullptr);

} // namespace schlieren
