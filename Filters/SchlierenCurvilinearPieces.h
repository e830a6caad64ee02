#pragma once
// A curvilinear grid (vtkStructuredGrid) over MPI ranks: each rank reads its
// logical piece with CurvilinearFrame::kGhosts ghost layers, the ranks
// reduce the whole grid's facts from their pieces (bounds, the typical and
// smallest cell, the middle cell's handedness, the ambient index, the
// column bounds), and each traces its piece of the whole grid's curvilinear
// medium, owning rays by its logical cells (schlieren::CurvilinearOwner).
// Internal to the filter.
#include "SchlierenDistributed.h"
#include "SchlierenRefractiveIndex.h"

#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/scene/Scene.h"

#include <string>

class vtkAlgorithm;
class vtkImageData;
class vtkStructuredGrid;

namespace schlierenvtk {

// Why a structured grid is rendered on rank 0 alone, found before the
// pieces' points are read; empty where the ranks trace it. cells: its index
// is cell data on some rank.
std::string CurvilinearRefusal(const Pieces& pieces, bool cells);

// Collective: the render through the pieces; rank 0's outputs hold the film
// (the others' stay empty), with PieceTrace and PieceMemory. piece: this
// rank's piece of the input (RequestedExtent); `problem`: its error so far.
// Returns why the grid is rendered on rank 0 alone instead (found on the
// pieces: a left-handed middle cell), else empty. Throws the agreed error
// on every rank.
std::string RenderCurvilinearPieces(vtkAlgorithm* self, const schlieren::Scene& scene,
                                    vtkStructuredGrid* piece, const IndexArrays& arrays,
                                    const Pieces& pieces, std::string problem, vtkImageData* film,
                                    vtkImageData* map);

// Collective: the whole curvilinear medium's column bounds across `axis`:
// each rank's over its owned cells (the whole's -1 and N - 1 at its faces),
// by maxima. s: the rank's point samples (SamplesOf).
schlieren::DeflectionColumns WholeCurvilinearColumns(schlieren::PieceExchange& exchange,
                                                     const schlieren::CurvilinearMedium& piece,
                                                     const Pieces& pieces, const PieceSamples& s,
                                                     int axis);

} // namespace schlierenvtk
