#include "vtkSchlierenImageFilter.h"

#include "SchlierenArrayNames.h"
#include "SchlierenCurvilinearPieces.h"
#include "SchlierenDistributed.h"
#include "SchlierenFilmSize.h"
#include "SchlierenInputGrid.h"
#include "SchlierenLevelInput.h"
#include "SchlierenLevelsOnRanks.h"
#include "SchlierenOutputs.h"
#include "SchlierenRender.h"
#include "SchlierenRenderPieces.h"
#include "SchlierenScatteredInput.h"
#include "SchlierenStretchedPieces.h"
#include "SchlierenWholeGrid.h"

#include "vtkCellData.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataSet.h"
#include "vtkDataSetAttributes.h"
#include "vtkDemandDrivenPipeline.h"
#include "vtkErrorCode.h"
#include "vtkExecutive.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationExecutivePortVectorKey.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkOverlappingAMR.h"
#include "vtkPointData.h"
#include "vtkRectilinearGrid.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"

#include "schlieren/render/Render.h"
#include "schlieren/scene/Scene.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <exception>
#include <sstream>
#include <string>
#include <type_traits>

vtkStandardNewMacro(vtkSchlierenImageFilter);

struct vtkSchlierenImageFilter::Internals {
  schlieren::Scene Scene;
  // An automatic ImageResolution's pixels on inputs that are no image.
  schlierenvtk::FilmSizer Sizer;
};

// The arrays RequestData found, with their association.
struct vtkSchlierenImageFilter::Arrays : schlierenvtk::IndexArrays {
  int Association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  // Blanked samples of a vtkUniformGrid, merged with vtkValidPointMask.
  vtkSmartPointer<vtkUnsignedCharArray> Blanking;
};

// The enumerations follow the core's, so that a cast translates them.
using Filter = vtkSchlierenImageFilter;
static_assert(int(schlieren::Accuracy::Draft) == Filter::DRAFT);
static_assert(int(schlieren::Accuracy::Reference) == Filter::REFERENCE);
static_assert(int(schlieren::Accuracy::Custom) == Filter::CUSTOM);
static_assert(int(schlieren::CutoffShape::None) == Filter::NO_CUTOFF);
static_assert(int(schlieren::CutoffShape::AnnularStop) == Filter::ANNULAR_STOP);
static_assert(int(schlieren::CutoffShape::GradedFilter) == Filter::GRADED_FILTER);
static_assert(int(schlieren::CutoffShape::ColourWheel) == Filter::COLOUR_WHEEL);
static_assert(int(schlieren::ImagingMode::Schlieren) == Filter::SCHLIEREN);
static_assert(int(schlieren::ImagingMode::Interferometry) == Filter::INTERFEROMETRY);
static_assert(int(schlieren::SensorType::Camera) == Filter::CAMERA);
static_assert(int(schlieren::FilmPlane::XY) == Filter::XY_PLANE);
static_assert(int(schlieren::DensitySource::IdealGas) == Filter::IDEAL_GAS);
static_assert(int(schlieren::Sampling::Impulse) == Filter::IMPULSE);
static_assert(int(schlieren::GradientMethod::Spectral) == Filter::SPECTRAL);
static_assert(int(schlieren::RaySystem::OpticalVector) == Filter::EULER_RK4);
static_assert(int(schlieren::SourceShape::Circle) == Filter::CIRCLE);
static_assert(int(schlieren::SourceModel::Sampled) == Filter::SAMPLED);
static_assert(int(schlieren::SourceDirections::Perturbed) == Filter::PERTURBED);
static_assert(int(schlieren::LensModel::Thick) == Filter::THICK_LENS);
static_assert(int(schlieren::SolidBodies::AllGaps) == Filter::SOLID_ALL_GAPS);
static_assert(int(schlieren::SolidBodies::None) == Filter::SOLID_NONE);
static_assert(int(schlieren::ImagingMode::BackgroundOrientedSchlieren) ==
              Filter::BACKGROUND_ORIENTED_SCHLIEREN);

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
SCHLIEREN_PROPERTY(ReconstructionSpacing, double, medium.reconstruction.spacing)
SCHLIEREN_PROPERTY(SolidBodies, int, medium.reconstruction.solidBodies)
SCHLIEREN_PROPERTY(ReconstructionLevels, int, medium.reconstruction.levels)
SCHLIEREN_PROPERTY(ReconstructionDegree, int, medium.reconstruction.degree)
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
SCHLIEREN_PROPERTY(StepTolerance, double, custom.stepTolerance)
SCHLIEREN_PROPERTY(LongestStep, double, custom.longestStep)
SCHLIEREN_PROPERTY(StepBudget, double, stepBudget)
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
SCHLIEREN_PROPERTY(SourceDirections, int, bench.source.directions)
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

// The vector properties: the array forms store and read the scene's field,
// Set(a, b[, c, d]) passes its components to Set(const T[n]).
#define SCHLIEREN_VECTOR(Name, Type, field)                                                        \
  void vtkSchlierenImageFilter::Set##Name(const Type value[]) {                                    \
    std::decay_t<decltype(this->Internal->Scene.field)> given;                                     \
    std::copy(value, value + given.size(), given.begin());                                         \
    Store(this, this->Internal->Scene.field, given);                                               \
  }                                                                                                \
  const Type* vtkSchlierenImageFilter::Get##Name() const {                                         \
    return this->Internal->Scene.field.data();                                                     \
  }                                                                                                \
  void vtkSchlierenImageFilter::Get##Name(Type value[]) const {                                    \
    std::copy(this->Internal->Scene.field.begin(), this->Internal->Scene.field.end(), value);      \
  }

SCHLIEREN_VECTOR(ImageResolution, int, imageResolution)
SCHLIEREN_VECTOR(ImageWindow, double, imageWindow)
SCHLIEREN_VECTOR(ReferenceTilt, double, referenceTilt)
#undef SCHLIEREN_VECTOR

void vtkSchlierenImageFilter::SetImageResolution(int width, int height) {
  const int resolution[] = {width, height};
  this->SetImageResolution(resolution);
}

void vtkSchlierenImageFilter::SetImageWindow(double u0, double v0, double u1, double v1) {
  const double window[] = {u0, v0, u1, v1};
  this->SetImageWindow(window);
}

void vtkSchlierenImageFilter::SetReferenceTilt(double tu, double tv) {
  const double tilt[] = {tu, tv};
  this->SetReferenceTilt(tilt);
}

namespace {

using schlieren::InvalidInput;
using schlierenvtk::BoxFromCentre;
using schlierenvtk::FilmScalarType;
using schlierenvtk::SetOutputInformation;
using schlierenvtk::ToDatasetUnits;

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

// Whether the selection at `index` asks for the array by name: unset, named
// "" or Automatic (the XML's default), or by attribute (vtkImageAlgorithm's
// default: the active scalars) where the input has no such attribute.
bool ByNameWanted(vtkAlgorithm* algorithm, int index, vtkDataArray* selected) {
  if (!ArraySelected(algorithm, index)) {
    return true;
  }
  vtkInformation* info = algorithm->GetInputArrayInformation(index);
  return info->Has(vtkDataObject::FIELD_NAME())
             ? schlierenvtk::IsAutomatic(info->Get(vtkDataObject::FIELD_NAME()))
             : !selected;
}

// The array named like `quantity` (in `association`'s data when that is set),
// or a problem that lists the input's arrays: never another quantity.
vtkDataArray* ByName(vtkDataSet* input, schlierenvtk::Quantity quantity, const char* what,
                     const char* remedy, int& association, std::string& name,
                     std::string& problem) {
  vtkDataArray* array = schlierenvtk::FindByName(input, quantity, association);
  if (array) {
    name = array->GetName();
    return array;
  }
  problem = std::string("No ") + what + " array selected, and none of the input's arrays (" +
            schlierenvtk::ListArrays(input) + ") is named like a " + what + " (" +
            schlierenvtk::CandidateNames(quantity) + "): " + remedy;
  return nullptr;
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

// How many algorithms read output `port`.
int Consumers(vtkInformationVector* outputVector, int port) {
  return vtkExecutive::CONSUMERS()->Length(outputVector->GetInformationObject(port));
}

// What to lower when a render runs out of memory, on one rank or several.
constexpr const char* kOutOfMemory =
    "lower ImageResolution, BeamSubdivision, Upsampling or the accuracy, or give the machine "
    "more memory.";
constexpr const char* kOutOfMemoryOnRanks =
    "lower ImageResolution, BeamSubdivision or the accuracy, or run on more ranks.";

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
    // Any data object reaches RequestData: structured grids are traced as
    // they are, other datasets and composites reconstructed as one scene
    // (SchlierenScatteredInput.h), and the rest refused there by name (an
    // input type the pipeline refused would leave no message at all).
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject");
    return 1;
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkSchlierenImageFilter::RequestInformation(vtkInformation* vtkNotUsed(request),
                                                vtkInformationVector** inputVector,
                                                vtkInformationVector* outputVector) {
  // Images announce where the outputs will lie, by the core's layout. Other
  // grids' bounds are known only with their points: those of the input as
  // last read stand in (or of the last render, or the whole extent in index
  // units), and RequestData places the outputs, keeping the announced pixels.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  // Unstructured and composite inputs announce no extent: a unit box stands
  // in, so that the film's extent (and the views that read it) is its own.
  int extent[6] = {0, 1, 0, 1, 0, 1};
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
  }
  vtkDataObject* input = inInfo->Get(vtkDataObject::DATA_OBJECT());
  if (!vtkImageData::SafeDownCast(input)) {
    this->Internal->Sizer.BoundsToAnnounce(input, lo, hi);
  }
  for (int a = 0; a < 3; ++a) {
    centre[a] = 0.5 * (lo[a] + hi[a]);
  }
  // Settings out of range announce nothing: RequestData refuses them.
  const schlieren::Scene& scene = this->Internal->Scene;
  // An earlier announcement must not size the next render (SchlierenFilmSize.h).
  const auto announceNothing = [outputVector] {
    for (int port = 0; port < 2; ++port) {
      outputVector->GetInformationObject(port)->Remove(
          vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT());
    }
  };
  if (!(std::isfinite(scene.lengthScale) && scene.lengthScale > 0)) {
    announceNothing();
    return 1;
  }
  const double ls = scene.lengthScale;
  try {
    const schlieren::Box box = BoxFromCentre(lo, hi, centre, ls);
    const schlieren::ShadowgraphConfig config =
        schlieren::viewConfig(scene, {centre[0], centre[1], centre[2]}, box);
    const schlieren::ImageLayout layout = schlieren::imageLayout(box, config);
    const double layer = spacing[layout.axis];
    SetOutputInformation(
        outputVector->GetInformationObject(0),
        ToDatasetUnits(layout, layout.focusPlane, centre, ls, layer, scene.filmPlane),
        FilmScalarType(scene));
    SetOutputInformation(
        outputVector->GetInformationObject(1),
        ToDatasetUnits(layout, layout.sourcePlane, centre, ls, layer, scene.filmPlane), VTK_FLOAT);
  } catch (const std::exception&) {
    // A view axis, resolution or window out of range, or an input of no extent.
    announceNothing();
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
  // Unstructured or composite input: each rank its own piece of the cells,
  // gathered in RequestData.
  if (schlierenvtk::SplitsScattered(outputVector->GetInformationObject(0), inInfo)) {
    schlierenvtk::RequestScatteredPiece(outputVector->GetInformationObject(0), inInfo);
    return 1;
  }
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
  vtkDataObject* inputObject = vtkDataObject::GetData(inputVector[0]);
  // A composite of one grid is traced as that grid; other inputs that are
  // no such grid are reconstructed (SchlierenScatteredInput.h).
  vtkDataSet* const structured = schlierenvtk::StructuredGrid(inputObject);
  vtkDataSet* input = structured ? structured : vtkDataSet::SafeDownCast(inputObject);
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
  std::string reason, resized;
  const schlieren::Scene scene = this->Internal->Sizer.SceneToRender(
      this->Internal->Scene, filmInfo, inputObject, this->Superclass::GetMTime(), resized);
  if (schlierenvtk::SplitsScattered(filmInfo, inInfo)) {
    this->ErrorCode = vtkErrorCode::NoError; // (SetErrorCode would modify the filter)
    return this->RequestScatteredPieces(inputObject, scene, outputVector, film, map)
               ? 1
               : this->Refused();
  }
  const schlierenvtk::Pieces pieces = schlierenvtk::PlanPieces(filmInfo, inInfo, scene, reason);
  if (pieces.Distributed()) {
    this->ErrorCode = vtkErrorCode::NoError; // (SetErrorCode would modify the filter)
    return this->RequestPieces(inInfo, input, scene, pieces, outputVector, film, map)
               ? 1
               : this->Refused();
  }
  // Asked again (for the map, the second port) with nothing changed since a
  // refusal: refused again without repeating the error. (Over several ranks
  // each render is collective, so each runs.)
  if (this->RunKey() == this->RefusedFor) {
    return 1;
  }
  this->ErrorCode = vtkErrorCode::NoError; // (SetErrorCode would modify the filter)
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
  if (inputObject && !vtkDataSet::SafeDownCast(inputObject) &&
      !vtkCompositeDataSet::SafeDownCast(inputObject)) {
    vtkErrorMacro(<< schlierenvtk::UnsupportedInput(inputObject));
    return this->Refused();
  }
  if (!inputObject) {
    vtkErrorMacro("No input dataset.");
    return this->Refused();
  }
  const bool rendered = schlierenvtk::RenderReportingErrors(this, kOutOfMemory, film, map, [&] {
    if (!structured) {
      const auto select = [this](vtkDataSet* leaf, bool& cells) {
        Arrays arrays;
        this->SelectArrays(leaf, arrays);
        cells = arrays.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
        return static_cast<schlierenvtk::IndexArrays>(arrays);
      };
      // Block AMR of cell data: through its levels (SchlierenLevelInput.h).
      bool tell = false;
      const std::string why = schlierenvtk::LevelsRouteRefusal(inputObject, scene, select, tell);
      if (why.empty()) {
        schlierenvtk::RenderLevels(this, scene, vtkOverlappingAMR::SafeDownCast(inputObject),
                                   select, film, map);
        return;
      }
      if (tell) {
        vtkWarningMacro("The AMR goes through the composite route (one lattice at the finest "
                        "spacing, which draws a line on the level boundaries): "
                        << why << ".");
      }
      schlierenvtk::RenderScattered(this, scene, inputObject, select, film, map);
      return;
    }
    this->RenderGrid(scene, input, film, map);
  });
  if (!rendered) {
    return this->Refused();
  }
  if (!resized.empty()) {
    vtkWarningMacro(<< resized);
  }
  return 1;
}

//------------------------------------------------------------------------------
vtkMTimeType vtkSchlierenImageFilter::GetMTime() {
  return this->Internal->Sizer.MTime(this->Superclass::GetMTime());
}

//------------------------------------------------------------------------------
std::string vtkSchlierenImageFilter::CheckSettings() const {
  try {
    schlieren::checkSettings(this->Internal->Scene);
  } catch (const schlieren::InvalidInput& problem) {
    return problem.what();
  }
  return {};
}

//------------------------------------------------------------------------------
const char* vtkSchlierenImageFilter::GetVersion() const {
  return SCHLIEREN_VERSION;
}

//------------------------------------------------------------------------------
int vtkSchlierenImageFilter::Refused() {
  // The error is reported and the outputs are empty. Returning 1 lets the
  // pipeline count the request as done: after a 0 ParaView re-runs the filter
  // once per output port (the error printed each time) and, in its GUI, not
  // at all after the user fixes the setting. GetErrorCode() tells scripts.
  this->ErrorCode = vtkErrorCode::UserError;
  this->RefusedFor = this->RunKey();
  return 1;
}

//------------------------------------------------------------------------------
vtkMTimeType vtkSchlierenImageFilter::RunKey() {
  // The settings' and every upstream algorithm's (the input's data object is
  // touched by each request, changed or not).
  auto* executive = vtkDemandDrivenPipeline::SafeDownCast(this->GetExecutive());
  return std::max(this->GetMTime(), executive ? executive->GetPipelineMTime() : 0);
}

//------------------------------------------------------------------------------
bool vtkSchlierenImageFilter::RequestPieces(vtkInformation* inInfo, vtkDataSet* input,
                                            const schlieren::Scene& scene,
                                            const schlierenvtk::Pieces& pieces,
                                            vtkInformationVector* outputVector, vtkImageData* film,
                                            vtkImageData* map) {
  // This rank's error is agreed on with the others' inside the render.
  std::string problem;
  Arrays arrays;
  try {
    if (!vtkImageData::SafeDownCast(input) && !vtkRectilinearGrid::SafeDownCast(input) &&
        !vtkStructuredGrid::SafeDownCast(input)) {
      throw InvalidInput("No input grid on this rank.");
    }
    if (!pieces.Owned[static_cast<std::size_t>(pieces.Rank)].empty()) {
      this->SelectArrays(input, arrays); // an empty piece has none
    }
  } catch (const std::exception& e) {
    problem = e.what();
  }
  schlierenvtk::StandForWholeImage(outputVector, film, map);
  const bool rendered =
      schlierenvtk::RenderReportingErrors(this, kOutOfMemoryOnRanks, film, map, [&] {
        if (vtkStructuredGrid::SafeDownCast(input)) {
          this->RenderCurvilinear(scene, vtkStructuredGrid::SafeDownCast(input), pieces, arrays,
                                  problem, film, map);
          return;
        }
        schlierenvtk::ControllerExchange exchange(pieces.Controller);
        schlierenvtk::Agree(exchange, problem);
        const vtkSmartPointer<vtkDataSet> whole =
            schlierenvtk::WholeGrid(exchange, inInfo, input, pieces);
        auto* axes = vtkRectilinearGrid::SafeDownCast(whole);
        if (axes && !schlierenvtk::EvenlySpaced(axes)) {
          this->RenderStretched(scene, axes, pieces, arrays, film, map);
          return;
        }
        schlierenvtk::RenderPieces(this, this->Internal->Scene, whole, input, arrays,
                                   arrays.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS,
                                   pieces, problem, film, map);
      });
  return rendered;
}

//------------------------------------------------------------------------------
void vtkSchlierenImageFilter::RenderStretched(const schlieren::Scene& scene,
                                              vtkRectilinearGrid* axes,
                                              const schlierenvtk::Pieces& pieces,
                                              const Arrays& arrays, vtkImageData* film,
                                              vtkImageData* map) {
  // Found on the pieces, after each rank read its own with the uniform
  // route's ghosts: each reads its piece again with a curvilinear piece's.
  schlierenvtk::ControllerExchange exchange(pieces.Controller);
  const bool cells =
      exchange.allMax(
          {arrays.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS ? 1.0 : 0.0})[0] > 0;
  const std::string why = schlierenvtk::StretchedRefusal(axes, pieces);
  if (!why.empty()) {
    this->RenderWholeOnRankZero(scene, pieces, why, film, map);
    return;
  }
  int extent[6];
  schlierenvtk::StretchedExtent(axes, pieces, extent);
  vtkDataSet* piece = schlierenvtk::ReadWhole(this, extent);
  std::string problem;
  Arrays read;
  try {
    if (!vtkRectilinearGrid::SafeDownCast(piece)) {
      throw InvalidInput("No input grid on this rank.");
    }
    this->SelectArrays(piece, read);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  schlierenvtk::RenderStretchedPieces(this, this->Internal->Scene, axes, piece, read, cells, pieces,
                                      problem, film, map);
}

//------------------------------------------------------------------------------
void vtkSchlierenImageFilter::RenderCurvilinear(const schlieren::Scene& scene,
                                                vtkStructuredGrid* piece,
                                                const schlierenvtk::Pieces& pieces,
                                                const Arrays& arrays, const std::string& problem,
                                                vtkImageData* film, vtkImageData* map) {
  // Each rank read its own logical piece and a curvilinear piece's ghosts.
  schlierenvtk::ControllerExchange exchange(pieces.Controller);
  schlierenvtk::Agree(exchange, problem);
  const bool cells =
      exchange.allMax(
          {arrays.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS ? 1.0 : 0.0})[0] > 0;
  const std::string why = schlierenvtk::CurvilinearRefusal(pieces, cells);
  if (!why.empty()) {
    this->RenderWholeOnRankZero(scene, pieces, why, film, map);
    return;
  }
  schlierenvtk::RenderCurvilinearPieces(this, this->Internal->Scene, piece, arrays, pieces, cells,
                                        problem, film, map);
}

//------------------------------------------------------------------------------
void vtkSchlierenImageFilter::RenderWholeOnRankZero(const schlieren::Scene& scene,
                                                    const schlierenvtk::Pieces& pieces,
                                                    const std::string& reason, vtkImageData* film,
                                                    vtkImageData* map) {
  // Found on the pieces, after each rank read its own: the input is read
  // again whole on every rank, and rank 0 renders, as when not distributed.
  if (pieces.Rank == 0) {
    vtkWarningMacro("Rendering on rank 0 alone, with the whole volume on every rank: " << reason
                                                                                       << ".");
  }
  vtkDataSet* input = schlierenvtk::ReadWhole(this, pieces.Whole);
  if (pieces.Rank != 0) {
    return;
  }
  this->RenderGrid(scene, input, film, map);
}

//------------------------------------------------------------------------------
void vtkSchlierenImageFilter::RenderGrid(const schlieren::Scene& scene, vtkDataSet* input,
                                         vtkImageData* film, vtkImageData* map) {
  schlierenvtk::CheckGridType(input);
  Arrays arrays;
  this->SelectArrays(input, arrays);
  schlierenvtk::Render(this, scene, input, arrays,
                       arrays.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS, film, map);
}

//------------------------------------------------------------------------------
bool vtkSchlierenImageFilter::RequestScatteredPieces(vtkDataObject* input,
                                                     const schlieren::Scene& scene,
                                                     vtkInformationVector* outputVector,
                                                     vtkImageData* film, vtkImageData* map) {
  schlierenvtk::StandForWholeImage(outputVector, film, map);
  return schlierenvtk::RenderReportingErrors(this, kOutOfMemoryOnRanks, film, map, [&] {
    // A composite of one structured grid is traced as that grid: on rank 0
    // alone when no other rank holds a volume (a multiblock reader hands a
    // block to one piece); the ranks agree on which.
    vtkDataSet* sole = schlierenvtk::StructuredGrid(input);
    vtkIdType held = 0;
    if (auto* ds = vtkDataSet::SafeDownCast(input)) {
      held = ds->GetNumberOfCells();
    } else if (auto* composite = vtkCompositeDataSet::SafeDownCast(input)) {
      held = composite->GetNumberOfCells();
    }
    // Per rank: 2 a grid traced as it is, 1 other cells, 0 none.
    schlierenvtk::ControllerExchange exchange(vtkMultiProcessController::GetGlobalController());
    const std::vector<double> kinds = exchange.allGather({sole ? 2.0 : held > 0 ? 1.0 : 0.0});
    int grids = 0, others = 0;
    for (double k : kinds) {
      grids += k == 2 ? 1 : 0;
      others += k == 1 ? 1 : 0;
    }
    if (grids > 0 && others == 0) {
      if (grids > 1 || kinds[0] != 2) {
        throw InvalidInput("the composite's structured grid is split over the ranks (" +
                           std::to_string(grids) +
                           " hold a part): give it whole, or as a vtkImageData, which is "
                           "traced distributed");
      }
      if (exchange.rank() == 0) {
        schlierenvtk::CheckGridType(sole);
        Arrays arrays;
        this->SelectArrays(sole, arrays);
        schlierenvtk::Render(this, scene, sole, arrays,
                             arrays.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS, film,
                             map);
      }
      return;
    }
    const auto select = [this](vtkDataSet* leaf, bool& cells) {
      Arrays arrays;
      this->SelectArrays(leaf, arrays);
      cells = arrays.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
      return static_cast<schlierenvtk::IndexArrays>(arrays);
    };
    // Block AMR of cell data through its levels, as on one rank.
    if (schlierenvtk::RenderLevelsOnRanks(this, scene, input, select, film, map)) {
      return;
    }
    schlierenvtk::RenderScatteredOnRanks(this, scene, input, select, film, map);
  });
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
    using schlierenvtk::NamedLike;
    using Q = schlierenvtk::Quantity;
    if (name == arrays.densityName || name == arrays.pressureName ||
        name == arrays.temperatureName || NamedLike(name.c_str(), Q::Density) ||
        NamedLike(name.c_str(), Q::Pressure) || NamedLike(name.c_str(), Q::Temperature)) {
      throw InvalidInput("Mass fraction array '" + name +
                         "' is the density, pressure or temperature (or named like one), not "
                         "a species' mass fraction: remove it from MassFractions.");
    }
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
  if (ByNameWanted(this, 0, density)) {
    association = -1;
    arrays.density =
        ByName(input, schlierenvtk::Quantity::Density, "density",
               "select it in Density (SetInputArrayToProcess(0, ...) from VTK), or use Density "
               "Source Ideal Gas with the pressure and temperature arrays.",
               association, arrays.densityName, problem);
    return problem;
  }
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
  vtkDataArray* temperature = ArraySelected(this, 2)
                                  ? this->GetInputArrayToProcess(2, input, temperatureAssociation)
                                  : nullptr;
  const bool temperatureByName = ByNameWanted(this, 2, temperature);
  vtkDataArray* pressure =
      ArraySelected(this, 1) ? this->GetInputArrayToProcess(1, input, association) : nullptr;
  if (ByNameWanted(this, 1, pressure)) {
    // Beside a temperature selected by hand, in that one's data (point or
    // cell data first would otherwise depend on the grid's type).
    association = temperatureByName ? -1 : temperatureAssociation;
    arrays.pressure = ByName(input, schlierenvtk::Quantity::Pressure, "pressure",
                             "select it in Pressure (SetInputArrayToProcess(1, ...) from VTK).",
                             association, arrays.pressureName, problem);
  } else {
    arrays.pressure = SelectedArray(this->GetInputArrayInformation(1), pressure, association,
                                    "Pressure", how, arrays.pressureName, problem);
  }
  if (!arrays.pressure) {
    return problem;
  }
  if (temperatureByName) {
    // Looked for with the pressure's association.
    temperatureAssociation = association;
    arrays.temperature =
        ByName(input, schlierenvtk::Quantity::Temperature, "temperature",
               "select it in Temperature (SetInputArrayToProcess(2, ...) from VTK).",
               temperatureAssociation, arrays.temperatureName, problem);
  } else {
    arrays.temperature =
        SelectedArray(this->GetInputArrayInformation(2), temperature, temperatureAssociation,
                      "Temperature", how, arrays.temperatureName, problem);
  }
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
