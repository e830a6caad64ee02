#pragma once
// A vtkOverlappingAMR whose blocks the MPI ranks share out, through its
// levels (SchlierenLevelInput.h) as one rank holding every block renders it:
// the boxes are on every rank, the grids only on the rank that holds them, so
// each rank computes n for its blocks and rank 0 gathers them and renders.
// Internal to the filter.
#include "SchlierenScatteredInput.h"

class vtkAlgorithm;
class vtkDataObject;
class vtkImageData;

namespace schlierenvtk {

// Collective. The ranks agree on the route: the levels route when no rank
// refuses it over the grids it holds (LevelsRouteRefusal) and every block is
// held by some rank; else false on every rank, for the composite route. Each
// block's n comes from the lowest rank holding it; rank 0 gathers them (by
// level, then block) and renders the film one rank renders; the others'
// outputs stay empty. Rank 0's film holds every rank's blocks and values sent
// (field data "AMRGather"). Throws the agreed error on every rank.
bool RenderLevelsOnRanks(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataObject* input,
                         const ScatteredInput::ArraySelection& select, vtkImageData* film,
                         vtkImageData* map);

} // namespace schlierenvtk
