#include "vtkSchlierenImageFilter.h"

#include "SchlierenBackgroundImage.h"
#include "SchlierenDistributed.h"
#include "SchlierenIndexSlabs.h"
#include "SchlierenInputGrid.h"
#include "SchlierenRefractiveIndex.h"

#include "vtkCellData.h"
#include "vtkDataSet.h"
#include "vtkDataSetAttributes.h"
#include "vtkDemandDrivenPipeline.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationExecutivePortVectorKey.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"

#include "schlieren/imager/Imager.h"
#include "schlieren/medium/Ambient.h"
#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/medium/Spectral.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Bos.h"
#include "schlieren/modes/Interferometer.h"
#include "schlieren/rays/PieceTrace.h"
#include "schlieren/scene/Scene.h"
#include "schlieren/sensor/Sensor.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Memory.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <exception>
#include <memory>
#include <sstream>
#include <type_traits>

vtkStandardNewMacro(vtkSchlierenImageFilter);

struct vtkSchlierenImageFilter::Internals {
  schlieren::Scene Scene;
};

// The arrays RequestData found, with their association.
struct vtkSchlierenImageFilter::Arrays : schlierenvtk::IndexArrays {
  int Association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  // Blanked samples of a vtkUniformGrid, merged with vtkValidPointMask.
  vtkSmartPointer<vtkUnsignedCharArray> Blanking;
};

// The enumerations follow the core's, so that a cast translates them.
static_assert(int(schlieren::Accuracy::Draft) == vtkSchlierenImageFilter::DRAFT &&
                  int(schlieren::Accuracy::Reference) == vtkSchlierenImageFilter::REFERENCE &&
                  int(schlieren::Accuracy::Custom) == vtkSchlierenImageFilter::CUSTOM,
              "Accuracy presets");
static_assert(int(schlieren::CutoffShape::None) == vtkSchlierenImageFilter::NO_CUTOFF &&
                  int(schlieren::CutoffShape::AnnularStop) ==
                      vtkSchlierenImageFilter::ANNULAR_STOP &&
                  int(schlieren::CutoffShape::GradedFilter) ==
                      vtkSchlierenImageFilter::GRADED_FILTER &&
                  int(schlieren::CutoffShape::ColourWheel) == vtkSchlierenImageFilter::COLOUR_WHEEL,
              "Cutoff shapes");
static_assert(int(schlieren::ImagingMode::Schlieren) == vtkSchlierenImageFilter::SCHLIEREN &&
                  int(schlieren::ImagingMode::Interferometry) ==
                      vtkSchlierenImageFilter::INTERFEROMETRY &&
                  int(schlieren::ImagingMode::BackgroundOrientedSchlieren) ==
                      vtkSchlierenImageFilter::BACKGROUND_ORIENTED_SCHLIEREN &&
                  int(schlieren::SensorType::Camera) == vtkSchlierenImageFilter::CAMERA &&
                  int(schlieren::FilmPlane::XY) == vtkSchlierenImageFilter::XY_PLANE &&
                  int(schlieren::DensitySource::IdealGas) == vtkSchlierenImageFilter::IDEAL_GAS &&
                  int(schlieren::Sampling::Impulse) == vtkSchlierenImageFilter::IMPULSE &&
                  int(schlieren::GradientMethod::Spectral) == vtkSchlierenImageFilter::SPECTRAL &&
                  int(schlieren::RaySystem::OpticalVector) == vtkSchlierenImageFilter::EULER_RK4 &&
                  int(schlieren::SourceShape::Circle) == vtkSchlierenImageFilter::CIRCLE &&
                  int(schlieren::SourceModel::Sampled) == vtkSchlierenImageFilter::SAMPLED &&
                  int(schlieren::LensModel::Thick) == vtkSchlierenImageFilter::THICK_LENS,
              "Enumerations");

//------------------------------------------------------------------------------
// Each property reads and writes one field of the scene. Values are stored as
// given; RequestData refuses those out of range, naming the property.
namespace {
// Stores `given` in a scene field, marking the filter modified if it differs.
template <class T> void Store(vtkObject* self, T& stored, const T& given) {
  if (!(stored == given)) {
    stored = given;
    self->Modified();
  }
}
} // namespace

#define SCHLIEREN_PROPERTY(Name, Type, field)                                                      \
  void vtkSchlierenImageFilter::Set##Name(Type value) {                                            \
    auto& stored = this->Internal->Scene.field;                                                    \
    Store(this, stored, static_cast<std::decay_t<decltype(stored)>>(value));                       \
  }                                                                                                \
  Type vtkSchlierenImageFilter::Get##Name() const {                                                \
    return static_cast<Type>(this->Internal->Scene.field);                                         \
  }

SCHLIEREN_PROPERTY(DensitySource, int, medium.densitySource)
SCHLIEREN_PROPERTY(GasConstant, double, medium.gasConstant)
SCHLIEREN_PROPERTY(BackgroundPressure, double, medium.backgroundPressure)
SCHLIEREN_PROPERTY(Upsampling, int, medium.upsampling)
SCHLIEREN_PROPERTY(GladstoneDaleCoefficient, double, medium.gladstoneDaleCoefficient)
SCHLIEREN_PROPERTY(Wavelength, double, medium.wavelength)
SCHLIEREN_PROPERTY(Gradient, int, medium.gradient)
SCHLIEREN_PROPERTY(Mode, int, mode)
SCHLIEREN_PROPERTY(Accuracy, int, accuracy)
SCHLIEREN_PROPERTY(ViewAxis, int, viewAxis)
SCHLIEREN_PROPERTY(ScreenDistance, double, screenDistance)
SCHLIEREN_PROPERTY(LengthScale, double, lengthScale)
SCHLIEREN_PROPERTY(FilmPlane, int, filmPlane)
SCHLIEREN_PROPERTY(Sensor, int, sensor)
SCHLIEREN_PROPERTY(BitDepth, int, camera.bitDepth)
SCHLIEREN_PROPERTY(FullWellCapacity, double, camera.fullWellCapacity)
SCHLIEREN_PROPERTY(BackgroundLevel, double, camera.backgroundLevel)
SCHLIEREN_PROPERTY(Gamma, double, camera.gamma)
SCHLIEREN_PROPERTY(ReadNoise, double, camera.readNoise)
SCHLIEREN_PROPERTY(ShotNoise, bool, camera.shotNoise)
SCHLIEREN_PROPERTY(NoiseSeed, int, camera.noiseSeed)
SCHLIEREN_PROPERTY(FillFactor, double, camera.fillFactor)
SCHLIEREN_PROPERTY(Sampling, int, sampling)
SCHLIEREN_PROPERTY(BeamSubdivision, int, custom.beamSubdivision)
SCHLIEREN_PROPERTY(BeamRefinement, int, custom.refinement.mode)
SCHLIEREN_PROPERTY(RefinementTolerance, double, custom.refinement.tolerance)
SCHLIEREN_PROPERTY(MaxRefinementLevels, int, custom.refinement.maxLevels)
SCHLIEREN_PROPERTY(StepSize, double, custom.stepSize)
SCHLIEREN_PROPERTY(Integrator, int, custom.integrator)
SCHLIEREN_PROPERTY(BFEC, bool, custom.bfec)
SCHLIEREN_PROPERTY(SourceSamples, int, custom.sourceSamples)
SCHLIEREN_PROPERTY(KnifeEdgeAngle, double, knifeEdgeAngle)
SCHLIEREN_PROPERTY(FocalLength, double, bench.lens.focalLength)
SCHLIEREN_PROPERTY(LensModel, int, bench.lens.model)
SCHLIEREN_PROPERTY(LensDistance, double, bench.lens.distance)
SCHLIEREN_PROPERTY(LensRadius1, double, bench.lens.radius1)
SCHLIEREN_PROPERTY(LensRadius2, double, bench.lens.radius2)
SCHLIEREN_PROPERTY(LensThickness, double, bench.lens.thickness)
SCHLIEREN_PROPERTY(GlassIndex, double, bench.lens.glassIndex)
SCHLIEREN_PROPERTY(LensAperture, double, bench.lens.aperture)
SCHLIEREN_PROPERTY(CutoffShape, int, bench.cutoff.shape)
SCHLIEREN_PROPERTY(Cutoff, double, bench.cutoff.blockedFraction)
SCHLIEREN_PROPERTY(StopDiameter, double, bench.cutoff.outerDiameter)
SCHLIEREN_PROPERTY(StopInnerDiameter, double, bench.cutoff.innerDiameter)
SCHLIEREN_PROPERTY(GradedWidth, double, bench.cutoff.gradedWidth)
SCHLIEREN_PROPERTY(ColourWheelRadius, double, bench.cutoff.colourWheelRadius)
SCHLIEREN_PROPERTY(SourceShape, int, bench.source.shape)
SCHLIEREN_PROPERTY(SourceSize, double, bench.source.size)
SCHLIEREN_PROPERTY(SourceModel, int, bench.source.model)
SCHLIEREN_PROPERTY(BackgroundDistance, double, bos.backgroundDistance)
SCHLIEREN_PROPERTY(DotSize, double, bos.pattern.dotSize)
SCHLIEREN_PROPERTY(DotDensity, double, bos.pattern.dotDensity)
SCHLIEREN_PROPERTY(PatternSeed, int, bos.pattern.seed)
#undef SCHLIEREN_PROPERTY

void vtkSchlierenImageFilter::SetBackgroundImage(const char* fileName) {
  Store(this, this->Internal->Scene.backgroundImage, std::string(fileName ? fileName : ""));
}

const char* vtkSchlierenImageFilter::GetBackgroundImage() const {
  return this->Internal->Scene.backgroundImage.c_str();
}

void vtkSchlierenImageFilter::SetSpeciesCoefficients(const char* text) {
  Store(this, this->Internal->Scene.medium.speciesCoefficients, std::string(text ? text : ""));
}

const char* vtkSchlierenImageFilter::GetSpeciesCoefficients() const {
  return this->Internal->Scene.medium.speciesCoefficients.c_str();
}

void vtkSchlierenImageFilter::SetImageResolution(int width, int height) {
  Store(this, this->Internal->Scene.imageResolution, std::array<int, 2>{width, height});
}

void vtkSchlierenImageFilter::SetImageResolution(const int resolution[2]) {
  this->SetImageResolution(resolution[0], resolution[1]);
}

const int* vtkSchlierenImageFilter::GetImageResolution() const {
  return this->Internal->Scene.imageResolution.data();
}

void vtkSchlierenImageFilter::GetImageResolution(int resolution[2]) const {
  resolution[0] = this->Internal->Scene.imageResolution[0];
  resolution[1] = this->Internal->Scene.imageResolution[1];
}

void vtkSchlierenImageFilter::SetImageWindow(double u0, double v0, double u1, double v1) {
  Store(this, this->Internal->Scene.imageWindow, std::array<double, 4>{u0, v0, u1, v1});
}

void vtkSchlierenImageFilter::SetImageWindow(const double window[4]) {
  this->SetImageWindow(window[0], window[1], window[2], window[3]);
}

const double* vtkSchlierenImageFilter::GetImageWindow() const {
  return this->Internal->Scene.imageWindow.data();
}

void vtkSchlierenImageFilter::GetImageWindow(double window[4]) const {
  for (std::size_t c = 0; c < 4; ++c) {
    window[c] = this->Internal->Scene.imageWindow[c];
  }
}

void vtkSchlierenImageFilter::SetReferenceTilt(double tu, double tv) {
  Store(this, this->Internal->Scene.referenceTilt, std::array<double, 2>{tu, tv});
}

void vtkSchlierenImageFilter::SetReferenceTilt(const double tilt[2]) {
  this->SetReferenceTilt(tilt[0], tilt[1]);
}

const double* vtkSchlierenImageFilter::GetReferenceTilt() const {
  return this->Internal->Scene.referenceTilt.data();
}

void vtkSchlierenImageFilter::GetReferenceTilt(double tilt[2]) const {
  tilt[0] = this->Internal->Scene.referenceTilt[0];
  tilt[1] = this->Internal->Scene.referenceTilt[1];
}

namespace {

using schlieren::InvalidInput;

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
OutputGeometry ToDatasetUnits(const schlieren::ImageLayout& layout,
                              const std::array<int, 2>& pixels, double plane,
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
    o.Extent[2 * a + 1] = pixels[static_cast<std::size_t>(c)] - 1;
    o.Spacing[a] = layout.spacing[static_cast<std::size_t>(c)] / ls;
    o.Origin[a] = centre[world] + layout.origin[static_cast<std::size_t>(c)] / ls;
  }
  return o;
}

// The film's active scalars: Counts with the camera, else Irradiance.
int FilmScalarType(const schlieren::Scene& scene) {
  if (scene.sensor != schlieren::SensorType::Camera) {
    return VTK_FLOAT;
  }
  return scene.camera.bitDepth <= 8 ? VTK_UNSIGNED_CHAR : VTK_UNSIGNED_SHORT;
}

// The medium's box in metres from its centre, from bounds in dataset units.
schlieren::Box BoxFromCentre(const double lo[3], const double hi[3], const double centre[3],
                             double ls) {
  return {{(lo[0] - centre[0]) * ls, (lo[1] - centre[1]) * ls, (lo[2] - centre[2]) * ls},
          {(hi[0] - centre[0]) * ls, (hi[1] - centre[1]) * ls, (hi[2] - centre[2]) * ls}};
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

// Forwards the core's progress to the filter; cancels when the user aborts
// (over several ranks the trace's rounds agree on that instead).
class ProgressAdapter final : public schlieren::ProgressObserver {
public:
  ProgressAdapter(vtkAlgorithm* algorithm, double begin, double end, bool cancels)
      : Algorithm(algorithm), Begin(begin), End(end), Cancels(cancels) {}
  bool report(double fraction) override {
    this->Algorithm->UpdateProgress(this->Begin + fraction * (this->End - this->Begin));
    return !this->Cancels || !this->Algorithm->GetAbortExecute();
  }

private:
  vtkAlgorithm* Algorithm;
  double Begin, End;
  bool Cancels;
};

const char* AssociationName(int association) {
  return association == vtkDataObject::FIELD_ASSOCIATION_CELLS ? "cell data" : "point data";
}

// Whether SetInputArrayToProcess(index, ...) was called: asking for an unset
// index makes VTK print an error of its own.
bool ArraySelected(vtkAlgorithm* algorithm, int index) {
  vtkInformation* info = algorithm->GetInputArrayInformation(index);
  return info && (info->Has(vtkDataObject::FIELD_NAME()) ||
                  info->Has(vtkDataObject::FIELD_ATTRIBUTE_TYPE()));
}

// An input array by its index in SetInputArrayToProcess, with its name for
// messages; null (and an error in `problem`) when unset, missing or not point
// or cell data.
vtkDataArray* SelectedArray(vtkInformation* arrayInfo, vtkDataArray* array, int association,
                            const char* role, const char* how, std::string& name,
                            std::string& problem) {
  const bool byName = arrayInfo && arrayInfo->Has(vtkDataObject::FIELD_NAME());
  name = byName ? arrayInfo->Get(vtkDataObject::FIELD_NAME())
                : (array && array->GetName() ? array->GetName() : "(active scalars)");
  std::string lowerRole = role;
  lowerRole[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(lowerRole[0])));
  if (!array) {
    problem = byName ? std::string(role) + " array '" + name +
                           "' not found in the input's point or cell data, or not numeric."
                     : "No " + lowerRole + " array selected" + how;
    return nullptr;
  }
  if (association != vtkDataObject::FIELD_ASSOCIATION_POINTS &&
      association != vtkDataObject::FIELD_ASSOCIATION_CELLS) {
    problem = std::string(role) + " array '" + name + "' must be point or cell data.";
    return nullptr;
  }
  return array;
}

// A vtkUniformGrid's blanking (hidden points for point data, hidden cells for
// cell data) as a valid-sample mask, merged with vtkValidPointMask; null when
// nothing is blanked.
vtkSmartPointer<vtkUnsignedCharArray> BlankingMask(vtkDataSetAttributes* attributes, bool cells,
                                                   vtkDataArray* validMask) {
  vtkDataArray* ghosts = attributes->GetArray(vtkDataSetAttributes::GhostArrayName());
  const int hidden = cells ? static_cast<int>(vtkDataSetAttributes::HIDDENCELL)
                           : static_cast<int>(vtkDataSetAttributes::HIDDENPOINT);
  if (!ghosts || ghosts->GetNumberOfComponents() != 1) {
    return nullptr;
  }
  const vtkIdType n = ghosts->GetNumberOfTuples();
  auto mask = vtkSmartPointer<vtkUnsignedCharArray>::New();
  mask->SetName("vtkValidPointMask");
  mask->SetNumberOfTuples(n);
  bool any = false;
  for (vtkIdType i = 0; i < n; ++i) {
    const bool blanked = (static_cast<int>(ghosts->GetTuple1(i)) & hidden) != 0;
    const bool valid = !blanked && (!validMask || i >= validMask->GetNumberOfTuples() ||
                                    validMask->GetTuple1(i) != 0);
    any = any || blanked;
    mask->SetValue(i, valid ? 1 : 0);
  }
  return any ? mask : nullptr;
}

// What the render needs, resolved and checked before anything large exists.
struct Plan {
  schlierenvtk::InputGrid Grid;
  schlieren::ResolvedScene Resolved;
};

// The render's result, with the layout of the medium it went through.
struct Rendered {
  schlieren::ShadowgraphImage Image;
  schlieren::ImageLayout Layout;
};

// The spline derivative of a uniform grid, from density or p and T alone:
// the index goes slab by slab into the medium's coefficients.
bool BuildsBySlabs(const schlieren::Scene& scene, const schlierenvtk::InputGrid& grid,
                   const schlierenvtk::IndexArrays& arrays) {
  return grid.uniform && scene.medium.upsampling == 1 &&
         scene.medium.gradient == schlieren::GradientMethod::SplineDerivative &&
         schlierenvtk::IndexBySlabs(arrays);
}

// Before the copies, what coexists at the peak: the medium as it is built,
// the render's own buffers and, unless built by slabs, the arrays read as
// doubles and n.
// `held`: the samples this rank holds, when it renders a piece (by arrays).
void CheckMemory(const schlieren::Scene& scene, const Plan& plan,
                 const schlierenvtk::IndexArrays& arrays, double held) {
  const schlierenvtk::InputGrid& grid = plan.Grid;
  const schlieren::ShadowgraphConfig& config = plan.Resolved.config;
  const double count =
      held >= 0 ? held : double(grid.dims[0]) * double(grid.dims[1]) * double(grid.dims[2]);
  const double arraysRead = double(arrays.fractions.size()) + (arrays.density ? 1.0 : 2.0) +
                            (arrays.validMask ? 1.0 : 0.0);
  const double index =
      held < 0 && BuildsBySlabs(scene, grid, arrays) ? 0.0 : count * 8.0 * (arraysRead + 1.0);
  const int up = scene.medium.upsampling;
  const double medium = grid.uniform ? schlieren::SplineMedium<float>::estimatedBuildBytes(
                                           count * std::pow(double(up), 3.0), scene.medium.gradient)
                                     : schlieren::CurvilinearMedium::estimatedBuildBytes(count);
  std::ostringstream what;
  what << "rendering the " << grid.dims[0] << " x " << grid.dims[1] << " x " << grid.dims[2] << " "
       << grid.kind
       << (held >= 0 ? " (this rank's piece: " + std::to_string(long(held)) + " samples)" : "")
       << (grid.uniform && up > 1 ? " (upsampled " + std::to_string(up) + " times)" : "") << " at "
       << config.width << " x " << config.height;
  schlieren::checkMemory(index + medium + config.estimatedBytes(), what.str());
}

// The settings checked and resolved for this grid, the memory checked.
Plan MakePlan(const schlieren::Scene& scene, vtkDataSet* input,
              const schlierenvtk::IndexArrays& arrays, bool cells, double held = -1) {
  schlieren::validateScene(scene);
  Plan plan;
  plan.Grid = schlierenvtk::DescribeGrid(input, cells, scene.lengthScale);
  // Step sizes are in the input's cells (not the upsampled ones).
  const double* c = plan.Grid.centre;
  plan.Resolved = schlieren::resolveScene(scene, plan.Grid.cellSize, {c[0], c[1], c[2]});
  if (!plan.Grid.uniform) {
    // No deflection bound for curvilinear media: launch light over the whole
    // projection (only a smaller ImageWindow makes that more than its window).
    plan.Resolved.config.maxDisplacement = INFINITY;
  }
  plan.Resolved.config.validate();
  if (scene.mode == schlieren::ImagingMode::Schlieren) {
    plan.Resolved.bench.validate();
    schlieren::checkLensFits(
        plan.Resolved.bench.lens,
        BoxFromCentre(plan.Grid.lo, plan.Grid.hi, plan.Grid.centre, scene.lengthScale),
        plan.Resolved.config);
  }
  CheckMemory(scene, plan, arrays, held);
  return plan;
}

// Refractive index by Gladstone-Dale, from density or from p and T, in the
// order the grid's samples are traced.
schlierenvtk::IndexField IndexFromArrays(vtkAlgorithm* self, const schlieren::Scene& scene,
                                         const schlierenvtk::IndexArrays& arrays,
                                         const schlierenvtk::InputGrid& grid) {
  const schlierenvtk::IndexSettings& settings = scene.medium;
  schlierenvtk::IndexField field =
      schlierenvtk::ComputeRefractiveIndex(arrays, settings, grid.dims);
  if (!field.warning.empty()) {
    vtkWarningWithObjectMacro(self, << field.warning);
  }
  for (int a = 0; a < 3; ++a) {
    if (grid.reversed[static_cast<std::size_t>(a)]) {
      schlierenvtk::ReverseAxis(grid.dims, a, 1, field.n);
    }
  }
  return field;
}

// Renders through `medium` once it holds the field: the samples are freed
// first. False if the user aborted before the trace.
template <class M>
bool RenderThrough(vtkAlgorithm* self, const M& medium, const schlieren::Scene& scene,
                   const Plan& plan, Rendered& out, bool collective = false) {
  self->UpdateProgress(0.1);
  if (!collective && self->GetAbortExecute()) {
    return false;
  }
  ProgressAdapter progress(self, 0.1, 1.0, !collective);
  const schlieren::ResolvedScene& r = plan.Resolved;
  switch (scene.mode) {
  case schlieren::ImagingMode::Schlieren:
    out.Image = schlieren::renderSchlieren(medium, r.config, r.bench, &progress);
    break;
  case schlieren::ImagingMode::Interferometry:
    out.Image = schlieren::renderInterferogram(medium, r.config, r.interferometer, &progress);
    break;
  case schlieren::ImagingMode::BackgroundOrientedSchlieren: {
    schlieren::BosSetup bos = r.bos;
    if (!scene.backgroundImage.empty()) {
      bos.pattern = schlierenvtk::ReadBackgroundImage(scene.backgroundImage);
    }
    out.Image = schlieren::renderBos(medium, r.config, bos, &progress);
    break;
  }
  default:
    out.Image = schlieren::renderShadowgraph(medium, r.config, &progress);
  }
  out.Layout = schlieren::imageLayout(medium.bounds(), r.config);
  return !out.Image.cancelled;
}

bool TraceUniform(vtkAlgorithm* self, const schlieren::Scene& scene, Plan& plan,
                  std::vector<double> n, double ambient, Rendered& out) {
  schlieren::UniformGrid samples = plan.Grid.grid;
  if (scene.medium.upsampling > 1) {
    schlieren::UniformGrid fine;
    n = schlieren::spectralUpsample(samples, n, scene.medium.upsampling, fine);
    samples = fine;
  }
  const schlieren::SplineMedium<float> medium(samples, n.data(), n.size(), ambient,
                                              scene.medium.gradient);
  n = {};
  return RenderThrough(self, medium, scene, plan, out);
}

// The spline derivative built slab by slab from the arrays (BuildsBySlabs):
// no volume of doubles; the medium finds the boundary-mean ambient itself.
bool TraceSlabs(vtkAlgorithm* self, const schlieren::Scene& scene, Plan& plan,
                const schlierenvtk::IndexArrays& arrays, Rendered& out) {
  schlierenvtk::IndexSlabs slabs(arrays, scene.medium, plan.Grid.dims, plan.Grid.reversed);
  const schlieren::SplineMedium<float> medium(
      plan.Grid.grid, [&](int k, double* slab, bool rim) { slabs(k, slab, rim); }, std::nan(""));
  self->UpdateProgress(0.05);
  return RenderThrough(self, medium, scene, plan, out);
}

// Curvilinear: the spline of n in logical space, differentiated through the
// map; the uniform-grid options have no meaning there.
bool TraceCurvilinear(vtkAlgorithm* self, const schlieren::Scene& scene, Plan& plan,
                      std::vector<double> n, double ambient, Rendered& out) {
  schlierenvtk::InputGrid& grid = plan.Grid;
  if (scene.medium.upsampling > 1 ||
      scene.medium.gradient != schlieren::GradientMethod::SplineDerivative) {
    vtkWarningWithObjectMacro(self, "Upsampling and the Finite Difference and Spectral gradients "
                                    "apply to uniform grids; this "
                                        << grid.kind
                                        << " is curvilinear and uses the spline derivative as "
                                           "it is.");
  }
  std::unique_ptr<schlieren::CurvilinearMedium> medium;
  try {
    medium = std::make_unique<schlieren::CurvilinearMedium>(
        grid.dims, grid.points.data(), grid.points.size(), n.data(), n.size(), ambient);
  } catch (const InvalidInput& e) {
    // The filter has already put the grid's middle cell right-handed.
    throw InvalidInput(std::string(e.what()) +
                       (grid.reversed[0] ? " (this grid's i axis was reversed to make its middle "
                                           "cell right-handed; a grid whose handedness changes "
                                           "folds onto itself)"
                                         : ""));
  }
  n = {};
  grid.points = {};
  return RenderThrough(self, *medium, scene, plan, out);
}

// The core stores u fastest; VTK stores x fastest: strides map one to the other.
struct Strides {
  vtkIdType U, V;
};
Strides PixelStrides(vtkImageData* data, const OutputGeometry& geometry) {
  int dims[3];
  data->GetDimensions(dims);
  const vtkIdType stride[3] = {1, dims[0], static_cast<vtkIdType>(dims[0]) * dims[1]};
  return {stride[geometry.Axes[0]], stride[geometry.Axes[1]]};
}

// The camera's counts of the film's pixels, as the core orders them.
template <class ArrayT>
void WriteCounts(const schlieren::Scene& scene, const schlieren::ShadowgraphImage& image,
                 const Strides& st, vtkImageData* film) {
  const std::vector<std::uint16_t> counts = schlieren::recordCounts(scene.camera, image.irradiance);
  vtkNew<ArrayT> array;
  array->SetName("Counts");
  array->SetNumberOfTuples(static_cast<vtkIdType>(counts.size()));
  using Value = typename ArrayT::ValueType;
  for (vtkIdType j = 0; j < image.height; ++j) {
    for (vtkIdType i = 0; i < image.width; ++i) {
      array->SetValue(i * st.U + j * st.V,
                      static_cast<Value>(counts[static_cast<std::size_t>(j * image.width + i)]));
    }
  }
  film->GetPointData()->SetScalars(array);
}

// Background-oriented schlieren's ReferenceIrradiance: the background
// without the volume.
void WriteReference(const schlieren::ShadowgraphImage& image, const Strides& st,
                    vtkImageData* film) {
  const vtkIdType w = image.width, h = image.height;
  if (image.referenceIrradiance.size() != static_cast<std::size_t>(w * h)) {
    return;
  }
  vtkNew<vtkFloatArray> reference;
  reference->SetName("ReferenceIrradiance");
  reference->SetNumberOfTuples(w * h);
  for (vtkIdType j = 0; j < h; ++j) {
    for (vtkIdType i = 0; i < w; ++i) {
      reference->SetValue(
          i * st.U + j * st.V,
          static_cast<float>(image.referenceIrradiance[static_cast<std::size_t>(j * w + i)]));
    }
  }
  film->GetPointData()->AddArray(reference);
}

// The colour wheel's Colour: the mean colour of each pixel's light (RGB,
// 0 .. 1; black where no light lands).
void WriteColour(const schlieren::ShadowgraphImage& image, const Strides& st, vtkImageData* film) {
  const vtkIdType w = image.width, h = image.height;
  if (image.colour.size() != static_cast<std::size_t>(3 * w * h)) {
    return;
  }
  vtkNew<vtkFloatArray> colour;
  colour->SetName("Colour");
  colour->SetNumberOfComponents(3);
  colour->SetNumberOfTuples(w * h);
  for (vtkIdType j = 0; j < h; ++j) {
    for (vtkIdType i = 0; i < w; ++i) {
      const std::size_t k = static_cast<std::size_t>(j * w + i);
      const double irradiance = image.irradiance[k];
      for (int c = 0; c < 3; ++c) {
        const double value =
            irradiance > 0 ? image.colour[3 * k + std::size_t(c)] / irradiance : 0.0;
        // Held to 0 .. 1 against round-off only.
        colour->SetTypedComponent(i * st.U + j * st.V, c,
                                  static_cast<float>(std::min(1.0, std::max(0.0, value))));
      }
    }
  }
  film->GetPointData()->AddArray(colour);
}

void WriteFilm(const schlieren::Scene& scene, const schlieren::ShadowgraphImage& image,
               const OutputGeometry& geometry, vtkImageData* film) {
  Place(film, geometry);
  const Strides st = PixelStrides(film, geometry);
  const vtkIdType w = image.width, h = image.height;
  vtkNew<vtkFloatArray> irradiance;
  irradiance->SetName("Irradiance");
  irradiance->SetNumberOfTuples(w * h);
  for (vtkIdType j = 0; j < h; ++j) {
    for (vtkIdType i = 0; i < w; ++i) {
      irradiance->SetValue(
          i * st.U + j * st.V,
          static_cast<float>(image.irradiance[static_cast<std::size_t>(j * w + i)]));
    }
  }
  if (scene.sensor != schlieren::SensorType::Camera) {
    film->GetPointData()->SetScalars(irradiance);
  } else {
    // Irradiance beside the counts, which are the scalars (setting them
    // replaces the scalars array before them).
    film->GetPointData()->AddArray(irradiance);
    if (scene.camera.bitDepth <= 8) {
      WriteCounts<vtkUnsignedCharArray>(scene, image, st, film);
    } else {
      WriteCounts<vtkUnsignedShortArray>(scene, image, st, film);
    }
  }
  WriteColour(image, st, film);
  WriteReference(image, st, film);
  // Where the light went (units of source irradiance x m^2): the last five add
  // up to Source; Sensed / Source is the share on the film.
  vtkNew<vtkDoubleArray> power;
  power->SetName("PowerBudget");
  const char* const parts[] = {"Source", "Sensed", "Outside", "Blocked", "Lost", "Failed"};
  const double values[] = {image.power.source,  image.power.sensed, image.power.outside,
                           image.power.blocked, image.power.lost,   image.power.failed};
  power->SetNumberOfComponents(6);
  for (int c = 0; c < 6; ++c) {
    power->SetComponentName(c, parts[c]);
  }
  power->InsertNextTuple(values);
  film->GetFieldData()->AddArray(power);
  // The beam mesh's rays, all passes and refinement rounds, and its deepest level.
  vtkNew<vtkDoubleArray> traced;
  traced->SetName("TracedRays");
  traced->InsertNextValue(double(image.tracedRays));
  film->GetFieldData()->AddArray(traced);
  vtkNew<vtkIntArray> levels;
  levels->SetName("RefinementLevels");
  levels->InsertNextValue(image.refinementLevels);
  film->GetFieldData()->AddArray(levels);
  // The scalars' range that puts undisturbed light at mid-grey (the plugin's
  // first look takes its colour map's range from it).
  vtkNew<vtkDoubleArray> grey;
  grey->SetName("GreyRange");
  const std::array<double, 2> range = schlieren::greyRange(scene);
  grey->InsertNextValue(range[0]);
  grey->InsertNextValue(range[1]);
  film->GetFieldData()->AddArray(grey);
}

// Deflection and optical path difference, NaN where the map has no value.
void WriteMap(const schlieren::ShadowgraphImage& image, const OutputGeometry& geometry,
              vtkImageData* map) {
  Place(map, geometry);
  const Strides st = PixelStrides(map, geometry);
  const vtkIdType su = st.U, sv = st.V;
  const vtkIdType w = image.width, h = image.height;
  vtkNew<vtkFloatArray> deflection;
  deflection->SetName("Deflection");
  deflection->SetNumberOfComponents(2);
  deflection->SetComponentName(0, "u");
  deflection->SetComponentName(1, "v");
  deflection->SetNumberOfTuples(w * h);
  vtkNew<vtkFloatArray> opd;
  opd->SetName("OpticalPathDifference");
  opd->SetNumberOfTuples(w * h);
  const bool haveMap = image.deflection.size() == static_cast<std::size_t>(2 * w * h) &&
                       image.opticalPathDifference.size() == static_cast<std::size_t>(w * h);
  const float nan = std::nanf("");
  for (vtkIdType j = 0; j < h; ++j) {
    for (vtkIdType i = 0; i < w; ++i) {
      const std::size_t k = static_cast<std::size_t>(j * w + i);
      const vtkIdType id = i * su + j * sv;
      for (int c = 0; c < 2; ++c) {
        deflection->SetTypedComponent(
            id, c, haveMap ? static_cast<float>(image.deflection[2 * k + std::size_t(c)]) : nan);
      }
      opd->SetValue(id, haveMap ? static_cast<float>(image.opticalPathDifference[k]) : nan);
    }
  }
  map->GetPointData()->AddArray(deflection);
  map->GetPointData()->SetScalars(opd);
}

// Light the schlieren head did not pass (outside its clear aperture, or
// totally reflected) is accounted as Lost; say so when it is a visible share.
void ReportLostLight(vtkAlgorithm* self, const schlieren::Scene& scene,
                     const schlieren::ShadowgraphImage& image) {
  if (scene.mode != schlieren::ImagingMode::Schlieren || !(image.power.source > 0)) {
    return;
  }
  const double share = image.power.lost / image.power.source;
  if (share > 1e-3) {
    vtkWarningWithObjectMacro(self, << 100.0 * share
                                    << " % of the light missed the schlieren lens (its clear "
                                       "aperture, LensAperture, or a thick lens's rim, where "
                                       "LensRadius1, LensRadius2 and LensThickness make its "
                                       "surfaces meet) and is lost; the PowerBudget field "
                                       "data has the amount.");
  }
}

// The whole render: plan, index, trace, outputs. Throws on bad input; leaves
// the outputs empty when the user aborts.
// How many algorithms read output `port`.
int Consumers(vtkInformationVector* outputVector, int port) {
  return vtkExecutive::CONSUMERS()->Length(outputVector->GetInformationObject(port));
}

// map null: the source-plane map is not wanted.
void Render(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataSet* input,
            const schlierenvtk::IndexArrays& arrays, bool cells, vtkImageData* film,
            vtkImageData* map) {
  Plan plan = MakePlan(scene, input, arrays, cells);
  plan.Resolved.config.sourceMap = map != nullptr;
  Rendered out;
  bool done = false;
  if (BuildsBySlabs(scene, plan.Grid, arrays)) {
    done = TraceSlabs(self, scene, plan, arrays, out);
  } else {
    schlierenvtk::IndexField field = IndexFromArrays(self, scene, arrays, plan.Grid);
    self->UpdateProgress(0.05);
    const double ambient = schlieren::boundaryMeanIndex(field.n.data(), plan.Grid.dims);
    done = plan.Grid.uniform
               ? TraceUniform(self, scene, plan, std::move(field.n), ambient, out)
               : TraceCurvilinear(self, scene, plan, std::move(field.n), ambient, out);
  }
  if (!done) {
    return;
  }
  const schlieren::ImageLayout& layout = out.Layout;
  const double ls = scene.lengthScale, layer = plan.Grid.layer[layout.axis];
  WriteFilm(scene, out.Image,
            ToDatasetUnits(layout, scene.imageResolution, layout.focusPlane, plan.Grid.centre, ls,
                           layer, scene.filmPlane),
            film);
  if (map) {
    WriteMap(out.Image,
             ToDatasetUnits(layout, scene.imageResolution, layout.sourcePlane, plan.Grid.centre, ls,
                            layer, scene.filmPlane),
             map);
  }
  ReportLostLight(self, scene, out.Image);
}

// What a rank holds of a render over several ranks, before the medium.
struct PieceSetup {
  Plan Whole; // the whole volume's plan
  schlierenvtk::InputGrid Grid;
  schlierenvtk::PieceSamples Samples;
  std::vector<double> N; // n over the piece and its ghosts
};

// The whole volume from the input's information, with no samples.
vtkSmartPointer<vtkImageData> WholeStub(vtkInformation* inInfo, const int whole[6]) {
  auto stub = vtkSmartPointer<vtkImageData>::New();
  double origin[3] = {0, 0, 0}, spacing[3] = {1, 1, 1};
  if (inInfo->Has(vtkDataObject::ORIGIN())) {
    inInfo->Get(vtkDataObject::ORIGIN(), origin);
  }
  if (inInfo->Has(vtkDataObject::SPACING())) {
    inInfo->Get(vtkDataObject::SPACING(), spacing);
  }
  stub->SetExtent(const_cast<int*>(whole));
  stub->SetOrigin(origin);
  stub->SetSpacing(spacing);
  return stub;
}

// This rank's plan and index (local work: errors are agreed on afterwards).
void SetUpPiece(vtkAlgorithm* self, const schlieren::Scene& scene, vtkInformation* inInfo,
                vtkImageData* input, const schlierenvtk::IndexArrays& arrays, bool cells,
                const schlierenvtk::Pieces& pieces, PieceSetup& setup) {
  int asked[6], got[6];
  schlierenvtk::RequestedExtent(pieces, asked);
  const bool mine = !pieces.Owned[static_cast<std::size_t>(pieces.Rank)].empty();
  input->GetExtent(got);
  for (int a = 0; mine && a < 3; ++a) {
    if (got[2 * a] > asked[2 * a] || got[2 * a + 1] < asked[2 * a + 1]) {
      std::ostringstream what;
      what << "rank " << pieces.Rank << "'s input holds the extent [" << got[0] << ", " << got[1]
           << "] x [" << got[2] << ", " << got[3] << "] x [" << got[4] << ", " << got[5]
           << "], not all of the piece and " << schlierenvtk::kGhostLevels
           << " ghost layers it asked for, [" << asked[0] << ", " << asked[1] << "] x [" << asked[2]
           << ", " << asked[3] << "] x [" << asked[4] << ", " << asked[5] << "]";
      throw InvalidInput(what.str());
    }
  }
  setup.Samples = schlierenvtk::SamplesOf(pieces, mine ? got : asked, cells);
  const std::array<int, 3>& d = setup.Samples.Dims;
  setup.Whole = MakePlan(scene, WholeStub(inInfo, pieces.Whole), arrays, cells,
                         double(d[0]) * double(d[1]) * double(d[2]));
  if (!mine) {
    return;
  }
  if (arrays.validMask) {
    for (vtkIdType i = 0; i < arrays.validMask->GetNumberOfTuples(); ++i) {
      if (arrays.validMask->GetTuple1(i) == 0) {
        throw InvalidInput("masked samples (vtkValidPointMask = 0) are filled over the whole "
                           "volume, which is not distributed yet: render this input on one rank");
      }
    }
  }
  setup.Grid = setup.Whole.Grid;
  setup.Grid.dims = d;
  setup.Grid.grid.dims = d;
  const schlieren::UniformGrid& g = setup.Whole.Grid.grid;
  const std::array<int, 3>& o = setup.Samples.Offset;
  setup.Grid.grid.origin = {g.origin.x + o[0] * g.spacing.x, g.origin.y + o[1] * g.spacing.y,
                            g.origin.z + o[2] * g.spacing.z};
  setup.N = IndexFromArrays(self, scene, arrays, setup.Grid).n;
}

// The medium over this rank's piece (an ambient stand-in for an empty one),
// built as one rank builds it (by slabs where it would, see BuildsBySlabs), so
// that the coefficients round alike.
std::unique_ptr<schlieren::SplineMedium<float>>
BuildPieceMedium(const schlieren::Scene& scene, const schlierenvtk::IndexArrays& arrays,
                 PieceSetup& setup, double ambient) {
  using Medium = schlieren::SplineMedium<float>;
  if (setup.N.empty()) {
    schlieren::UniformGrid none;
    const std::vector<double> n(none.sampleCount(), ambient);
    return std::make_unique<Medium>(none, n.data(), n.size(), ambient);
  }
  std::unique_ptr<Medium> medium;
  if (BuildsBySlabs(scene, setup.Whole.Grid, arrays)) {
    const std::size_t slab = std::size_t(setup.Grid.dims[0]) * std::size_t(setup.Grid.dims[1]);
    const double* n = setup.N.data();
    medium = std::make_unique<Medium>(
        setup.Grid.grid,
        [n, slab](int k, double* out, bool) {
          std::copy(n + std::size_t(k) * slab, n + std::size_t(k + 1) * slab, out);
        },
        ambient);
  } else {
    medium = std::make_unique<Medium>(setup.Grid.grid, setup.N.data(), setup.N.size(), ambient,
                                      scene.medium.gradient);
  }
  setup.N = {};
  return medium;
}

// Collective: every rank's trace counts and owned cells, in rank order.
std::vector<double> PieceStats(schlieren::PieceExchange& exchange,
                               const schlieren::PieceTraceStats& st,
                               const schlierenvtk::Pieces& pieces) {
  const schlieren::PieceExtent& own = pieces.Owned[static_cast<std::size_t>(pieces.Rank)];
  double cells = 1;
  for (int a = 0; a < 3; ++a) {
    cells *= own.empty() ? 0.0 : double(own.hi[a] - own.lo[a]);
  }
  return exchange.allGather(
      {double(st.rounds), double(st.handedOff), double(st.received), st.bytesSent, cells});
}

// The counts as the film's PieceTrace field data: one tuple per rank.
void AddPieceStats(const std::vector<double>& stats, vtkImageData* film) {
  vtkNew<vtkDoubleArray> array;
  array->SetName("PieceTrace");
  const char* const parts[] = {"Rounds", "HandedOff", "Received", "BytesSent", "OwnedCells"};
  array->SetNumberOfComponents(5);
  for (int c = 0; c < 5; ++c) {
    array->SetComponentName(c, parts[c]);
  }
  for (std::size_t k = 0; k + 5 <= stats.size(); k += 5) {
    array->InsertNextTuple(stats.data() + k);
  }
  film->GetFieldData()->AddArray(array);
}

// One rank's share of a render over several (SchlierenDistributed.h): its
// piece's medium, the trace shared with the others, the outputs on rank 0.
// `problem`: this rank's error so far; errors are agreed on before each
// collective step, so that no rank waits for one that gave up.
void RenderPieces(vtkAlgorithm* self, const schlieren::Scene& scene, vtkInformation* inInfo,
                  vtkImageData* input, const schlierenvtk::IndexArrays& arrays, bool cells,
                  const schlierenvtk::Pieces& pieces, std::string problem, vtkImageData* film,
                  vtkImageData* map) {
  schlierenvtk::ControllerExchange exchange(pieces.Controller);
  schlierenvtk::Agree(exchange, problem);
  // An empty piece has no arrays to say where the samples sit; every rank
  // traces the map's rays if any rank's map is wanted.
  const std::vector<double> agreed = exchange.allMax({cells ? 1.0 : 0.0, map ? 1.0 : 0.0});
  cells = agreed[0] > 0;
  PieceSetup setup;
  try {
    SetUpPiece(self, scene, inInfo, input, arrays, cells, pieces, setup);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  schlierenvtk::Agree(exchange, problem);
  setup.Whole.Resolved.config.sourceMap = agreed[1] > 0;
  const double ambient = schlierenvtk::WholeBoundaryMean(exchange, setup.N, setup.Samples);
  std::unique_ptr<schlieren::SplineMedium<float>> piece;
  try {
    piece = BuildPieceMedium(scene, arrays, setup, ambient);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  schlierenvtk::Agree(exchange, problem);
  const schlieren::UniformGrid& g = setup.Whole.Grid.grid;
  const int axis = setup.Whole.Resolved.config.axis;
  std::array<double, 3> bound{INFINITY, INFINITY, INFINITY};
  bound[static_cast<std::size_t>(axis)] = schlierenvtk::WholeDeflectionBound(
      exchange, setup.Samples.OwnedHi[0] > setup.Samples.OwnedLo[0] ? piece.get() : nullptr,
      setup.Samples, axis, ambient, g.spacing[axis]);
  const schlieren::Box box = g.bounds();
  const schlieren::DistributedMedium<schlieren::SplineMedium<float>> medium(
      *piece, exchange, box, schlierenvtk::OwnedBoxes(pieces, g, box), ambient, bound,
      2.0 * std::min({g.spacing.x, g.spacing.y, g.spacing.z}),
      [self] { return self->GetAbortExecute() != 0; });
  Rendered out;
  const bool done = RenderThrough(self, medium, scene, setup.Whole, out, true);
  const std::vector<double> stats = PieceStats(exchange, medium.stats(), pieces);
  if (!done || pieces.Rank != 0) {
    return;
  }
  const schlieren::ImageLayout& layout = out.Layout;
  const schlierenvtk::InputGrid& grid = setup.Whole.Grid;
  const double ls = scene.lengthScale, layer = grid.layer[layout.axis];
  WriteFilm(scene, out.Image,
            ToDatasetUnits(layout, scene.imageResolution, layout.focusPlane, grid.centre, ls, layer,
                           scene.filmPlane),
            film);
  WriteMap(out.Image,
           ToDatasetUnits(layout, scene.imageResolution, layout.sourcePlane, grid.centre, ls, layer,
                          scene.filmPlane),
           map);
  ReportLostLight(self, scene, out.Image);
  AddPieceStats(stats, film);
}

// RenderPieces with its errors reported; 1 on success, else 0 and empty outputs.
int RenderPiecesReporting(vtkAlgorithm* self, const schlieren::Scene& scene, vtkInformation* inInfo,
                          vtkImageData* input, const schlierenvtk::IndexArrays& arrays, bool cells,
                          const schlierenvtk::Pieces& pieces, const std::string& problem,
                          vtkImageData* film, vtkImageData* map) {
  try {
    RenderPieces(self, scene, inInfo, input, arrays, cells, pieces, problem, film, map);
    return 1;
  } catch (const std::bad_alloc&) {
    vtkErrorWithObjectMacro(self, "Out of memory while rendering: lower ImageResolution, "
                                  "BeamSubdivision or the accuracy, or run on more ranks.");
  } catch (const std::exception& e) {
    vtkErrorWithObjectMacro(self, << e.what());
  }
  film->Initialize();
  if (map) {
    map->Initialize();
  }
  return 0;
}

} // namespace

//------------------------------------------------------------------------------
vtkSchlierenImageFilter::vtkSchlierenImageFilter() : Internal(new Internals) {
  this->SetNumberOfOutputPorts(2);
}

//------------------------------------------------------------------------------
vtkSchlierenImageFilter::~vtkSchlierenImageFilter() = default;

//------------------------------------------------------------------------------
void vtkSchlierenImageFilter::AddMassFractionArray(const char* name) {
  if (name) {
    this->MassFractionArrays.emplace_back(name);
    this->Modified();
  }
}

//------------------------------------------------------------------------------
void vtkSchlierenImageFilter::ClearMassFractionArrays() {
  if (!this->MassFractionArrays.empty()) {
    this->MassFractionArrays.clear();
    this->Modified();
  }
}

//------------------------------------------------------------------------------
int vtkSchlierenImageFilter::GetNumberOfMassFractionArrays() const {
  return static_cast<int>(this->MassFractionArrays.size());
}

//------------------------------------------------------------------------------
const char* vtkSchlierenImageFilter::GetMassFractionArray(int index) const {
  if (index < 0 || index >= this->GetNumberOfMassFractionArrays()) {
    return nullptr;
  }
  return this->MassFractionArrays[static_cast<std::size_t>(index)].c_str();
}

//------------------------------------------------------------------------------
int vtkSchlierenImageFilter::FillInputPortInformation(int port, vtkInformation* info) {
  if (port == 0) {
    // Any dataset reaches RequestData, which names the types it supports
    // (image, rectilinear, structured) and what to do with the others.
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
    return 1;
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkSchlierenImageFilter::RequestInformation(vtkInformation* vtkNotUsed(request),
                                                vtkInformationVector** inputVector,
                                                vtkInformationVector* outputVector) {
  // Images announce where the outputs will lie, by the core's layout. Other
  // grids' bounds are known only with their points: until then the whole
  // extent in index units stands in, and RequestData places the outputs.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  int extent[6] = {0, 0, 0, 0, 0, 0};
  double origin[3] = {0, 0, 0}, spacing[3] = {1, 1, 1};
  if (inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT())) {
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  }
  if (inInfo->Has(vtkDataObject::ORIGIN())) {
    inInfo->Get(vtkDataObject::ORIGIN(), origin);
  }
  if (inInfo->Has(vtkDataObject::SPACING())) {
    inInfo->Get(vtkDataObject::SPACING(), spacing);
  }
  double lo[3], hi[3], centre[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = origin[a] + extent[2 * a] * spacing[a];
    hi[a] = origin[a] + extent[2 * a + 1] * spacing[a];
    centre[a] = 0.5 * (lo[a] + hi[a]);
  }
  // Settings out of range announce nothing: RequestData refuses them.
  const schlieren::Scene& scene = this->Internal->Scene;
  if (!(std::isfinite(scene.lengthScale) && scene.lengthScale > 0)) {
    return 1;
  }
  const double ls = scene.lengthScale;
  const schlieren::ShadowgraphConfig config =
      schlieren::viewConfig(scene, {centre[0], centre[1], centre[2]});
  try {
    const schlieren::ImageLayout layout =
        schlieren::imageLayout(BoxFromCentre(lo, hi, centre, ls), config);
    const double layer = spacing[layout.axis];
    SetOutputInformation(outputVector->GetInformationObject(0),
                         ToDatasetUnits(layout, scene.imageResolution, layout.focusPlane, centre,
                                        ls, layer, scene.filmPlane),
                         FilmScalarType(scene));
    SetOutputInformation(outputVector->GetInformationObject(1),
                         ToDatasetUnits(layout, scene.imageResolution, layout.sourcePlane, centre,
                                        ls, layer, scene.filmPlane),
                         VTK_FLOAT);
  } catch (const std::exception&) {
    // A view axis, resolution or window out of range, or an input of no extent.
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkSchlierenImageFilter::RequestUpdateExtent(vtkInformation* vtkNotUsed(request),
                                                 vtkInformationVector** inputVector,
                                                 vtkInformationVector* outputVector) {
  // Over several ranks each asks for its piece and ghosts; else the whole
  // volume as one piece (SchlierenDistributed.h).
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  std::string reason;
  schlierenvtk::RequestPiece(inInfo,
                             schlierenvtk::PlanPieces(outputVector->GetInformationObject(0), inInfo,
                                                      this->Internal->Scene, reason));
  return 1;
}

//------------------------------------------------------------------------------
vtkTypeBool vtkSchlierenImageFilter::ProcessRequest(vtkInformation* request,
                                                    vtkInformationVector** inputVector,
                                                    vtkInformationVector* outputVector) {
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_DATA_NOT_GENERATED())) {
    // The map is wanted when asked for, when something reads it, and on a
    // plain Update() (no consumers at all), whose caller may read either.
    const bool wanted = (request->Has(vtkExecutive::FROM_OUTPUT_PORT()) &&
                         request->Get(vtkExecutive::FROM_OUTPUT_PORT()) == 1) ||
                        Consumers(outputVector, 1) > 0 || Consumers(outputVector, 0) == 0;
    if (!wanted) {
      outputVector->GetInformationObject(1)->Set(vtkDemandDrivenPipeline::DATA_NOT_GENERATED(), 1);
    }
    return 1;
  }
  return this->Superclass::ProcessRequest(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------
int vtkSchlierenImageFilter::RequestData(vtkInformation* vtkNotUsed(request),
                                         vtkInformationVector** inputVector,
                                         vtkInformationVector* outputVector) {
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0]);
  vtkInformation* filmInfo = outputVector->GetInformationObject(0);
  vtkImageData* film = vtkImageData::GetData(outputVector, 0);
  // Not generated (see ProcessRequest): left as it is, for the executive.
  vtkImageData* map =
      outputVector->GetInformationObject(1)->Get(vtkDemandDrivenPipeline::DATA_NOT_GENERATED())
          ? nullptr
          : vtkImageData::GetData(outputVector, 1);
  film->Initialize();
  if (map) {
    map->Initialize();
  }
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  std::string reason;
  const schlierenvtk::Pieces pieces =
      schlierenvtk::PlanPieces(filmInfo, inInfo, this->Internal->Scene, reason);
  if (pieces.Distributed()) {
    std::string problem;
    Arrays arrays;
    try {
      if (!vtkImageData::SafeDownCast(input)) {
        throw InvalidInput("No input image on this rank.");
      }
      if (!pieces.Owned[static_cast<std::size_t>(pieces.Rank)].empty()) {
        this->SelectArrays(input, arrays); // an empty piece has none
      }
    } catch (const std::exception& e) {
      problem = e.what();
    }
    // Other ranks' outputs stay empty; they stand for the whole image, so that
    // the pipeline does not run them again alone (the others would not come).
    for (int port = 0; port < 2; ++port) {
      vtkInformation* info = outputVector->GetInformationObject(port);
      vtkDataObject* out = port == 0 ? static_cast<vtkDataObject*>(film) : map;
      if (out && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT())) {
        out->GetInformation()->Set(vtkDataObject::ALL_PIECES_EXTENT(),
                                   info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
      }
    }
    return RenderPiecesReporting(
        this, this->Internal->Scene, inInfo, vtkImageData::SafeDownCast(input), arrays,
        arrays.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS, pieces, problem, film, map);
  }
  // Not distributed: every piece holds the whole input (see
  // RequestUpdateExtent) and piece 0 alone renders.
  if (filmInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) &&
      filmInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) > 0) {
    return 1;
  }
  if (!reason.empty()) {
    vtkWarningMacro("Rendering on rank 0 alone, with the whole volume on every rank: " << reason
                                                                                       << ".");
  }
  if (!input) {
    vtkErrorMacro("No input dataset.");
    return 0;
  }
  try {
    schlierenvtk::CheckGridType(input);
    Arrays arrays;
    this->SelectArrays(input, arrays);
    Render(this, this->Internal->Scene, input, arrays,
           arrays.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS, film, map);
    return 1;
  } catch (const std::bad_alloc&) {
    vtkErrorMacro("Out of memory while rendering: lower ImageResolution, BeamSubdivision, "
                  "Upsampling or the accuracy, or give the machine more memory.");
  } catch (const std::exception& e) {
    vtkErrorMacro(<< e.what());
  }
  film->Initialize();
  if (map) {
    map->Initialize();
  }
  return 0;
}

//------------------------------------------------------------------------------
void vtkSchlierenImageFilter::SelectArrays(vtkDataSet* input, Arrays& arrays) {
  int association = -1;
  std::string problem = this->GetDensitySource() == DENSITY_ARRAY
                            ? this->SelectDensity(input, arrays, association)
                            : this->SelectPressureAndTemperature(input, arrays, association);
  if (!problem.empty()) {
    throw InvalidInput(problem);
  }
  arrays.Association = association;
  const bool cells = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  vtkDataSetAttributes* attributes =
      cells ? static_cast<vtkDataSetAttributes*>(input->GetCellData())
            : static_cast<vtkDataSetAttributes*>(input->GetPointData());
  // Mass-fraction arrays, with the state's association.
  for (const std::string& name : this->MassFractionArrays) {
    vtkDataArray* y = attributes->GetArray(name.c_str());
    if (!y) {
      throw InvalidInput("Mass fraction array '" + name + "' not found in the input's " +
                         AssociationName(association) + " (the density's association).");
    }
    arrays.fractions.push_back(y);
  }
  // Where ParaView's resampling marks samples outside the data (on cells
  // after Point Data to Cell Data: valid where at least half is), and where a
  // vtkUniformGrid is blanked.
  arrays.validMask = attributes->GetArray("vtkValidPointMask");
  arrays.Blanking = BlankingMask(attributes, cells, arrays.validMask);
  if (arrays.Blanking) {
    arrays.validMask = arrays.Blanking;
  }
}

//------------------------------------------------------------------------------
std::string vtkSchlierenImageFilter::SelectDensity(vtkDataSet* input, Arrays& arrays,
                                                   int& association) {
  std::string problem;
  vtkDataArray* density = this->GetInputArrayToProcess(0, input, association);
  arrays.density = SelectedArray(
      this->GetInputArrayInformation(0), density, association, "Density",
      ", and the input has no active scalars: call SetInputArrayToProcess(0, ...) with a "
      "point or cell array name.",
      arrays.densityName, problem);
  return problem;
}

//------------------------------------------------------------------------------
std::string vtkSchlierenImageFilter::SelectPressureAndTemperature(vtkDataSet* input, Arrays& arrays,
                                                                  int& association) {
  std::string problem;
  int temperatureAssociation = -1;
  const char* how = " for the ideal-gas route: call SetInputArrayToProcess(1, ...) for "
                    "pressure and (2, ...) for temperature.";
  // (Each lookup sets its association before SelectedArray reads it.)
  vtkDataArray* pressure =
      ArraySelected(this, 1) ? this->GetInputArrayToProcess(1, input, association) : nullptr;
  arrays.pressure = SelectedArray(this->GetInputArrayInformation(1), pressure, association,
                                  "Pressure", how, arrays.pressureName, problem);
  if (!arrays.pressure) {
    return problem;
  }
  vtkDataArray* temperature = ArraySelected(this, 2)
                                  ? this->GetInputArrayToProcess(2, input, temperatureAssociation)
                                  : nullptr;
  arrays.temperature =
      SelectedArray(this->GetInputArrayInformation(2), temperature, temperatureAssociation,
                    "Temperature", how, arrays.temperatureName, problem);
  if (arrays.temperature && arrays.temperature == arrays.pressure) {
    // ParaView's lists both default to the first array: p / (R p) is uniform.
    return "Pressure and Temperature are the same array '" + arrays.pressureName +
           "': select the pressure (Pa) and the temperature (K) arrays.";
  }
  if (arrays.temperature && temperatureAssociation != association) {
    return "Pressure '" + arrays.pressureName + "' is " + AssociationName(association) +
           " but temperature '" + arrays.temperatureName + "' is " +
           AssociationName(temperatureAssociation) + ": both must be one or the other.";
  }
  return problem;
}

//------------------------------------------------------------------------------
void vtkSchlierenImageFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MassFractionArrays:";
  if (this->MassFractionArrays.empty()) {
    os << " (none)";
  }
  for (const std::string& name : this->MassFractionArrays) {
    os << " " << name;
  }
  os << "\n";
  std::ostringstream in;
  in << indent;
  schlieren::printScene(os, this->Internal->Scene, in.str());
}
