#include "vtkSchlierenImageFilter.h"

#include "vtkArrayDispatch.h"
#include "vtkCellData.h"
#include "vtkDataArrayRange.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrix3x3.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "schlieren/Accuracy.h"
#include "schlieren/Error.h"
#include "schlieren/GladstoneDale.h"
#include "schlieren/Imager.h"
#include "schlieren/SplineMedium.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <map>

vtkStandardNewMacro(vtkSchlierenImageFilter);

// The clamp ranges in the header restate the core's limits.
static_assert(0.2e-6 == schlieren::kGladstoneDaleMinWavelength, "Wavelength clamp range");
static_assert(2.0e-6 == schlieren::kGladstoneDaleMaxWavelength, "Wavelength clamp range");
// The enumerations follow the core's, so that a cast translates them.
static_assert(int(schlieren::Accuracy::Draft) == vtkSchlierenImageFilter::DRAFT &&
                  int(schlieren::Accuracy::Standard) == vtkSchlierenImageFilter::STANDARD &&
                  int(schlieren::Accuracy::Reference) == vtkSchlierenImageFilter::REFERENCE,
              "Accuracy presets");
static_assert(int(schlieren::CutoffShape::None) == vtkSchlierenImageFilter::NO_CUTOFF &&
                  int(schlieren::CutoffShape::KnifeEdge) == vtkSchlierenImageFilter::KNIFE_EDGE &&
                  int(schlieren::CutoffShape::CircularStop) ==
                      vtkSchlierenImageFilter::CIRCULAR_STOP &&
                  int(schlieren::CutoffShape::AnnularStop) == vtkSchlierenImageFilter::ANNULAR_STOP,
              "Cutoff shapes");

namespace {

// Where the two outputs lie, in dataset units. Mirrors the core's layout
// (ShadowgraphImage, imageAxes) so that RequestInformation can announce it
// before anything is rendered; RequestData then takes the core's own numbers.
struct OutputGeometry {
  int Extent[6];
  double Origin[3];
  double Spacing[3];
};

struct ViewGeometry {
  int Axis;               // world axis of the light
  double Sign;            // +1 or -1 along it
  std::array<int, 2> UV;  // world axes of image u and v
  double Lo[3], Hi[3];    // bounds of the input, dataset units
  double InputSpacing[3]; // dataset units
  int Width, Height;
};

ViewGeometry MakeViewGeometry(const int extent[6], const double origin[3], const double spacing[3],
                              int viewAxis, const int resolution[2]) {
  ViewGeometry g;
  g.Axis = viewAxis / 2;
  g.Sign = viewAxis % 2 ? -1.0 : 1.0;
  g.UV = schlieren::imageAxes(g.Axis);
  for (int a = 0; a < 3; ++a) {
    // World position of index i is origin + i * spacing, also for extents
    // that do not start at 0.
    g.Lo[a] = origin[a] + extent[2 * a] * spacing[a];
    g.Hi[a] = origin[a] + extent[2 * a + 1] * spacing[a];
    g.InputSpacing[a] = spacing[a];
  }
  g.Width = std::max(1, resolution[0]);
  g.Height = std::max(1, resolution[1]);
  return g;
}

// plane: the output's position along the view axis, dataset units.
OutputGeometry MakeOutputGeometry(const ViewGeometry& g, double plane) {
  OutputGeometry o;
  const int u = g.UV[0], v = g.UV[1];
  o.Extent[2 * g.Axis] = o.Extent[2 * g.Axis + 1] = 0;
  o.Extent[2 * u] = 0;
  o.Extent[2 * u + 1] = g.Width - 1;
  o.Extent[2 * v] = 0;
  o.Extent[2 * v + 1] = g.Height - 1;
  o.Spacing[u] = (g.Hi[u] - g.Lo[u]) / g.Width;
  o.Spacing[v] = (g.Hi[v] - g.Lo[v]) / g.Height;
  o.Spacing[g.Axis] = g.InputSpacing[g.Axis];
  o.Origin[u] = g.Lo[u] + 0.5 * o.Spacing[u];
  o.Origin[v] = g.Lo[v] + 0.5 * o.Spacing[v];
  o.Origin[g.Axis] = plane;
  return o;
}

double FilmPlane(const ViewGeometry& g, double screenDistance, double lengthScale) {
  return 0.5 * (g.Lo[g.Axis] + g.Hi[g.Axis]) + g.Sign * screenDistance / lengthScale;
}

double SourcePlane(const ViewGeometry& g) {
  return g.Sign > 0 ? g.Lo[g.Axis] : g.Hi[g.Axis];
}

void SetOutputInformation(vtkInformation* info, const OutputGeometry& o) {
  info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), o.Extent, 6);
  info->Set(vtkDataObject::ORIGIN(), o.Origin, 3);
  info->Set(vtkDataObject::SPACING(), o.Spacing, 3);
  // Irradiance on the film, OpticalPathDifference on the source-plane map.
  vtkDataObject::SetPointDataActiveScalarInfo(info, VTK_FLOAT, 1);
}

struct CopyToDouble {
  template <class ArrayT> void operator()(ArrayT* array, double* out) const {
    const auto values = vtk::DataArrayValueRange<1>(array);
    std::copy(values.cbegin(), values.cend(), out);
  }
};

// A single-component array as contiguous doubles: the array's own memory when
// it already is one, a converted copy otherwise.
const double* AsDoubles(vtkDataArray* array, std::vector<double>& storage) {
  if (auto* d = vtkDoubleArray::SafeDownCast(array)) {
    return d->GetPointer(0);
  }
  storage.resize(static_cast<std::size_t>(array->GetNumberOfTuples()));
  if (!vtkArrayDispatch::Dispatch::Execute(array, CopyToDouble{}, storage.data())) {
    CopyToDouble{}(array, storage.data());
  }
  return storage.data();
}

// The core treats everything outside the grid as one uniform index; the
// boundary faces' mean is the closest estimate the data itself offers.
double BoundaryMean(const std::vector<double>& n, const std::array<int, 3>& dims) {
  double sum = 0.0;
  std::size_t count = 0;
  for (int k = 0; k < dims[2]; ++k) {
    const bool kFace = k == 0 || k == dims[2] - 1;
    for (int j = 0; j < dims[1]; ++j) {
      const bool jFace = kFace || j == 0 || j == dims[1] - 1;
      const std::size_t row =
          (static_cast<std::size_t>(k) * dims[1] + static_cast<std::size_t>(j)) * dims[0];
      const int interiorStep = std::max(1, dims[0] - 1);
      for (int i = 0; i < dims[0]; i += (jFace || i == dims[0] - 1) ? 1 : interiorStep) {
        sum += n[row + static_cast<std::size_t>(i)];
        ++count;
      }
    }
  }
  return count ? sum / static_cast<double>(count) : 1.0;
}

// Forwards the core's progress to the filter; cancels when the user aborts.
class ProgressAdapter final : public schlieren::ProgressObserver {
public:
  ProgressAdapter(vtkAlgorithm* algorithm, double begin, double end)
      : Algorithm(algorithm), Begin(begin), End(end) {}
  bool report(double fraction) override {
    this->Algorithm->UpdateProgress(this->Begin + fraction * (this->End - this->Begin));
    return !this->Algorithm->GetAbortExecute();
  }

private:
  vtkAlgorithm* Algorithm;
  double Begin, End;
};

const char* AssociationName(int association) {
  return association == vtkDataObject::FIELD_ASSOCIATION_CELLS ? "cell data" : "point data";
}

constexpr double kPi = 3.14159265358979323846;

const char* const kAccuracyNames[] = {"Draft", "Standard", "Reference", "Custom"};
const char* const kCutoffNames[] = {"None", "Knife Edge", "Circular Stop", "Annular Stop"};

const char* NameOf(const char* const* names, int count, int value) {
  return value >= 0 && value < count ? names[value] : "unknown";
}

} // namespace

//------------------------------------------------------------------------------
vtkSchlierenImageFilter::vtkSchlierenImageFilter() {
  // Defaults come from the core's configuration structs.
  const schlieren::ShadowgraphConfig config;
  this->GladstoneDaleCoefficient = 0.0;
  this->Wavelength = 532e-9;
  this->Mode = SHADOWGRAPH;
  this->ViewAxis = PLUS_Z;
  this->ImageResolution[0] = config.width;
  this->ImageResolution[1] = config.height;
  this->ScreenDistance = config.screenDistance;
  this->LengthScale = 1.0;
  this->BeamSubdivision = config.beamSubdivision;
  this->StepSize = 0.5;
  this->Integrator = TAYLOR_RK4;
  this->BFEC = config.trace.bfec;
  this->Sampling = config.sampling == schlieren::Sampling::Box ? BOX : IMPULSE;
  this->Gradient = SPLINE_DERIVATIVE;
  this->Accuracy = STANDARD;
  const schlieren::SchlierenSetup bench;
  this->FocalLength = bench.lens.focalLength;
  this->CutoffShape = static_cast<int>(bench.cutoff.shape);
  this->KnifeEdgeAngle = bench.cutoff.angle * 180.0 / kPi;
  this->Cutoff = bench.cutoff.blockedFraction;
  // The core has no default stop (0 is invalid): twice and 1.5 times the
  // default source image. A 2 mm circular stop then passes a 1 mm circle's
  // light from deflections of (2 - 1) / 2 mm / f2 = 5e-4 rad on.
  this->StopDiameter = 2.0 * bench.source.size;
  this->StopInnerDiameter = 1.5 * bench.source.size;
  this->SourceShape = bench.source.shape == schlieren::SourceShape::Slit ? SLIT : CIRCLE;
  this->SourceSize = bench.source.size;
  this->SourceModel = bench.source.model == schlieren::SourceModel::Analytic ? ANALYTIC : SAMPLED;
  this->SourceSamples = bench.source.samples;
  this->LensModel = bench.lens.model == schlieren::LensModel::Ideal ? IDEAL_LENS : THICK_LENS;
  this->LensDistance = bench.lens.distance;
  this->LensRadius1 = bench.lens.radius1;
  this->LensRadius2 = bench.lens.radius2;
  this->LensThickness = bench.lens.thickness;
  this->GlassIndex = bench.lens.glassIndex;
  this->LensAperture = bench.lens.aperture;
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
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
    return 1;
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkSchlierenImageFilter::RequestInformation(vtkInformation* vtkNotUsed(request),
                                                vtkInformationVector** inputVector,
                                                vtkInformationVector* outputVector) {
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  int extent[6];
  double origin[3] = {0, 0, 0}, spacing[3] = {1, 1, 1};
  inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  if (inInfo->Has(vtkDataObject::ORIGIN())) {
    inInfo->Get(vtkDataObject::ORIGIN(), origin);
  }
  if (inInfo->Has(vtkDataObject::SPACING())) {
    inInfo->Get(vtkDataObject::SPACING(), spacing);
  }
  const ViewGeometry g =
      MakeViewGeometry(extent, origin, spacing, this->ViewAxis, this->ImageResolution);
  SetOutputInformation(
      outputVector->GetInformationObject(0),
      MakeOutputGeometry(g, FilmPlane(g, this->ScreenDistance, this->LengthScale)));
  SetOutputInformation(outputVector->GetInformationObject(1),
                       MakeOutputGeometry(g, SourcePlane(g)));
  return 1;
}

//------------------------------------------------------------------------------
int vtkSchlierenImageFilter::RequestUpdateExtent(vtkInformation* vtkNotUsed(request),
                                                 vtkInformationVector** inputVector,
                                                 vtkInformationVector* vtkNotUsed(outputVector)) {
  // Every ray may cross the whole volume: ask for all of it, as one piece
  // (piece-based readers would otherwise split it between ranks).
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  int whole[6];
  inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), whole, 6);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  return 1;
}

//------------------------------------------------------------------------------
int vtkSchlierenImageFilter::RequestData(vtkInformation* vtkNotUsed(request),
                                         vtkInformationVector** inputVector,
                                         vtkInformationVector* outputVector) {
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkInformation* filmInfo = outputVector->GetInformationObject(0);
  vtkImageData* film = vtkImageData::GetData(outputVector, 0);
  vtkImageData* map = vtkImageData::GetData(outputVector, 1);
  film->Initialize();
  map->Initialize();

  // Rendering is not distributed yet: every piece holds the whole input (see
  // RequestUpdateExtent) and piece 0 alone renders.
  if (filmInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) &&
      filmInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) > 0) {
    return 1;
  }
  if (!input) {
    vtkErrorMacro("No input image.");
    return 0;
  }

  // Density array: by name, or (vtkImageAlgorithm's default) the active point scalars.
  vtkInformation* arrayInfo = this->GetInputArrayInformation(0);
  const bool byName = arrayInfo && arrayInfo->Has(vtkDataObject::FIELD_NAME());
  int association = -1;
  vtkDataArray* density = this->GetInputArrayToProcess(0, input, association);
  std::string densityName = "(active scalars)";
  if (byName) {
    densityName = arrayInfo->Get(vtkDataObject::FIELD_NAME());
  } else if (density && density->GetName()) {
    densityName = density->GetName();
  }
  if (!density) {
    if (byName) {
      vtkErrorMacro("Density array '" << densityName
                                      << "' not found in the input's point or cell data, or "
                                         "not numeric.");
    } else {
      vtkErrorMacro("No density array selected, and the input has no active scalars: call "
                    "SetInputArrayToProcess(0, ...) with a point or cell array name.");
    }
    return 0;
  }
  if (association != vtkDataObject::FIELD_ASSOCIATION_POINTS &&
      association != vtkDataObject::FIELD_ASSOCIATION_CELLS) {
    vtkErrorMacro("Density array '" << densityName << "' must be point or cell data.");
    return 0;
  }
  if (density->GetNumberOfComponents() != 1) {
    vtkErrorMacro("Density array '" << densityName << "' has " << density->GetNumberOfComponents()
                                    << " components; expected 1 (kg/m^3).");
    return 0;
  }
  vtkDataSetAttributes* attributes =
      association == vtkDataObject::FIELD_ASSOCIATION_CELLS
          ? static_cast<vtkDataSetAttributes*>(input->GetCellData())
          : static_cast<vtkDataSetAttributes*>(input->GetPointData());

  if (vtkMatrix3x3* direction = input->GetDirectionMatrix()) {
    if (!direction->IsIdentity()) {
      vtkErrorMacro("The input image has a non-identity direction matrix; only axis-aligned "
                    "images are supported.");
      return 0;
    }
  }

  // Mass-fraction arrays, with the density's association.
  std::vector<vtkDataArray*> fractions;
  for (const std::string& name : this->MassFractionArrays) {
    vtkDataArray* y = attributes->GetArray(name.c_str());
    if (!y) {
      vtkErrorMacro("Mass fraction array '" << name << "' not found in the input's "
                                            << AssociationName(association)
                                            << " (the density's association).");
      return 0;
    }
    if (y->GetNumberOfComponents() != 1) {
      vtkErrorMacro("Mass fraction array '" << name << "' has " << y->GetNumberOfComponents()
                                            << " components; expected 1.");
      return 0;
    }
    fractions.push_back(y);
  }

  try {
    this->Render(input, density, densityName, association, fractions, film, map);
    return 1;
  } catch (const std::exception& e) {
    vtkErrorMacro(<< e.what());
  }
  film->Initialize();
  map->Initialize();
  return 0;
}

//------------------------------------------------------------------------------
void vtkSchlierenImageFilter::Render(vtkImageData* input, vtkDataArray* density,
                                     const std::string& densityName, int association,
                                     const std::vector<vtkDataArray*>& fractions,
                                     vtkImageData* film, vtkImageData* map) {
  const double ls = this->LengthScale;
  int extent[6];
  double origin[3], spacing[3];
  input->GetExtent(extent);
  input->GetOrigin(origin);
  input->GetSpacing(spacing);
  const ViewGeometry g =
      MakeViewGeometry(extent, origin, spacing, this->ViewAxis, this->ImageResolution);

  schlieren::ShadowgraphConfig config;
  config.axis = g.Axis;
  config.negativeDirection = g.Sign < 0;
  config.width = this->ImageResolution[0];
  config.height = this->ImageResolution[1];
  config.screenDistance = this->ScreenDistance;
  config.sampling =
      this->Sampling == IMPULSE ? schlieren::Sampling::Impulse : schlieren::Sampling::Box;
  config.sourceMap = true;
  config.window = {g.Lo[g.UV[0]] * ls, g.Lo[g.UV[1]] * ls, g.Hi[g.UV[0]] * ls, g.Hi[g.UV[1]] * ls};

  const bool schlierenMode = this->Mode == SCHLIEREN;
  schlieren::SchlierenSetup bench;
  if (schlierenMode) {
    bench.lens.model =
        this->LensModel == THICK_LENS ? schlieren::LensModel::Thick : schlieren::LensModel::Ideal;
    bench.lens.focalLength = this->FocalLength;
    bench.lens.distance = this->LensDistance;
    bench.lens.aperture = this->LensAperture;
    bench.lens.radius1 = this->LensRadius1;
    bench.lens.radius2 = this->LensRadius2;
    bench.lens.thickness = this->LensThickness;
    bench.lens.glassIndex = this->GlassIndex;
    bench.cutoff.shape = static_cast<schlieren::CutoffShape>(this->CutoffShape);
    bench.cutoff.angle = this->KnifeEdgeAngle * kPi / 180.0;
    bench.cutoff.blockedFraction = this->Cutoff;
    bench.cutoff.outerDiameter = this->StopDiameter;
    bench.cutoff.innerDiameter = this->StopInnerDiameter;
    bench.source.shape =
        this->SourceShape == CIRCLE ? schlieren::SourceShape::Circle : schlieren::SourceShape::Slit;
    bench.source.size = this->SourceSize;
    bench.source.model = this->SourceModel == SAMPLED ? schlieren::SourceModel::Sampled
                                                      : schlieren::SourceModel::Analytic;
  }

  const double cellSize = std::min({spacing[0], spacing[1], spacing[2]}) * ls;
  if (this->Accuracy == CUSTOM) {
    config.beamSubdivision = this->BeamSubdivision;
    config.trace.system = this->Integrator == EULER_RK4 ? schlieren::RaySystem::OpticalVector
                                                        : schlieren::RaySystem::UnitDirection;
    config.trace.scheme = schlieren::StepScheme::RK4;
    config.trace.bfec = this->BFEC;
    config.trace.stepSize = this->StepSize * cellSize;
    config.trace.tolerance = 0.0;
    bench.source.samples = this->SourceSamples;
  } else {
    schlieren::applyAccuracy(static_cast<schlieren::Accuracy>(this->Accuracy), cellSize, config,
                             &bench);
  }
  // Before anything large is allocated: sizes, memory and the bench.
  config.validate();
  if (schlierenMode) {
    bench.validate();
  }

  // Samples: grid points for point data; cell centres for cell data, with the
  // grid's origin at the first point and one sample per cell.
  schlieren::UniformGrid grid;
  const bool cells = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  grid.centering = cells ? schlieren::Centering::Cell : schlieren::Centering::Point;
  grid.origin = {g.Lo[0] * ls, g.Lo[1] * ls, g.Lo[2] * ls};
  grid.spacing = {spacing[0] * ls, spacing[1] * ls, spacing[2] * ls};
  for (int a = 0; a < 3; ++a) {
    const int points = extent[2 * a + 1] - extent[2 * a] + 1;
    grid.dims[static_cast<std::size_t>(a)] = cells ? std::max(points - 1, 1) : points;
  }
  grid.validate();
  const std::size_t count = grid.sampleCount();
  if (static_cast<std::size_t>(density->GetNumberOfTuples()) != count) {
    throw schlieren::InvalidInput("density array '" + densityName + "' has " +
                                  std::to_string(density->GetNumberOfTuples()) +
                                  " values; the grid has " + std::to_string(count));
  }

  // Refractive index by Gladstone-Dale.
  std::vector<std::string> species, fractionNames;
  for (vtkDataArray* y : fractions) {
    try {
      species.push_back(schlieren::canonicalSpeciesName(y->GetName()));
    } catch (const schlieren::InvalidInput& e) {
      throw schlieren::InvalidInput(std::string("Mass fraction array '") + y->GetName() +
                                    "': " + e.what());
    }
    fractionNames.emplace_back(y->GetName());
  }
  std::map<std::string, double> overrides;
  if (species.empty() && this->GladstoneDaleCoefficient > 0) {
    overrides["air"] = this->GladstoneDaleCoefficient;
  }
  const schlieren::GladstoneDaleMixture mixture(species, this->Wavelength, overrides);
  std::vector<double> densityCopy;
  std::vector<std::vector<double>> fractionCopies(fractions.size());
  std::vector<const double*> fractionData;
  for (std::size_t k = 0; k < fractions.size(); ++k) {
    fractionData.push_back(AsDoubles(fractions[k], fractionCopies[k]));
  }
  std::vector<double> n(count);
  mixture.refractiveIndex(AsDoubles(density, densityCopy), fractionData, count, n.data(),
                          densityName, fractionNames);
  densityCopy = {};
  fractionCopies = {};
  this->UpdateProgress(0.05);

  const schlieren::SplineMedium<float> medium(grid, n.data(), n.size(), BoundaryMean(n, grid.dims),
                                              this->Gradient == GRID_GRADIENT
                                                  ? schlieren::GradientMethod::GridGradient
                                                  : schlieren::GradientMethod::SplineDerivative);
  n = {};
  this->UpdateProgress(0.1);
  if (this->GetAbortExecute()) {
    return;
  }

  ProgressAdapter progress(this, 0.1, 1.0);
  const schlieren::ShadowgraphImage image =
      schlierenMode ? schlieren::renderSchlieren(medium, config, bench, &progress)
                    : schlieren::renderShadowgraph(medium, config, &progress);
  if (image.cancelled) {
    return;
  }

  // Back to dataset units; the core's layout is the reference.
  OutputGeometry filmGeometry = MakeOutputGeometry(g, image.planeCoordinate / ls);
  OutputGeometry mapGeometry = MakeOutputGeometry(g, SourcePlane(g));
  for (int c = 0; c < 2; ++c) {
    const int a = image.axes[static_cast<std::size_t>(c)];
    filmGeometry.Origin[a] = mapGeometry.Origin[a] = image.origin[static_cast<std::size_t>(c)] / ls;
    filmGeometry.Spacing[a] = mapGeometry.Spacing[a] =
        image.spacing[static_cast<std::size_t>(c)] / ls;
  }
  auto place = [](vtkImageData* data, OutputGeometry& geometry) {
    data->SetExtent(geometry.Extent);
    data->SetOrigin(geometry.Origin);
    data->SetSpacing(geometry.Spacing);
  };
  place(film, filmGeometry);
  place(map, mapGeometry);

  // The core stores u fastest; VTK stores x fastest. Strides map one to the other.
  const vtkIdType w = image.width, h = image.height;
  vtkIdType stride[3];
  {
    int dims[3];
    film->GetDimensions(dims);
    stride[0] = 1;
    stride[1] = dims[0];
    stride[2] = static_cast<vtkIdType>(dims[0]) * dims[1];
  }
  const vtkIdType su = stride[image.axes[0]], sv = stride[image.axes[1]];

  vtkNew<vtkFloatArray> irradiance;
  irradiance->SetName("Irradiance");
  irradiance->SetNumberOfTuples(w * h);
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
      irradiance->SetValue(id, static_cast<float>(image.irradiance[k]));
      deflection->SetTypedComponent(id, 0,
                                    haveMap ? static_cast<float>(image.deflection[2 * k]) : nan);
      deflection->SetTypedComponent(
          id, 1, haveMap ? static_cast<float>(image.deflection[2 * k + 1]) : nan);
      opd->SetValue(id, haveMap ? static_cast<float>(image.opticalPathDifference[k]) : nan);
    }
  }
  film->GetPointData()->SetScalars(irradiance);
  map->GetPointData()->AddArray(deflection);
  map->GetPointData()->SetScalars(opd);
}

//------------------------------------------------------------------------------
void vtkSchlierenImageFilter::PrintSelf(ostream& os, vtkIndent indent) {
  static const char* const viewAxes[] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MassFractionArrays:";
  if (this->MassFractionArrays.empty()) {
    os << " (none)";
  }
  for (const std::string& name : this->MassFractionArrays) {
    os << " " << name;
  }
  os << "\n";
  os << indent << "GladstoneDaleCoefficient: " << this->GladstoneDaleCoefficient
     << (this->GladstoneDaleCoefficient > 0 ? " m^3/kg\n" : " (air at the wavelength)\n");
  os << indent << "Wavelength: " << this->Wavelength << " m\n";
  os << indent << "Mode: "
     << (this->Mode == SCHLIEREN     ? "Schlieren"
         : this->Mode == SHADOWGRAPH ? "Shadowgraph"
                                     : "unknown")
     << "\n";
  os << indent << "ViewAxis: "
     << (this->ViewAxis >= PLUS_X && this->ViewAxis <= MINUS_Z ? viewAxes[this->ViewAxis] : "?")
     << "\n";
  os << indent << "ImageResolution: " << this->ImageResolution[0] << " " << this->ImageResolution[1]
     << "\n";
  os << indent << "ScreenDistance: " << this->ScreenDistance << " m\n";
  os << indent << "LengthScale: " << this->LengthScale << " m per dataset unit\n";
  os << indent << "BeamSubdivision: " << this->BeamSubdivision << "\n";
  os << indent << "StepSize: " << this->StepSize << " cells\n";
  os << indent << "Integrator: " << (this->Integrator == EULER_RK4 ? "Euler RK4" : "Taylor RK4")
     << "\n";
  os << indent << "BFEC: " << (this->BFEC ? "On" : "Off") << "\n";
  os << indent << "Sampling: " << (this->Sampling == IMPULSE ? "Impulse" : "Box") << "\n";
  os << indent
     << "Gradient: " << (this->Gradient == GRID_GRADIENT ? "Grid Gradient" : "Spline Derivative")
     << "\n";
  os << indent << "Accuracy: " << NameOf(kAccuracyNames, 4, this->Accuracy);
  if (this->Accuracy >= DRAFT && this->Accuracy <= REFERENCE) {
    // The preset's numbers as the core sets them (a cell of 1: steps in cells).
    schlieren::ShadowgraphConfig preset;
    schlieren::SchlierenSetup bench;
    schlieren::applyAccuracy(static_cast<schlieren::Accuracy>(this->Accuracy), 1.0, preset, &bench);
    os << " (tolerance " << preset.trace.tolerance << " rad, first and largest step "
       << preset.trace.stepSize << " cells, beam subdivision " << preset.beamSubdivision << ", "
       << bench.source.samples << " source samples)";
  }
  os << "\n";
  os << indent << "FocalLength: " << this->FocalLength << " m\n";
  os << indent << "CutoffShape: " << NameOf(kCutoffNames, 4, this->CutoffShape) << "\n";
  os << indent << "KnifeEdgeAngle: " << this->KnifeEdgeAngle << " deg\n";
  os << indent << "Cutoff: " << this->Cutoff << "\n";
  os << indent << "StopDiameter: " << this->StopDiameter << " m\n";
  os << indent << "StopInnerDiameter: " << this->StopInnerDiameter << " m\n";
  os << indent << "SourceShape: " << (this->SourceShape == CIRCLE ? "Circle" : "Slit") << "\n";
  os << indent << "SourceSize: " << this->SourceSize << " m\n";
  os << indent << "SourceModel: " << (this->SourceModel == SAMPLED ? "Sampled" : "Analytic")
     << "\n";
  os << indent << "SourceSamples: " << this->SourceSamples << "\n";
  os << indent << "LensModel: " << (this->LensModel == THICK_LENS ? "Thick" : "Ideal") << "\n";
  os << indent << "LensDistance: " << this->LensDistance << " m\n";
  os << indent << "LensRadius1: " << this->LensRadius1 << " m\n";
  os << indent << "LensRadius2: " << this->LensRadius2 << " m\n";
  os << indent << "LensThickness: " << this->LensThickness << " m\n";
  os << indent << "GlassIndex: " << this->GlassIndex << "\n";
  os << indent << "LensAperture: " << this->LensAperture << " m\n";
}
