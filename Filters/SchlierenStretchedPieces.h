#pragma once
// A stretched (unevenly spaced) rectilinear grid over MPI ranks: each rank
// reads its piece again with the ghost layers a curvilinear piece needs
// (schlieren::CurvilinearFrame), builds its piece of the whole grid's
// curvilinear medium and traces it as the uniform pieces are
// (SchlierenRenderPieces.h). Internal to the filter.
#include "SchlierenDistributed.h"
#include "SchlierenRefractiveIndex.h"

#include "schlieren/scene/Scene.h"

#include <string>

class vtkAlgorithm;
class vtkDataSet;
class vtkImageData;
class vtkRectilinearGrid;

namespace schlierenvtk {

// Why the stretched grid `whole` (its axes, WholeGrid) is rendered on rank 0
// alone; empty where the ranks trace it.
std::string StretchedRefusal(vtkRectilinearGrid* whole, const Pieces& pieces);

// The point extent this rank reads: its owned cells and at least
// CurvilinearFrame::kGhosts ghost layers on every side, more where the
// cells near a cut are small, so that the ghosts span two quiet bricks and
// a few steps.
void StretchedExtent(vtkRectilinearGrid* whole, const Pieces& pieces, int extent[6]);

// Collective: the render through the pieces; rank 0's outputs hold the film
// (the others' stay empty), with PieceTrace and PieceMemory. piece: this
// rank's StretchedExtent of the input; cells: its index is cell data (on
// every rank); `problem`: its error so far. Each piece is a block of the
// medium one rank builds: its samples in the same order (decreasing axes as
// they are, i reversed where the middle cell is left-handed), the cells'
// midpoints for cell data. Throws the agreed error on every rank.
void RenderStretchedPieces(vtkAlgorithm* self, const schlieren::Scene& scene,
                           vtkRectilinearGrid* whole, vtkDataSet* piece, const IndexArrays& arrays,
                           bool cells, const Pieces& pieces, std::string problem,
                           vtkImageData* film, vtkImageData* map);

} // namespace schlierenvtk
