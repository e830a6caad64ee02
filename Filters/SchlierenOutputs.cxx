#include "SchlierenOutputs.h"

#include "vtkAlgorithm.h"
#include "vtkDataObject.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"

#include "schlieren/sensor/Sensor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <initializer_list>
#include <new>

namespace schlierenvtk {

OutputGeometry ToDatasetUnits(const schlieren::ImageLayout& layout, double plane,
                              const double centre[3], double ls, double layer,
                              schlieren::FilmPlane placement) {
  OutputGeometry o;
  const bool flat = placement == schlieren::FilmPlane::XY;
  const int axis = flat ? 2 : layout.axis;
  o.Extent[2 * axis] = o.Extent[2 * axis + 1] = 0;
  o.Spacing[axis] = layer;
  o.Origin[axis] = flat ? 0.0 : centre[axis] + plane / ls;
  for (int c = 0; c < 2; ++c) {
    const int world = layout.axes[static_cast<std::size_t>(c)];
    const int a = flat ? c : world;
    o.Axes[c] = a;
    o.Extent[2 * a] = 0;
    o.Extent[2 * a + 1] = layout.pixels[static_cast<std::size_t>(c)] - 1;
    o.Spacing[a] = layout.spacing[static_cast<std::size_t>(c)] / ls;
    o.Origin[a] = centre[world] + layout.origin[static_cast<std::size_t>(c)] / ls;
  }
  return o;
}

int FilmScalarType(const schlieren::Scene& scene) {
  if (scene.sensor != schlieren::SensorType::Camera) {
    return VTK_UNSIGNED_CHAR; // Grey8
  }
  return scene.camera.bitDepth <= 8 ? VTK_UNSIGNED_CHAR : VTK_UNSIGNED_SHORT;
}

void Place(vtkImageData* data, const OutputGeometry& geometry) {
  data->SetExtent(const_cast<int*>(geometry.Extent));
  data->SetOrigin(geometry.Origin);
  data->SetSpacing(geometry.Spacing);
}

void SetOutputInformation(vtkInformation* info, const OutputGeometry& o, int scalarType) {
  info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), o.Extent, 6);
  info->Set(vtkDataObject::ORIGIN(), o.Origin, 3);
  info->Set(vtkDataObject::SPACING(), o.Spacing, 3);
  // Irradiance or Counts on the film, OpticalPathDifference on the map.
  vtkDataObject::SetPointDataActiveScalarInfo(info, scalarType, 1);
}

namespace {

// An image's pixels and where VTK stores them: the core stores u fastest,
// VTK x fastest, and the strides map one to the other.
struct Pixels {
  vtkIdType W, H; // along u and v
  vtkIdType U, V; // VTK's strides along u and v
};

Pixels PixelsOf(const schlieren::ShadowgraphImage& image, vtkImageData* data,
                const OutputGeometry& geometry) {
  int dims[3];
  data->GetDimensions(dims);
  const vtkIdType stride[3] = {1, dims[0], static_cast<vtkIdType>(dims[0]) * dims[1]};
  return {image.width, image.height, stride[geometry.Axes[0]], stride[geometry.Axes[1]]};
}

// A point array of `components` values per pixel, value(k, c) giving
// component c of the core's pixel k, stored in VTK's order.
template <class ArrayT, class Value>
vtkSmartPointer<ArrayT> PixelArray(const char* name, int components, const Pixels& px,
                                   const Value& value) {
  auto array = vtkSmartPointer<ArrayT>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(px.W * px.H);
  using Stored = typename ArrayT::ValueType;
  for (vtkIdType j = 0; j < px.H; ++j) {
    for (vtkIdType i = 0; i < px.W; ++i) {
      const std::size_t k = static_cast<std::size_t>(j * px.W + i);
      for (int c = 0; c < components; ++c) {
        array->SetTypedComponent(i * px.U + j * px.V, c, static_cast<Stored>(value(k, c)));
      }
    }
  }
  return array;
}

// A field-data array of `values`, parts.size() components a tuple (named by
// parts), or one without parts.
template <class ArrayT>
void AddFieldArray(vtkImageData* film, const char* name, const std::vector<double>& values,
                   std::initializer_list<const char*> parts = {}) {
  vtkNew<ArrayT> array;
  array->SetName(name);
  const std::size_t components = std::max<std::size_t>(parts.size(), 1);
  array->SetNumberOfComponents(static_cast<int>(components));
  int c = 0;
  for (const char* part : parts) {
    array->SetComponentName(c++, part);
  }
  for (std::size_t k = 0; k + components <= values.size(); k += components) {
    array->InsertNextTuple(values.data() + k);
  }
  film->GetFieldData()->AddArray(array);
}

// The camera's counts of the film's pixels, as the core orders them.
template <class ArrayT>
void WriteCounts(const std::vector<std::uint16_t>& counts, const Pixels& px, vtkImageData* film) {
  film->GetPointData()->SetScalars(
      PixelArray<ArrayT>("Counts", 1, px, [&](std::size_t k, int) { return counts[k]; }));
}

// Grey8: the film's scalars (counts or irradiance) over GreyRange as 0 .. 255,
// held there: the picture the view shows, which PNG and TIFF writers take.
template <class Value>
vtkSmartPointer<vtkUnsignedCharArray> Grey8(const std::vector<Value>& values,
                                            const std::array<double, 2>& range, const Pixels& px) {
  const double scale = 255.0 / (range[1] - range[0]);
  return PixelArray<vtkUnsignedCharArray>("Grey8", 1, px, [&](std::size_t k, int) {
    const double level = std::round((double(values[k]) - range[0]) * scale);
    return std::isfinite(level) ? std::min(255.0, std::max(0.0, level)) : 0.0;
  });
}

// Background-oriented schlieren's ReferenceIrradiance: the background
// without the volume.
void WriteReference(const schlieren::ShadowgraphImage& image, const Pixels& px,
                    vtkImageData* film) {
  if (image.referenceIrradiance.size() != static_cast<std::size_t>(px.W * px.H)) {
    return;
  }
  film->GetPointData()->AddArray(
      PixelArray<vtkFloatArray>("ReferenceIrradiance", 1, px,
                                [&](std::size_t k, int) { return image.referenceIrradiance[k]; }));
}

// The colour wheel's Colour: the mean colour of each pixel's light (RGB,
// 0 .. 1; black where no light lands).
void WriteColour(const schlieren::ShadowgraphImage& image, const Pixels& px, vtkImageData* film) {
  if (image.colour.size() != static_cast<std::size_t>(3 * px.W * px.H)) {
    return;
  }
  film->GetPointData()->AddArray(
      PixelArray<vtkFloatArray>("Colour", 3, px, [&](std::size_t k, int c) {
        const double irradiance = image.irradiance[k];
        const double value =
            irradiance > 0 ? image.colour[3 * k + std::size_t(c)] / irradiance : 0.0;
        // Held to 0 .. 1 against round-off only.
        return std::min(1.0, std::max(0.0, value));
      }));
}

void WriteFieldData(const schlieren::Scene& scene, const schlieren::ShadowgraphImage& image,
                    vtkImageData* film) {
  // Where the light went (units of source irradiance x m^2): the last five add
  // up to Source; Sensed / Source is the share on the film.
  AddFieldArray<vtkDoubleArray>(film, "PowerBudget",
                                {image.power.source, image.power.sensed, image.power.outside,
                                 image.power.blocked, image.power.lost, image.power.failed},
                                {"Source", "Sensed", "Outside", "Blocked", "Lost", "Failed"});
  // The beam mesh's rays, all passes and refinement rounds, and its deepest level.
  AddFieldArray<vtkDoubleArray>(film, "TracedRays", {double(image.tracedRays)});
  AddFieldArray<vtkIntArray>(film, "RefinementLevels", {double(image.refinementLevels)});
  // A perturbed sampled source: its check direction's error against the
  // traced rays (film pixels, share of the source image on the cutoff plane).
  if (!std::isnan(image.perturbationFilmError)) {
    AddFieldArray<vtkDoubleArray>(film, "SourcePerturbationError",
                                  {image.perturbationFilmError, image.perturbationCutoffError},
                                  {"FilmPixels", "SourceImage"});
  }
  // The scalars' range that puts undisturbed light at mid-grey (the plugin's
  // first look takes its colour map's range from it).
  const std::array<double, 2> range = schlieren::greyRange(scene);
  AddFieldArray<vtkDoubleArray>(film, "GreyRange", {range[0], range[1]});
  // The same for the Irradiance array itself (GreyRange is the counts' full
  // scale under a camera).
  const std::array<double, 2> light = schlieren::irradianceGreyRange(scene);
  AddFieldArray<vtkDoubleArray>(film, "IrradianceGreyRange", {light[0], light[1]});
}

} // namespace

void WriteFilm(const schlieren::Scene& scene, const schlieren::ShadowgraphImage& image,
               const OutputGeometry& geometry, vtkImageData* film) {
  Place(film, geometry);
  const Pixels px = PixelsOf(image, film, geometry);
  vtkSmartPointer<vtkFloatArray> irradiance = PixelArray<vtkFloatArray>(
      "Irradiance", 1, px, [&](std::size_t k, int) { return image.irradiance[k]; });
  // Irradiance beside the scalars: Counts with the camera, else Grey8.
  film->GetPointData()->AddArray(irradiance);
  const std::array<double, 2> range = schlieren::greyRange(scene);
  if (scene.sensor != schlieren::SensorType::Camera) {
    film->GetPointData()->SetScalars(Grey8(image.irradiance, range, px));
  } else {
    const std::vector<std::uint16_t> counts =
        schlieren::recordCounts(scene.camera, image.irradiance);
    film->GetPointData()->AddArray(Grey8(counts, range, px));
    if (scene.camera.bitDepth <= 8) {
      WriteCounts<vtkUnsignedCharArray>(counts, px, film);
    } else {
      WriteCounts<vtkUnsignedShortArray>(counts, px, film);
    }
  }
  WriteColour(image, px, film);
  WriteReference(image, px, film);
  WriteFieldData(scene, image, film);
}

void WriteMap(const schlieren::ShadowgraphImage& image, const OutputGeometry& geometry,
              vtkImageData* map) {
  Place(map, geometry);
  const Pixels px = PixelsOf(image, map, geometry);
  const bool haveMap = image.deflection.size() == static_cast<std::size_t>(2 * px.W * px.H) &&
                       image.opticalPathDifference.size() == static_cast<std::size_t>(px.W * px.H);
  const float nan = std::nanf("");
  vtkSmartPointer<vtkFloatArray> deflection =
      PixelArray<vtkFloatArray>("Deflection", 2, px, [&](std::size_t k, int c) {
        return haveMap ? static_cast<float>(image.deflection[2 * k + std::size_t(c)]) : nan;
      });
  deflection->SetComponentName(0, "u");
  deflection->SetComponentName(1, "v");
  map->GetPointData()->AddArray(deflection);
  map->GetPointData()->SetScalars(
      PixelArray<vtkFloatArray>("OpticalPathDifference", 1, px, [&](std::size_t k, int) {
        return haveMap ? static_cast<float>(image.opticalPathDifference[k]) : nan;
      }));
}

void WriteOutputs(const schlieren::Scene& scene, const schlieren::ShadowgraphImage& image,
                  const schlieren::ImageLayout& layout, const InputGrid& grid, vtkImageData* film,
                  vtkImageData* map) {
  const double ls = scene.lengthScale, layer = grid.layer[layout.axis];
  WriteFilm(scene, image,
            ToDatasetUnits(layout, layout.focusPlane, grid.centre, ls, layer, scene.filmPlane),
            film);
  if (map) {
    WriteMap(image,
             ToDatasetUnits(layout, layout.sourcePlane, grid.centre, ls, layer, scene.filmPlane),
             map);
  }
}

void AddPieceStats(const std::vector<double>& trace, const std::vector<double>& memory,
                   vtkImageData* film) {
  AddFieldArray<vtkDoubleArray>(film, "PieceTrace", trace,
                                {"Rounds", "HandedOff", "Received", "BytesSent", "OwnedCells",
                                 "DepositedBeams", "GatheredRays", "HeldVertices"});
  AddFieldArray<vtkDoubleArray>(film, "PieceMemory", memory,
                                {"Samples", "HeldWhole", "BuildBytesPerSample"});
}

bool RenderReportingErrors(vtkAlgorithm* self, const char* outOfMemory, vtkImageData* film,
                           vtkImageData* map, const std::function<void()>& render) {
  try {
    render();
    return true;
  } catch (const std::bad_alloc&) {
    vtkErrorWithObjectMacro(self, "Out of memory while rendering: " << outOfMemory);
  } catch (const std::exception& e) {
    vtkErrorWithObjectMacro(self, << e.what());
  }
  film->Initialize();
  if (map) {
    map->Initialize();
  }
  return false;
}

} // namespace schlierenvtk
