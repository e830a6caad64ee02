#pragma once
// What a user asks for, in one place: the medium's settings, the view and the
// film, the numerics and the schlieren bench, each with its default. Units are
// the user's: metres, except step sizes (cells of the input grid) and the
// knife edge's angle (degrees). Field names follow the property names users
// type in ParaView and Python (`cutoff` is `Cutoff`), and so do the messages of
// validateScene, which refuses every value out of range instead of clamping it.
#include "schlieren/imager/ImagerSettings.h"
#include "schlieren/medium/GradientSettings.h"
#include "schlieren/medium/IndexSettings.h"
#include "schlieren/medium/ReconstructionSettings.h"
#include "schlieren/modes/BosSettings.h"
#include "schlieren/modes/InterferometerSettings.h"
#include "schlieren/optics/BenchSettings.h"
#include "schlieren/rays/TraceSettings.h"
#include "schlieren/scene/Accuracy.h"
#include "schlieren/sensor/SensorSettings.h"
#include "schlieren/support/Vec3.h"

#include <array>
#include <iosfwd>
#include <string>

namespace schlieren {

enum class ImagingMode { Shadowgraph, Schlieren, Interferometry, BackgroundOrientedSchlieren };
inline constexpr int kImagingModeCount = 4;
enum class SensorType {
  Irradiance, // the film's irradiance alone
  Camera,     // and the counts a camera records (Scene::camera)
};
enum class FilmPlane {
  FocusPlane, // the outputs where they lie: the film on the focus plane, in the volume's frame
  XY,         // image u along x, v along y, at z = 0: flat in z, as image writers want
};
enum class DensitySource {
  DensityArray, // the density array, kg/m^3
  IdealGas,     // rho = p / (R T) from pressure (Pa) and temperature (K) arrays
};

// How the index is computed (IndexSettings: wavelength, coefficients, gas
// constant, background pressure, species table) and reconstructed.
struct MediumSettings : IndexSettings {
  DensitySource densitySource = DensitySource::DensityArray;
  int upsampling = 1; // uniform grids: DCT upsampling factor, 1 .. 8
  GradientMethod gradient = GradientMethod::SplineDerivative;
  // Unstructured and composite inputs: ReconstructionSpacing (dataset units),
  // SolidBodies.
  ReconstructionSettings reconstruction;
};

// The numerics that Accuracy::Custom uses; the presets set their own.
// Custom starts from the Standard preset's values, so that choosing it
// changes no pixel until a value is changed.
struct CustomNumerics {
  static constexpr const AccuracyPreset& kStart = kAccuracyPresets[int(Accuracy::Standard)];
  // Ray step, cells of the input grid: fixed, or with a StepTolerance the
  // first and largest step of steps that adapt to the field.
  double stepSize = kStart.stepCells;
  double stepTolerance = kStart.tolerance; // rad of direction error per step; 0: fixed steps
  // With a StepTolerance, the longest step (cells) where a spline medium's
  // bricks allow it; 0: stepSize caps every step.
  double longestStep = kStart.longestCells;
  int beamSubdivision = kStart.beamSubdivision; // beam-mesh vertices per pixel edge
  RaySystem integrator = RaySystem::UnitDirection;
  bool bfec = false;
  int sourceSamples = kStart.sourceSamples; // sampled source: directions
  // BeamRefinement, RefinementTolerance, MaxRefinementLevels
  BeamRefinementSettings refinement{BeamRefinementMode::Adaptive, kStart.refineTo,
                                    kStart.refineLevels};
};

struct Scene {
  MediumSettings medium;
  // A knife edge at the focus: it shows any flow's first derivatives at
  // once, where a shadowgraph at ScreenDistance 0 shows almost nothing.
  ImagingMode mode = ImagingMode::Schlieren;
  int viewAxis = 4; // 0 +X, 1 -X, 2 +Y, 3 -Y, 4 +Z, 5 -Z
  // Pixels along u, v; a side of 0 follows from the other for square pixels,
  // and 0 0 gives the long side kDefaultImageSide (filmResolution).
  std::array<int, 2> imageResolution{0, 0};
  double screenDistance = 0; // m, focus plane from the volume's mid-plane
  double lengthScale = 1;    // m per dataset unit
  // (u0, v0, u1, v1) on the focus plane, dataset units; all 0: the volume's
  // bounds projected along the view.
  std::array<double, 4> imageWindow{0, 0, 0, 0};
  FilmPlane filmPlane = FilmPlane::FocusPlane;
  SensorType sensor = SensorType::Irradiance;
  SensorSettings camera; // Camera sensor only
  Sampling sampling = Sampling::Box;
  Accuracy accuracy = Accuracy::Standard;
  CustomNumerics custom;
  // StepBudget: the most ray steps one render may plan, all passes together
  // (ShadowgraphConfig::maxRaySteps); beyond it the render is refused.
  double stepBudget = 1e10;
  // The knife edge's angle, degrees (Cutoff::angle says which way it turns):
  // the bench's own cutoff.angle is not read, resolveScene sets it from this.
  double knifeEdgeAngle = 0;
  SchlierenSetup bench = defaultBench();
  // Interferometry: the reference wave's tilt, rad (InterferometerSetup::tilt;
  // 0 0: the infinite fringe); the wavelength is medium.wavelength.
  std::array<double, 2> referenceTilt{0, 0};
  // Background-oriented schlieren: the background's distance and its random
  // dots (BackgroundDistance, DotSize, DotDensity, PatternSeed), or the
  // greyscale image in the file backgroundImage (PNG, read by the filter)
  // where that is set.
  BosSetup bos;
  std::string backgroundImage;

  // The bench's defaults: LensDistance automatic (resolveScene), stops of 2
  // and 1.5 times the source image (a
  // 2 mm circular stop passes a 1 mm circle's light from (2 - 1) / 2 mm / f2 =
  // 5e-4 rad of deflection on).
  static SchlierenSetup defaultBench();
};

// Limits of the settings, one definition each (the messages quote them).
inline constexpr int kMaxImageSide = 65536;
inline constexpr int kMaxUpsampling = 8;
inline constexpr int kMaxBeamSubdivision = 64;
inline constexpr double kMinStepCells = 1e-3, kMaxStepCells = 10.0;
// LongestStep: 0, or StepSize .. this many cells: one brick, whose lookups
// past a distributed piece's box stay within its exact ghost layers
// (Filters/SchlierenDistributed.h).
inline constexpr double kMaxLongestStepCells = 8.0;
inline constexpr double kMaxStepTolerance = 1e-2; // rad
inline constexpr int kMaxSourceSamples = 100000;
inline constexpr double kMinStepBudget = 1e3, kMaxStepBudget = 1e15; // ray steps
// LensDistance 0 (the default) places the lens this far from the mid-plane
// (m), or at 1.05 times the half depth of a volume deeper than 2 / 1.05 times
// that (1.9 m).
inline constexpr double kAutoLensDistance = 1.0;

// Whether ImageWindow is given (all 0: the volume's projection).
inline bool windowIsSet(const std::array<double, 4>& w) {
  return !(w[0] == 0 && w[1] == 0 && w[2] == 0 && w[3] == 0);
}

// Throws InvalidInput naming the first setting out of range (by its property
// name), its range and its value. The bench is checked in schlieren mode only.
void validateScene(const Scene& scene);

// ImageResolution `asked` as rendered on a film `width` x `height` (any one
// unit): a side of 0 follows from the other for square pixels, rounded; 0 0
// makes the long side kDefaultImageSide. Throws InvalidInput where a side so
// derived would exceed kMaxImageSide.
std::array<int, 2> filmResolution(const std::array<int, 2>& asked, double width, double height);

// The view part of the imager's configuration (axis, direction, resolution,
// screen distance, window), its ranges unchecked: enough to lay out the
// outputs before a render. The core works in metres from the volume's centre:
// `centre` (dataset units) places ImageWindow there, and `bounds` (metres from
// the centre) is the volume, whose projection is the film where ImageWindow
// is all 0 (and the aspect ratio an automatic ImageResolution follows).
ShadowgraphConfig viewConfig(const Scene& scene, const std::array<double, 3>& centre,
                             const Box& bounds);

// The imager's configuration for a medium whose cells are `cellSize` metres
// (what step sizes in cells refer to), with the presets applied.
struct ResolvedScene {
  ShadowgraphConfig config;
  SchlierenSetup bench;
  InterferometerSetup interferometer;
  BosSetup bos; // without its image: the filter reads backgroundImage
};
ResolvedScene resolveScene(const Scene& scene, double cellSize, const std::array<double, 3>& centre,
                           const Box& bounds);

// The grey range of the film's first look: 0 .. 2 x the irradiance of
// undisturbed light, which then sits at mid-grey (1 for a shadowgraph, 1 -
// Cutoff behind a knife edge, what passes a stop), or 0 .. 1 where the cutoff
// blocks undisturbed light (dark field); with the camera, 0 .. its full scale.
// Settings out of range give 0 .. 2.
std::array<double, 2> greyRange(const Scene& scene);
// The same for the irradiance itself, whatever the sensor (under a camera
// greyRange is the counts' full scale).
std::array<double, 2> irradianceGreyRange(const Scene& scene);

// Every setting with its unit and the names users see, one per line after
// `indent` (VTK's PrintSelf).
void printScene(std::ostream& os, const Scene& scene, const std::string& indent);

// The name users see of an imaging mode ("unknown" outside the enumeration).
const char* modeName(ImagingMode mode);
// The name users see of a SolidBodies rule ("unknown" outside the enumeration).
const char* solidBodiesName(SolidBodies rule);

} // namespace schlieren
