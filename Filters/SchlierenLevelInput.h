#pragma once
// A vtkOverlappingAMR of cell data as the core's nested levels
// (schlieren/render/RenderLevels.h): each level's boxes of n, traced through
// the levels' own splines blended across their boundaries, with no lattice at
// the finest spacing (the composite route's, SchlierenScatteredInput.h, fits
// one and draws a line on the level boundaries). Coarse cells that a finer
// level covers take the finer level's values at their centres (a cubic
// through its cells), so that only the finest data counts, blanked or not.
// Internal to the filter.
#include "SchlierenInputGrid.h"
#include "SchlierenScatteredInput.h"

#include "schlieren/medium/LevelMedium.h"

#include <string>
#include <vector>

class vtkAlgorithm;
class vtkDataObject;
class vtkImageData;
class vtkOverlappingAMR;

namespace schlierenvtk {

// Why `input` takes the composite route instead (empty: the levels route
// takes it); `tell`: whether the user would care (a warning). Not for a
// faulty AMR (AMRProblem), which both routes refuse. heldElsewhere: blocks
// without a grid are another rank's (SchlierenLevelsOnRanks.h).
std::string LevelsRouteRefusal(vtkDataObject* input, const schlieren::Scene& scene,
                               const ScatteredInput::ArraySelection& select, bool& tell,
                               bool heldElsewhere = false);

// Block k of `level`'s n, one per cell; throws InvalidInput naming the level
// and block for bad values.
std::vector<double> BlockIndex(vtkOverlappingAMR* amr, unsigned level, unsigned k,
                               const ScatteredInput::ArraySelection& select,
                               const IndexSettings& settings, std::string& warning);

// Block k of `level`'s cells, from its box (known on every rank).
std::size_t BlockCells(vtkOverlappingAMR* amr, unsigned level, unsigned k);

// The hierarchy in metres from `centre` (dataset units); n: every block's,
// by level, then block. A block whose n is empty (another rank's) keeps its
// box without values and takes no part in the coarse cells' values: those
// of the cells it covers are then another rank's too.
schlieren::LevelHierarchy LevelsOf(vtkOverlappingAMR* amr, std::vector<std::vector<double>> n,
                                   double lengthScale, const double centre[3]);

// The film's grid for the levels (their domain, the finest spacing).
InputGrid LevelsGrid(vtkOverlappingAMR* amr);
// The film's field data "AMRLevels": the level count (the levels route).
void AddLevelsMarker(const schlieren::LevelHierarchy& levels, vtkImageData* film);

// The render through the levels of every block's n (by level, then block),
// which needs only the AMR's boxes; the film's field data "AMRLevels" holds
// the level count. False when cancelled.
bool RenderLevels(vtkAlgorithm* self, const schlieren::Scene& scene, vtkOverlappingAMR* amr,
                  std::vector<std::vector<double>> n, vtkImageData* film, vtkImageData* map);
// The same, with every block's grid here.
void RenderLevels(vtkAlgorithm* self, const schlieren::Scene& scene, vtkOverlappingAMR* amr,
                  const ScatteredInput::ArraySelection& select, vtkImageData* film,
                  vtkImageData* map);

} // namespace schlierenvtk
