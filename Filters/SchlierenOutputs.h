#pragma once
// The filter's two outputs: where they lie in dataset units (announced in
// RequestInformation, placed in RequestData), the film's and the map's arrays
// from the core's image, its field data, and the errors that leave both
// empty. Internal to the filter.
#include "SchlierenInputGrid.h"

#include "schlieren/imager/Imager.h"
#include "schlieren/scene/Scene.h"

#include <array>
#include <functional>
#include <vector>

class vtkAlgorithm;
class vtkImageData;
class vtkInformation;

namespace schlierenvtk {

// Where an output lies, in dataset units, as VTK places an image; Axes are
// the output's axes along image u and v.
struct OutputGeometry {
  int Extent[6];
  double Origin[3];
  double Spacing[3];
  int Axes[2];
};

// The core's layout (metres from the volume's centre) in dataset units: the
// film on the focus plane, the map on the entry face, or both in the x-y
// plane at z = 0 (u along x, v along y). `layer` is the one-layer images'
// spacing along the light.
OutputGeometry ToDatasetUnits(const schlieren::ImageLayout& layout, double plane,
                              const double centre[3], double ls, double layer,
                              schlieren::FilmPlane placement);

// The film's active scalars: Counts with the camera, else Grey8.
int FilmScalarType(const schlieren::Scene& scene);

void Place(vtkImageData* data, const OutputGeometry& geometry);

void SetOutputInformation(vtkInformation* info, const OutputGeometry& o, int scalarType);

// The film's point arrays (Irradiance, Grey8, Counts, Colour, ReferenceIrradiance)
// and field data (PowerBudget, TracedRays, RefinementLevels, GreyRange).
void WriteFilm(const schlieren::Scene& scene, const schlieren::ShadowgraphImage& image,
               const OutputGeometry& geometry, vtkImageData* film);

// Deflection and optical path difference, NaN where the map has no value.
void WriteMap(const schlieren::ShadowgraphImage& image, const OutputGeometry& geometry,
              vtkImageData* map);

// A finished render's film and, unless map is null, its map, placed by the
// grid it went through.
void WriteOutputs(const schlieren::Scene& scene, const schlieren::ShadowgraphImage& image,
                  const schlieren::ImageLayout& layout, const InputGrid& grid, vtkImageData* film,
                  vtkImageData* map);

// The distributed trace's counts as the film's PieceTrace field data, 7 per
// rank in rank order (Rounds, HandedOff, Received, BytesSent, OwnedCells,
// DepositedRows, GatheredRays),
// and each rank's piece as PieceMemory, 3 per rank (Samples, ghosts included;
// HeldWhole, the values of n it held whole, 0 where built slab by slab;
// BuildBytesPerSample, the memory check's figure for its medium's build).
void AddPieceStats(const std::vector<double>& trace, const std::vector<double>& memory,
                   vtkImageData* film);

// Runs `render`, reporting what it throws as the filter's error, once (with
// `outOfMemory`, what to lower, for std::bad_alloc); true on success, else
// false with both outputs empty.
bool RenderReportingErrors(vtkAlgorithm* self, const char* outOfMemory, vtkImageData* film,
                           vtkImageData* map, const std::function<void()>& render);

} // namespace schlierenvtk
