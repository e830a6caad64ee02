#pragma once
// A curvilinear grid (vtkStructuredGrid) over MPI ranks: each rank reads its
// logical piece with CurvilinearFrame::kGhosts ghost layers (one more for
// cell data, whose samples are the cells' centres), the ranks reduce the
// whole grid's facts from their pieces (bounds, the typical and smallest
// cell, the middle cell's handedness, the ambient index, the column bounds),
// and each traces its piece of the whole grid's curvilinear medium, owning
// rays by its logical cells (schlieren::CurvilinearOwner).
// Internal to the filter.
#include "SchlierenDistributed.h"
#include "SchlierenInputGrid.h"
#include "SchlierenRefractiveIndex.h"

#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/rays/PieceTrace.h"
#include "schlieren/render/Render.h"
#include "schlieren/scene/Scene.h"

#include <memory>
#include <string>
#include <vector>

class vtkAlgorithm;
class vtkImageData;
class vtkStructuredGrid;

namespace schlierenvtk {

// Why a structured grid is rendered on rank 0 alone (too small to give
// every rank a piece of its samples, or too few of them for the spline),
// found before the pieces' points are read; empty where the ranks trace it.
// cells: its index is cell data on some rank.
std::string CurvilinearRefusal(const Pieces& pieces, bool cells);

// Collective: the render through the pieces; rank 0's outputs hold the film
// (the others' stay empty), with PieceTrace and PieceMemory. piece: this
// rank's piece of the input (RequestedExtent); cells: its index is cell
// data (sampled at the cells' centres); `problem`: its error so far. A
// left-handed middle cell is traced with i reversed, each piece mirrored, as
// one rank traces it. Throws the agreed error on every rank.
void RenderCurvilinearPieces(vtkAlgorithm* self, const schlieren::Scene& scene,
                             vtkStructuredGrid* piece, const IndexArrays& arrays,
                             const Pieces& pieces, bool cells, std::string problem,
                             vtkImageData* film, vtkImageData* map);

// Collective: the whole curvilinear medium's column bounds across `axis`:
// each rank's over its owned cells (the whole's -1 and N - 1 at its faces),
// by maxima. s: the rank's point samples (SamplesOf).
schlieren::DeflectionColumns WholeCurvilinearColumns(schlieren::PieceExchange& exchange,
                                                     const schlieren::CurvilinearMedium& piece,
                                                     const Pieces& pieces, const PieceSamples& s,
                                                     int axis);

// This rank's piece of the whole curvilinear medium from its point samples
// `s` (points and n, freed here), built as the whole grid (its bounds
// `whole`) would over them; null, with `problem` set, where it fails.
std::unique_ptr<schlieren::CurvilinearMedium>
CurvilinearPiece(const PieceSamples& s, std::vector<double>& points, std::vector<double>& n,
                 const schlieren::Box& whole, double ambient, std::string& problem);

// Collective: each rank's trace counts and piece memory to rank 0, whose
// outputs get the render's film and map with them (the others' stay empty).
void WritePieceRender(schlieren::PieceExchange& exchange, const schlieren::PieceTraceStats& stats,
                      const Pieces& pieces, const PieceSamples& s, double buildBytes,
                      const schlieren::Scene& scene, const schlieren::RenderOutputs& out,
                      const InputGrid& whole, vtkImageData* film, vtkImageData* map);

} // namespace schlierenvtk
