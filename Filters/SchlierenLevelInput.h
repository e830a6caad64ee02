#pragma once
// A vtkOverlappingAMR of cell data as the core's nested levels
// (schlieren/render/RenderLevels.h): each level's boxes of n, traced through
// the levels' own splines blended across their boundaries, with no lattice at
// the finest spacing (the composite route's, SchlierenScatteredInput.h, fits
// one and draws a line on the level boundaries). Coarse cells that a finer
// level covers take the finer level's values at their centres (a cubic
// through its cells), so that only the finest data counts, blanked or not.
// Internal to the filter.
#include "SchlierenScatteredInput.h"

#include "schlieren/medium/LevelMedium.h"

#include <string>

class vtkAlgorithm;
class vtkDataObject;
class vtkImageData;
class vtkOverlappingAMR;

namespace schlierenvtk {

// Why `input` takes the composite route instead (empty: the levels route
// takes it); `tell`: whether the user would care (a warning). Not for a
// faulty AMR (AMRProblem), which both routes refuse.
std::string LevelsRouteRefusal(vtkDataObject* input, const schlieren::Scene& scene,
                               const ScatteredInput::ArraySelection& select, bool& tell);

// The hierarchy in metres from `centre` (dataset units); throws InvalidInput
// naming the level and block for bad values.
schlieren::LevelHierarchy LevelsOf(vtkOverlappingAMR* amr,
                                   const ScatteredInput::ArraySelection& select,
                                   const IndexSettings& settings, double lengthScale,
                                   const double centre[3], std::string& warning);

// The render through the levels; the film's field data "AMRLevels" holds the
// level count.
void RenderLevels(vtkAlgorithm* self, const schlieren::Scene& scene, vtkOverlappingAMR* amr,
                  const ScatteredInput::ArraySelection& select, vtkImageData* film,
                  vtkImageData* map);

} // namespace schlierenvtk
