#pragma once
// The render over several ranks (SchlierenDistributed.h): each rank indexes
// its piece of a uniform grid (an image, or an evenly spaced rectilinear
// grid), the trace passes rays between the pieces, and rank 0 writes the
// outputs. Internal to the filter.
#include "SchlierenDistributed.h"
#include "SchlierenRefractiveIndex.h"
#include "SchlierenScatteredInput.h"

#include "schlieren/scene/Scene.h"

#include <string>
#include <vector>

class vtkAlgorithm;
class vtkDataObject;
class vtkDataSet;
class vtkImageData;
class vtkInformation;
class vtkInformationVector;

namespace schlierenvtk {

// Collective: this rank's share of the render: its piece's medium, the
// trace shared with the others, the outputs on rank 0 (the others' stay
// empty). `problem`: this rank's error so far; errors are agreed on before
// each collective step, so that no rank waits for one that gave up. Throws
// the agreed error on every rank.
// whole: the whole grid without samples (WholeGrid); input: this rank's
// piece of an image or an evenly spaced rectilinear grid.
void RenderPieces(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataSet* whole,
                  vtkDataSet* input, const schlierenvtk::IndexArrays& arrays, bool cells,
                  const schlierenvtk::Pieces& pieces, std::string problem, vtkImageData* film,
                  vtkImageData* map);

// Collective: an unstructured or composite input whose cells the ranks
// share out: the samples gathered on rank 0 (ScatteredInput::Gather), which
// reconstructs them as one rank holding the whole input does; its lattice is
// then cut into pieces as a uniform volume is, each rank traces its piece
// (RenderPieces' trace), and rank 0 holds the film one rank renders. Where
// the ranks can, each fits its own piece instead (lattices and graded levels:
// SchlierenScatteredPieces.h). The others' outputs stay empty.
// Rank 0's film holds every rank's samples and bytes sent and the bytes of n
// rank 0 sent out (field data "ScatteredGather"), and where the lattice was
// cut, PieceTrace and PieceMemory. Throws the agreed error on every rank.
void RenderScatteredOnRanks(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataObject* input,
                            const ScatteredInput::ArraySelection& select, vtkImageData* film,
                            vtkImageData* map);

// Collective: every rank's trace counts and piece (its owned cells, its
// samples with the ghosts, the values of n it held whole, the memory check's
// bytes for its build), in rank order; AddGatheredStats puts them on the
// film as PieceTrace and PieceMemory.
std::vector<double> GatherPieceStats(schlieren::PieceExchange& exchange,
                                     const schlieren::PieceTraceStats& st, double cells,
                                     double samples, double heldWhole, double buildBytes);
void AddGatheredStats(const std::vector<double>& stats, vtkImageData* film);

// Every rank's outputs stand for the whole image (ALL_PIECES_EXTENT), so
// that the pipeline does not run one rank again alone: the others would not
// come.
void StandForWholeImage(vtkInformationVector* outputVector, vtkImageData* film, vtkImageData* map);

} // namespace schlierenvtk
