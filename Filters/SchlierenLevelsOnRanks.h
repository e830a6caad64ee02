#pragma once
// A vtkOverlappingAMR whose blocks the MPI ranks share out, through its
// levels (SchlierenLevelInput.h) over the ranks: the boxes are on every
// rank, the grids only on the rank that holds them. Level 0's cells are cut
// into one piece a rank (LevelPieces.h), each rank computes n for its
// blocks and sends each block to the ranks whose piece and ghosts it meets,
// and every rank traces its piece (DistributedMedium): the film is the one
// rank's, to the bit, and no rank holds every level's samples.
// Internal to the filter.
#include "SchlierenDistributed.h"
#include "SchlierenScatteredInput.h"

#include "schlieren/medium/LevelMedium.h"
#include "schlieren/rays/PieceTrace.h"
#include "schlieren/render/Render.h"

#include <vector>

class vtkAlgorithm;
class vtkDataObject;
class vtkImageData;

namespace schlierenvtk {

// Collective: the levels' pieces traced over the ranks (each rank its
// `piece`, cut from `shape` with the owned level-0 cells `owned`, one a
// rank): planned, its medium built, the ambient index and the bounds the
// whole's, the film one rank traces; every rank's trace counts and piece
// (GatherPieceStats). `centre`: the data's centre (InputGrid). Throws the
// agreed error on every rank.
struct LevelTrace {
  schlieren::RenderOutputs Out;
  std::vector<double> Stats;
};
LevelTrace TraceLevelPieces(vtkAlgorithm* self, const schlieren::Scene& scene,
                            ControllerExchange& exchange, const schlieren::LevelHierarchy& shape,
                            const std::vector<schlieren::PieceExtent>& owned,
                            const schlieren::LevelHierarchy& piece, const double centre[3],
                            bool sourceMap);

// Collective. The ranks agree on the route: the levels route when no rank
// refuses it over the grids it holds (LevelsRouteRefusal) and every block is
// held by some rank; else false on every rank, for the composite route. Each
// block's n comes from the lowest rank holding it. Rank 0's film holds the
// pieces' trace and memory (PieceTrace, PieceMemory), each rank's samples
// per level ("AMRPieceSamples", the whole's in "AMRLevelSamples") and its
// blocks and values sent ("AMRSent"); the others' outputs stay empty. Throws
// the agreed error on every rank.
bool RenderLevelsOnRanks(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataObject* input,
                         const ScatteredInput::ArraySelection& select, vtkImageData* film,
                         vtkImageData* map);

} // namespace schlierenvtk
