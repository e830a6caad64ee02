#include "schlieren/scene/Scene.h"
#include "support/Describe.h"

#include "schlieren/medium/GradedLevels.h"
#include "schlieren/optics/Cutoff.h"
#include "schlieren/optics/Optics.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <ostream>
#include <sstream>
#include <type_traits>

namespace schlieren {

namespace {

constexpr double kDegree = kPi / 180.0;

[[noreturn]] void refuse(const std::string& what) {
  throw InvalidInput(what);
}

// "NAME must be RANGE, got VALUE" for a value outside [lo, hi] (NaN included).
template <class T> void inRange(const char* name, T value, T lo, T hi, const char* unit = "") {
  if (value >= lo && value <= hi) return;
  std::ostringstream s;
  s << name << " must be in " << lo << " .. " << hi << unit << ", got ";
  if constexpr (std::is_integral_v<T>)
    s << value;
  else
    s << detail::formatValue(double(value));
  refuse(s.str());
}
void positive(const char* name, double value, const char* unit) {
  if (std::isfinite(value) && value > 0) return;
  std::ostringstream s;
  s << name << " must be finite and > 0" << unit << ", got " << detail::formatValue(value);
  refuse(s.str());
}
void finite(const char* name, double value) {
  if (std::isfinite(value)) return;
  std::ostringstream s;
  s << name << " must be finite, got " << detail::formatValue(value);
  refuse(s.str());
}

// The names users see of each enumeration, in the order of its values: the
// messages of validateScene and the name functions read these alone.
constexpr const char* kDensitySourceNames[] = {"Density Array", "Ideal Gas"};
constexpr const char* kGradientNames[] = {"Spline Derivative", "Finite Difference", "Spectral"};
constexpr const char* kIntegratorNames[] = {"Taylor RK4", "Euler RK4"};
constexpr const char* kRefinementNames[] = {"Uniform", "Adaptive"};
constexpr const char* kModeNames[] = {"Shadowgraph", "Schlieren", "Interferometry",
                                      "Background Oriented Schlieren"};
constexpr const char* kViewAxisNames[] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
constexpr const char* kFilmPlaneNames[] = {"Focus Plane", "XY Plane"};
constexpr const char* kSensorNames[] = {"Irradiance", "Camera"};
constexpr const char* kSamplingNames[] = {"Box", "Impulse"};
constexpr const char* kAccuracyNames[] = {"Draft", "Standard", "Reference", "Custom"};
constexpr const char* kLensModelNames[] = {"Ideal", "Thick"};
constexpr const char* kSourceShapeNames[] = {"Slit", "Circle"};
constexpr const char* kSourceModelNames[] = {"Analytic", "Sampled"};
constexpr const char* kSourceDirectionsNames[] = {"Traced", "Perturbed"};
constexpr const char* kSolidBodiesNames[] = {"Automatic", "All Gaps", "None"};
static_assert(std::size(kSolidBodiesNames) == kSolidBodiesCount, "one name per rule");
static_assert(std::size(kModeNames) == kImagingModeCount, "one name per imaging mode");

// Entry `value` of a table, "unknown" outside it.
template <class E, std::size_t N> const char* nameIn(const char* const (&names)[N], E value) {
  const int k = static_cast<int>(value);
  return k >= 0 && k < int(N) ? names[k] : "unknown";
}

// An enumeration stored from an int: its value must be one of the `count`
// that nameAt(k) names.
template <class F> void choiceOf(const char* property, int value, int count, F nameAt) {
  if (value >= 0 && value < count) return;
  std::ostringstream s;
  s << property << " must be one of";
  for (int k = 0; k < count; ++k)
    s << (k ? ", " : " ") << k << " (" << nameAt(k) << ")";
  s << ", got " << value;
  refuse(s.str());
}
template <class E, std::size_t N>
void choice(const char* property, E value, const char* const (&names)[N]) {
  choiceOf(property, static_cast<int>(value), int(N), [&](int k) { return names[k]; });
}

void validateMedium(const MediumSettings& m) {
  choice("DensitySource", m.densitySource, kDensitySourceNames);
  m.IndexSettings::validate();
  inRange("Upsampling", m.upsampling, 1, kMaxUpsampling);
  choice("Gradient", m.gradient, kGradientNames);
  if (!(std::isfinite(m.reconstruction.spacing) && m.reconstruction.spacing >= 0)) {
    std::ostringstream s;
    s << "ReconstructionSpacing must be finite and >= 0 (dataset units; 0: the data's own cell "
         "size), got "
      << m.reconstruction.spacing;
    refuse(s.str());
  }
  choice("SolidBodies", m.reconstruction.solidBodies, kSolidBodiesNames);
  inRange("ReconstructionLevels", m.reconstruction.levels, 0, kMaxGradedLevels,
          " (0: automatic, 1: one lattice)");
  inRange("ReconstructionDegree", m.reconstruction.degree, 2, 3, " (2: quadratic, 3: cubic)");
}

void validateCustom(const CustomNumerics& c) {
  inRange("StepSize", c.stepSize, kMinStepCells, kMaxStepCells, " cells");
  inRange("StepTolerance", c.stepTolerance, 0.0, kMaxStepTolerance, " rad (0: fixed steps)");
  if (c.longestStep != 0 &&
      !(c.longestStep >= c.stepSize && c.longestStep <= kMaxLongestStepCells)) {
    std::ostringstream s;
    s << "LongestStep must be 0 (StepSize caps every step) or in StepSize .. "
      << kMaxLongestStepCells << " cells (StepSize is " << detail::formatValue(c.stepSize)
      << "), got " << detail::formatValue(c.longestStep);
    refuse(s.str());
  }
  if (c.bfec && c.stepTolerance > 0)
    refuse("BFEC needs fixed steps: set StepTolerance to 0 (got " +
           detail::formatValue(c.stepTolerance) + " rad), or turn BFEC off");
  inRange("BeamSubdivision", c.beamSubdivision, 1, kMaxBeamSubdivision);
  choice("Integrator", c.integrator, kIntegratorNames);
  inRange("SourceSamples", c.sourceSamples, 1, kMaxSourceSamples);
  choice("BeamRefinement", c.refinement.mode, kRefinementNames);
  c.refinement.validate();
}

void validateWindow(const std::array<double, 4>& w) {
  if (!windowIsSet(w)) return; // the volume's projection
  if (std::isfinite(w[0]) && std::isfinite(w[1]) && std::isfinite(w[2]) && std::isfinite(w[3]) &&
      w[2] > w[0] && w[3] > w[1])
    return;
  std::ostringstream s;
  s << "ImageWindow must be all 0 (the volume's projection) or finite u0 v0 u1 v1 with u1 > u0 "
       "and v1 > v0, got "
    << detail::formatValue(w[0]) << " " << detail::formatValue(w[1]) << " "
    << detail::formatValue(w[2]) << " " << detail::formatValue(w[3]);
  refuse(s.str());
}

void validateBench(const Scene& scene) {
  const SchlierenSetup& b = scene.bench;
  positive("FocalLength", b.lens.focalLength, " m");
  choice("LensModel", b.lens.model, kLensModelNames);
  if (!(std::isfinite(b.lens.distance) && b.lens.distance >= 0)) {
    std::ostringstream s;
    s << "LensDistance must be finite and >= 0 m (0: automatic, " << kAutoLensDistance
      << " m or just past a deeper volume), got " << detail::formatValue(b.lens.distance);
    refuse(s.str());
  }
  if (!(std::isfinite(b.lens.aperture) && b.lens.aperture >= 0)) {
    std::ostringstream s;
    s << "LensAperture must be finite and >= 0 m (0: unlimited), got "
      << detail::formatValue(b.lens.aperture);
    refuse(s.str());
  }
  choiceOf("CutoffShape", int(b.cutoff.shape), kCutoffShapeCount,
           [](int k) { return cutoffName(k); });
  finite("KnifeEdgeAngle", scene.knifeEdgeAngle);
  choice("SourceShape", b.source.shape, kSourceShapeNames);
  positive("SourceSize", b.source.size, " m");
  choice("SourceModel", b.source.model, kSourceModelNames);
  choice("SourceDirections", b.source.directions, kSourceDirectionsNames);
}

} // namespace

namespace {

// The bench as the optics take it: the knife edge's angle is knifeEdgeAngle,
// in radians. The one place degrees become radians.
SchlierenSetup benchInRadians(const Scene& scene) {
  SchlierenSetup bench = scene.bench;
  bench.cutoff.angle = scene.knifeEdgeAngle * kDegree;
  return bench;
}

} // namespace

SchlierenSetup Scene::defaultBench() {
  SchlierenSetup bench;
  bench.lens.distance = 0; // automatic
  bench.cutoff.outerDiameter = 2.0 * bench.source.size;
  bench.cutoff.innerDiameter = 1.5 * bench.source.size;
  return bench;
}

void validateScene(const Scene& scene) {
  validateMedium(scene.medium);
  choice("Mode", scene.mode, kModeNames);
  inRange("ViewAxis", scene.viewAxis, 0, int(std::size(kViewAxisNames)) - 1);
  for (int side : scene.imageResolution) {
    if (side < 0 || side > kMaxImageSide) {
      std::ostringstream s;
      s << "ImageResolution must be 1 .. " << kMaxImageSide
        << " pixels per side, or 0 for a side that follows from the other (square pixels), got "
        << scene.imageResolution[0] << " x " << scene.imageResolution[1];
      refuse(s.str());
    }
  }
  finite("ScreenDistance", scene.screenDistance);
  positive("LengthScale", scene.lengthScale, " m per dataset unit");
  validateWindow(scene.imageWindow);
  choice("FilmPlane", scene.filmPlane, kFilmPlaneNames);
  choice("Sensor", scene.sensor, kSensorNames);
  if (scene.sensor == SensorType::Camera) scene.camera.validate();
  choice("Sampling", scene.sampling, kSamplingNames);
  choice("Accuracy", scene.accuracy, kAccuracyNames);
  if (scene.accuracy == Accuracy::Custom) validateCustom(scene.custom);
  inRange("StepBudget", scene.stepBudget, kMinStepBudget, kMaxStepBudget, " ray steps");
  if (scene.mode == ImagingMode::Schlieren) validateBench(scene);
  if (scene.mode == ImagingMode::Interferometry)
    InterferometerSetup{scene.medium.wavelength, scene.referenceTilt}.validate();
  if (scene.mode == ImagingMode::BackgroundOrientedSchlieren) {
    // With an image the dots' settings are not used: check the distance only.
    BosSetup bos = scene.bos;
    if (!scene.backgroundImage.empty()) bos.pattern = BackgroundPattern{};
    bos.validate();
  }
}

std::array<int, 2> filmResolution(const std::array<int, 2>& asked, double width, double height) {
  // Only 0 is automatic: a negative side stays for validateScene to refuse.
  if (asked[0] != 0 && asked[1] != 0) return asked;
  if (asked[0] < 0 || asked[1] < 0) return asked;
  if (!(width > 0 && height > 0 && std::isfinite(width) && std::isfinite(height)))
    return {asked[0] > 0 ? asked[0] : kDefaultImageSide,
            asked[1] > 0 ? asked[1] : kDefaultImageSide};
  const bool wide = width >= height;
  // The side given (or the long one), then the other at the film's aspect.
  const int given = asked[0] > 0 ? 0 : asked[1] > 0 ? 1 : wide ? 0 : 1;
  const double side = asked[std::size_t(given)] > 0 ? asked[std::size_t(given)] : kDefaultImageSide;
  const double other =
      std::max(1.0, std::round(given == 0 ? side * height / width : side * width / height));
  if (other > kMaxImageSide) {
    std::ostringstream s;
    s << "ImageResolution " << asked[0] << " x " << asked[1] << " asks for square pixels, " << other
      << " along " << (given == 0 ? "v" : "u") << " on a film of aspect ratio " << width / height
      << ", more than " << kMaxImageSide << ": give both sides, or a smaller one";
    refuse(s.str());
  }
  std::array<int, 2> r{};
  r[std::size_t(given)] = int(side);
  r[std::size_t(1 - given)] = int(other);
  return r;
}

ShadowgraphConfig viewConfig(const Scene& scene, const std::array<double, 3>& centre,
                             const Box& bounds) {
  ShadowgraphConfig c;
  c.axis = scene.viewAxis / 2;
  c.negativeDirection = scene.viewAxis % 2 == 1;
  c.screenDistance = scene.screenDistance;
  const std::array<double, 4>& w = scene.imageWindow;
  const bool windowed = windowIsSet(w);
  double width = 0, height = 0; // the film's sides, for an automatic resolution
  if (c.axis >= 0 && c.axis < 3) {
    const std::array<int, 2> uv = imageAxes(c.axis);
    if (windowed) {
      const double ls = scene.lengthScale, cu = centre[std::size_t(uv[0])],
                   cv = centre[std::size_t(uv[1])];
      c.window = {(w[0] - cu) * ls, (w[1] - cv) * ls, (w[2] - cu) * ls, (w[3] - cv) * ls};
      width = w[2] - w[0];
      height = w[3] - w[1];
    } else {
      width = bounds.hi[uv[0]] - bounds.lo[uv[0]];
      height = bounds.hi[uv[1]] - bounds.lo[uv[1]];
    }
  }
  const std::array<int, 2> px = filmResolution(scene.imageResolution, width, height);
  c.width = px[0];
  c.height = px[1];
  return c;
}

ResolvedScene resolveScene(const Scene& scene, double cellSize, const std::array<double, 3>& centre,
                           const Box& bounds) {
  validateScene(scene);
  positive("the grid's cell size", cellSize, " m");
  ResolvedScene r;
  r.config = viewConfig(scene, centre, bounds);
  ShadowgraphConfig& c = r.config;
  c.sampling = scene.sampling;
  c.maxRaySteps = scene.stepBudget;
  if (scene.sensor == SensorType::Camera) c.fillFactor = scene.camera.fillFactor;
  r.bench = benchInRadians(scene);
  if (r.bench.lens.distance == 0 && c.axis >= 0 && c.axis < 3) {
    // Automatic: 1 m, or 5 % of its half depth past a deeper volume's exit face.
    const double halfDepth = 0.5 * (bounds.hi[c.axis] - bounds.lo[c.axis]);
    r.bench.lens.distance = std::max(kAutoLensDistance, 1.05 * halfDepth);
  }
  r.interferometer = {scene.medium.wavelength, scene.referenceTilt};
  r.bos = scene.bos;
  if (scene.accuracy == Accuracy::Custom) {
    const CustomNumerics& n = scene.custom;
    c.beamSubdivision = n.beamSubdivision;
    c.trace.system = n.integrator;
    c.trace.scheme = StepScheme::RK4;
    c.trace.bfec = n.bfec;
    c.trace.stepSize = n.stepSize * cellSize;
    c.trace.tolerance = n.stepTolerance;
    c.trace.longestStep = n.longestStep * cellSize;
    c.refinement = n.refinement;
    r.bench.source.samples = n.sourceSamples;
  } else {
    applyAccuracy(scene.accuracy, cellSize, c, &r.bench);
  }
  return r;
}

std::array<double, 2> greyRange(const Scene& scene) {
  try {
    validateScene(scene);
  } catch (const InvalidInput&) {
    return {0.0, 2.0};
  }
  if (scene.sensor == SensorType::Camera) return {0.0, double(scene.camera.maxCount())};
  if (scene.mode == ImagingMode::Interferometry) return {0.0, 1.0}; // fringes about 1 / 2
  if (scene.mode == ImagingMode::BackgroundOrientedSchlieren) return {0.0, 1.0}; // the pattern
  if (scene.mode != ImagingMode::Schlieren) return {0.0, 2.0};
  try {
    // The undisturbed source image's passing share: the background.
    const double background = resolveCutoff(benchInRadians(scene)).passing({0.0, 0.0});
    return {0.0, background > 1e-3 ? 2.0 * background : 1.0};
  } catch (const InvalidInput&) {
    return {0.0, 2.0};
  }
}

std::array<double, 2> irradianceGreyRange(const Scene& scene) {
  Scene light = scene;
  light.sensor = SensorType::Irradiance;
  return greyRange(light);
}

namespace {

void printMedium(std::ostream& os, const MediumSettings& m, const std::string& in) {
  os << in << "DensitySource: " << nameIn(kDensitySourceNames, m.densitySource)
     << (m.densitySource == DensitySource::IdealGas ? " (input arrays 1: pressure, 2: temperature)"
                                                    : " (input array 0)")
     << "\n";
  os << in << "GasConstant: " << m.gasConstant << " J/(kg K)\n";
  os << in << "BackgroundPressure: " << m.backgroundPressure << " Pa\n";
  os << in << "SpeciesCoefficients: "
     << (m.speciesCoefficients.empty() ? "(none)" : m.speciesCoefficients) << "\n";
  os << in << "GladstoneDaleCoefficient: " << m.gladstoneDaleCoefficient
     << (m.gladstoneDaleCoefficient > 0 ? " m^3/kg\n" : " (air at the wavelength)\n");
  os << in << "Wavelength: " << m.wavelength << " m\n";
  os << in << "Gradient: " << nameIn(kGradientNames, m.gradient) << "\n";
  os << in << "Upsampling: " << m.upsampling << "\n";
  os << in << "ReconstructionSpacing: " << m.reconstruction.spacing
     << (m.reconstruction.spacing > 0 ? " (dataset units)\n" : " (the data's own cell size)\n");
  os << in << "SolidBodies: " << nameIn(kSolidBodiesNames, m.reconstruction.solidBodies) << "\n";
}

void printNumerics(std::ostream& os, const Scene& scene, const std::string& in) {
  const CustomNumerics& n = scene.custom;
  os << in << "Sampling: " << nameIn(kSamplingNames, scene.sampling) << "\n";
  os << in << "Accuracy: " << nameIn(kAccuracyNames, scene.accuracy);
  if (scene.accuracy != Accuracy::Custom) {
    // The preset's numbers as the core sets them (a cell of 1: steps in cells).
    ShadowgraphConfig preset;
    SchlierenSetup bench;
    applyAccuracy(scene.accuracy, 1.0, preset, &bench);
    const auto plural = [](double v) { return v == 1 ? "" : "s"; };
    os << " (tolerance " << preset.trace.tolerance << " rad, first step " << preset.trace.stepSize
       << " cell" << plural(preset.trace.stepSize) << ", longest " << preset.trace.longestStep
       << " cell" << plural(preset.trace.longestStep) << ", beam subdivision "
       << preset.beamSubdivision << ", " << bench.source.samples << " source samples)";
    if (preset.refinement.mode == BeamRefinementMode::Adaptive)
      os << ", beams refined adaptively to " << preset.refinement.tolerance << " within "
         << preset.refinement.maxLevels << " level" << plural(preset.refinement.maxLevels);
  }
  os << "\n";
  os << in << "BeamSubdivision: " << n.beamSubdivision << "\n";
  os << in << "StepSize: " << n.stepSize << " cells\n";
  os << in << "StepTolerance: " << n.stepTolerance << " rad\n";
  os << in << "LongestStep: " << n.longestStep << " cells\n";
  os << in << "Integrator: " << nameIn(kIntegratorNames, n.integrator) << "\n";
  os << in << "BFEC: " << (n.bfec ? "On" : "Off") << "\n";
  os << in << "SourceSamples: " << n.sourceSamples << "\n";
  os << in << "BeamRefinement: " << nameIn(kRefinementNames, n.refinement.mode) << "\n";
  os << in << "RefinementTolerance: " << n.refinement.tolerance << "\n";
  os << in << "MaxRefinementLevels: " << n.refinement.maxLevels << "\n";
  os << in << "StepBudget: " << scene.stepBudget << " ray steps\n";
}

void printSensor(std::ostream& os, const Scene& scene, const std::string& in) {
  const SensorSettings& c = scene.camera;
  os << in << "Sensor: " << nameIn(kSensorNames, scene.sensor) << "\n";
  os << in << "BitDepth: " << c.bitDepth << " bits\n";
  os << in << "FullWellCapacity: " << c.fullWellCapacity << " electrons\n";
  os << in << "BackgroundLevel: " << c.backgroundLevel << " of full scale\n";
  os << in << "Gamma: " << c.gamma << "\n";
  os << in << "ReadNoise: " << c.readNoise << " electrons RMS\n";
  os << in << "ShotNoise: " << (c.shotNoise ? "On" : "Off") << "\n";
  os << in << "NoiseSeed: " << c.noiseSeed << "\n";
  os << in << "FillFactor: " << c.fillFactor << "\n";
}

void printBench(std::ostream& os, const Scene& scene, const std::string& in) {
  const SchlierenSetup& b = scene.bench;
  os << in << "FocalLength: " << b.lens.focalLength << " m\n";
  os << in << "CutoffShape: " << cutoffName(b.cutoff.shape) << "\n";
  os << in << "KnifeEdgeAngle: " << scene.knifeEdgeAngle << " deg\n";
  os << in << "Cutoff: " << b.cutoff.blockedFraction << "\n";
  os << in << "StopDiameter: " << b.cutoff.outerDiameter << " m\n";
  os << in << "StopInnerDiameter: " << b.cutoff.innerDiameter << " m\n";
  os << in << "GradedWidth: " << b.cutoff.gradedWidth << " m\n";
  os << in << "ColourWheelRadius: " << b.cutoff.colourWheelRadius << " m\n";
  os << in << "SourceShape: " << nameIn(kSourceShapeNames, b.source.shape) << "\n";
  os << in << "SourceSize: " << b.source.size << " m\n";
  os << in << "SourceModel: " << nameIn(kSourceModelNames, b.source.model) << "\n";
  os << in << "SourceDirections: " << nameIn(kSourceDirectionsNames, b.source.directions) << "\n";
  os << in << "LensModel: " << nameIn(kLensModelNames, b.lens.model) << "\n";
  os << in << "LensDistance: " << b.lens.distance << " m\n";
  os << in << "LensRadius1: " << b.lens.radius1 << " m\n";
  os << in << "LensRadius2: " << b.lens.radius2 << " m\n";
  os << in << "LensThickness: " << b.lens.thickness << " m\n";
  os << in << "GlassIndex: " << b.lens.glassIndex << "\n";
  os << in << "LensAperture: " << b.lens.aperture << " m\n";
}

} // namespace

const char* modeName(ImagingMode mode) {
  return nameIn(kModeNames, mode);
}

const char* solidBodiesName(SolidBodies rule) {
  return nameIn(kSolidBodiesNames, rule);
}

void printScene(std::ostream& os, const Scene& scene, const std::string& in) {
  printMedium(os, scene.medium, in);
  os << in << "Mode: " << nameIn(kModeNames, scene.mode) << "\n";
  os << in << "ReferenceTilt: " << scene.referenceTilt[0] << " " << scene.referenceTilt[1]
     << " rad\n";
  const BackgroundPattern& p = scene.bos.pattern;
  os << in << "BackgroundDistance: " << scene.bos.backgroundDistance << " m\n";
  os << in << "BackgroundImage: "
     << (scene.backgroundImage.empty() ? "(none: random dots)" : scene.backgroundImage) << "\n";
  os << in << "DotSize: " << p.dotSize;
  if (p.dotSize > 0)
    os << " m\n";
  else
    os << " (" << kDefaultDotPixels << " pixels)\n";
  os << in << "DotDensity: " << p.dotDensity << "\n";
  os << in << "PatternSeed: " << p.seed << "\n";
  os << in << "ViewAxis: " << nameIn(kViewAxisNames, scene.viewAxis) << "\n";
  os << in << "ImageResolution: " << scene.imageResolution[0] << " " << scene.imageResolution[1]
     << "\n";
  os << in << "ScreenDistance: " << scene.screenDistance << " m\n";
  os << in << "LengthScale: " << scene.lengthScale << " m per dataset unit\n";
  const std::array<double, 4>& w = scene.imageWindow;
  os << in << "ImageWindow: " << w[0] << " " << w[1] << " " << w[2] << " " << w[3]
     << (!windowIsSet(w) ? " (the volume's projection)\n" : " dataset units\n");
  os << in << "FilmPlane: " << nameIn(kFilmPlaneNames, scene.filmPlane) << "\n";
  printSensor(os, scene, in);
  printNumerics(os, scene, in);
  printBench(os, scene, in);
}

} // namespace schlieren
