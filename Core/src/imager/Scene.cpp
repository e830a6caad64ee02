#include "schlieren/imager/Scene.h"

#include "schlieren/optics/Cutoff.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"

#include <cmath>
#include <ostream>
#include <sstream>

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
  s << name << " must be in " << lo << " .. " << hi << unit << ", got " << value;
  refuse(s.str());
}
void positive(const char* name, double value, const char* unit) {
  if (std::isfinite(value) && value > 0) return;
  std::ostringstream s;
  s << name << " must be finite and > 0" << unit << ", got " << value;
  refuse(s.str());
}
void finite(const char* name, double value) {
  if (std::isfinite(value)) return;
  std::ostringstream s;
  s << name << " must be finite, got " << value;
  refuse(s.str());
}
// An enumeration stored from an int: its value must be one of `count`.
template <class E> void choice(const char* name, E value, int count, const char* names) {
  const int v = static_cast<int>(value);
  if (v >= 0 && v < count) return;
  std::ostringstream s;
  s << name << " must be one of " << names << ", got " << v;
  refuse(s.str());
}

void validateMedium(const MediumSettings& m) {
  choice("DensitySource", m.densitySource, 2, "0 (Density Array), 1 (Ideal Gas)");
  m.IndexSettings::validate();
  inRange("Upsampling", m.upsampling, 1, kMaxUpsampling);
  choice("Gradient", m.gradient, 3, "0 (Spline Derivative), 1 (Finite Difference), 2 (Spectral)");
}

void validateCustom(const CustomNumerics& c) {
  inRange("StepSize", c.stepSize, kMinStepCells, kMaxStepCells, " cells");
  inRange("BeamSubdivision", c.beamSubdivision, 1, kMaxBeamSubdivision);
  choice("Integrator", c.integrator, 2, "0 (Taylor RK4), 1 (Euler RK4)");
  inRange("SourceSamples", c.sourceSamples, 1, kMaxSourceSamples);
  choice("BeamRefinement", c.refinement.mode, 2, "0 (Uniform), 1 (Adaptive)");
  c.refinement.validate();
}

void validateWindow(const std::array<double, 4>& w) {
  if (w[0] == 0 && w[1] == 0 && w[2] == 0 && w[3] == 0) return; // the volume's projection
  if (std::isfinite(w[0]) && std::isfinite(w[1]) && std::isfinite(w[2]) && std::isfinite(w[3]) &&
      w[2] > w[0] && w[3] > w[1])
    return;
  std::ostringstream s;
  s << "ImageWindow must be all 0 (the volume's projection) or finite u0 v0 u1 v1 with u1 > u0 "
       "and v1 > v0, got "
    << w[0] << " " << w[1] << " " << w[2] << " " << w[3];
  refuse(s.str());
}

void validateBench(const Scene& scene) {
  const SchlierenSetup& b = scene.bench;
  positive("FocalLength", b.lens.focalLength, " m");
  choice("LensModel", b.lens.model, 2, "0 (Ideal), 1 (Thick)");
  positive("LensDistance", b.lens.distance, " m");
  if (!(std::isfinite(b.lens.aperture) && b.lens.aperture >= 0)) {
    std::ostringstream s;
    s << "LensAperture must be finite and >= 0 m (0: unlimited), got " << b.lens.aperture;
    refuse(s.str());
  }
  if (int(b.cutoff.shape) < 0 || int(b.cutoff.shape) >= kCutoffShapeCount) {
    std::ostringstream s;
    s << "CutoffShape must be one of";
    for (int k = 0; k < kCutoffShapeCount; ++k)
      s << (k ? ", " : " ") << k << " (" << cutoffName(k) << ")";
    s << ", got " << int(b.cutoff.shape);
    refuse(s.str());
  }
  finite("KnifeEdgeAngle", scene.knifeEdgeAngle);
  choice("SourceShape", b.source.shape, 2, "0 (Slit), 1 (Circle)");
  positive("SourceSize", b.source.size, " m");
  choice("SourceModel", b.source.model, 2, "0 (Analytic), 1 (Sampled)");
}

} // namespace

SchlierenSetup Scene::defaultBench() {
  SchlierenSetup bench;
  bench.cutoff.outerDiameter = 2.0 * bench.source.size;
  bench.cutoff.innerDiameter = 1.5 * bench.source.size;
  return bench;
}

void validateScene(const Scene& scene) {
  validateMedium(scene.medium);
  choice("Mode", scene.mode, kImagingModeCount,
         "0 (Shadowgraph), 1 (Schlieren), 2 (Interferometry), 3 (Background Oriented Schlieren)");
  inRange("ViewAxis", scene.viewAxis, 0, 5);
  for (int side : scene.imageResolution) {
    if (side < 1 || side > kMaxImageSide) {
      std::ostringstream s;
      s << "ImageResolution must be 1 .. " << kMaxImageSide << " pixels per side, got "
        << scene.imageResolution[0] << " x " << scene.imageResolution[1];
      refuse(s.str());
    }
  }
  finite("ScreenDistance", scene.screenDistance);
  positive("LengthScale", scene.lengthScale, " m per dataset unit");
  validateWindow(scene.imageWindow);
  choice("FilmPlane", scene.filmPlane, 2, "0 (Focus Plane), 1 (XY Plane)");
  choice("Sensor", scene.sensor, 2, "0 (Irradiance), 1 (Camera)");
  if (scene.sensor == SensorType::Camera) scene.camera.validate();
  choice("Sampling", scene.sampling, 2, "0 (Box), 1 (Impulse)");
  choice("Accuracy", scene.accuracy, 4, "0 (Draft), 1 (Standard), 2 (Reference), 3 (Custom)");
  if (scene.accuracy == Accuracy::Custom) validateCustom(scene.custom);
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

ShadowgraphConfig viewConfig(const Scene& scene, const std::array<double, 3>& centre) {
  ShadowgraphConfig c;
  c.axis = scene.viewAxis / 2;
  c.negativeDirection = scene.viewAxis % 2 == 1;
  c.width = scene.imageResolution[0];
  c.height = scene.imageResolution[1];
  c.screenDistance = scene.screenDistance;
  const std::array<double, 4>& w = scene.imageWindow;
  if (!(w[0] == 0 && w[1] == 0 && w[2] == 0 && w[3] == 0) && c.axis >= 0 && c.axis < 3) {
    const std::array<int, 2> uv = imageAxes(c.axis);
    const double ls = scene.lengthScale, cu = centre[std::size_t(uv[0])],
                 cv = centre[std::size_t(uv[1])];
    c.window = {(w[0] - cu) * ls, (w[1] - cv) * ls, (w[2] - cu) * ls, (w[3] - cv) * ls};
  }
  return c;
}

ResolvedScene resolveScene(const Scene& scene, double cellSize,
                           const std::array<double, 3>& centre) {
  validateScene(scene);
  positive("the grid's cell size", cellSize, " m");
  ResolvedScene r;
  r.config = viewConfig(scene, centre);
  ShadowgraphConfig& c = r.config;
  c.sampling = scene.sampling;
  if (scene.sensor == SensorType::Camera) c.fillFactor = scene.camera.fillFactor;
  r.bench = scene.bench;
  r.bench.cutoff.angle = scene.knifeEdgeAngle * kDegree;
  r.interferometer = {scene.medium.wavelength, scene.referenceTilt};
  r.bos = scene.bos;
  if (scene.accuracy == Accuracy::Custom) {
    const CustomNumerics& n = scene.custom;
    c.beamSubdivision = n.beamSubdivision;
    c.trace.system = n.integrator;
    c.trace.scheme = StepScheme::RK4;
    c.trace.bfec = n.bfec;
    c.trace.stepSize = n.stepSize * cellSize;
    c.trace.tolerance = 0.0;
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
  SchlierenSetup bench = scene.bench;
  bench.cutoff.angle = scene.knifeEdgeAngle * kDegree;
  try {
    // The undisturbed source image's passing share: the background.
    const double background = resolveCutoff(bench).passing({0.0, 0.0});
    return {0.0, background > 1e-3 ? 2.0 * background : 1.0};
  } catch (const InvalidInput&) {
    return {0.0, 2.0};
  }
}

const char* viewAxisName(int viewAxis) {
  static const char* const names[] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  return viewAxis >= 0 && viewAxis < 6 ? names[viewAxis] : "unknown";
}

const char* accuracyName(Accuracy accuracy) {
  static const char* const names[] = {"Draft", "Standard", "Reference", "Custom"};
  const int k = static_cast<int>(accuracy);
  return k >= 0 && k < 4 ? names[k] : "unknown";
}

const char* gradientName(GradientMethod method) {
  static const char* const names[] = {"Spline Derivative", "Finite Difference", "Spectral"};
  const int k = static_cast<int>(method);
  return k >= 0 && k < 3 ? names[k] : "unknown";
}

const char* sensorName(SensorType sensor) {
  return sensor == SensorType::Camera
             ? "Camera"
             : (sensor == SensorType::Irradiance ? "Irradiance" : "unknown");
}

const char* modeName(ImagingMode mode) {
  static const char* const names[] = {"Shadowgraph", "Schlieren", "Interferometry",
                                      "Background Oriented Schlieren"};
  const int k = static_cast<int>(mode);
  return k >= 0 && k < kImagingModeCount ? names[k] : "unknown";
}

const char* filmPlaneName(FilmPlane placement) {
  return placement == FilmPlane::XY
             ? "XY Plane"
             : (placement == FilmPlane::FocusPlane ? "Focus Plane" : "unknown");
}

namespace {

void printMedium(std::ostream& os, const MediumSettings& m, const std::string& in) {
  os << in << "DensitySource: "
     << (m.densitySource == DensitySource::IdealGas
             ? "Ideal Gas (input arrays 1: pressure, 2: temperature)"
             : "Density Array (input array 0)")
     << "\n";
  os << in << "GasConstant: " << m.gasConstant << " J/(kg K)\n";
  os << in << "BackgroundPressure: " << m.backgroundPressure << " Pa\n";
  os << in << "SpeciesCoefficients: "
     << (m.speciesCoefficients.empty() ? "(none)" : m.speciesCoefficients) << "\n";
  os << in << "GladstoneDaleCoefficient: " << m.gladstoneDaleCoefficient
     << (m.gladstoneDaleCoefficient > 0 ? " m^3/kg\n" : " (air at the wavelength)\n");
  os << in << "Wavelength: " << m.wavelength << " m\n";
  os << in << "Gradient: " << gradientName(m.gradient) << "\n";
  os << in << "Upsampling: " << m.upsampling << "\n";
}

void printNumerics(std::ostream& os, const Scene& scene, const std::string& in) {
  const CustomNumerics& n = scene.custom;
  os << in << "Sampling: " << (scene.sampling == Sampling::Impulse ? "Impulse" : "Box") << "\n";
  os << in << "Accuracy: " << accuracyName(scene.accuracy);
  if (scene.accuracy != Accuracy::Custom) {
    // The preset's numbers as the core sets them (a cell of 1: steps in cells).
    ShadowgraphConfig preset;
    SchlierenSetup bench;
    applyAccuracy(scene.accuracy, 1.0, preset, &bench);
    const auto plural = [](double v) { return v == 1 ? "" : "s"; };
    os << " (tolerance " << preset.trace.tolerance << " rad, first and largest step "
       << preset.trace.stepSize << " cell" << plural(preset.trace.stepSize) << ", beam subdivision "
       << preset.beamSubdivision << ", " << bench.source.samples << " source samples)";
    if (preset.refinement.mode == BeamRefinementMode::Adaptive)
      os << ", beams refined adaptively to " << preset.refinement.tolerance << " within "
         << preset.refinement.maxLevels << " level" << plural(preset.refinement.maxLevels);
  }
  os << "\n";
  os << in << "BeamSubdivision: " << n.beamSubdivision << "\n";
  os << in << "StepSize: " << n.stepSize << " cells\n";
  os << in
     << "Integrator: " << (n.integrator == RaySystem::OpticalVector ? "Euler RK4" : "Taylor RK4")
     << "\n";
  os << in << "BFEC: " << (n.bfec ? "On" : "Off") << "\n";
  os << in << "SourceSamples: " << n.sourceSamples << "\n";
  os << in << "BeamRefinement: "
     << (n.refinement.mode == BeamRefinementMode::Adaptive ? "Adaptive" : "Uniform") << "\n";
  os << in << "RefinementTolerance: " << n.refinement.tolerance << "\n";
  os << in << "MaxRefinementLevels: " << n.refinement.maxLevels << "\n";
}

void printSensor(std::ostream& os, const Scene& scene, const std::string& in) {
  const SensorSettings& c = scene.camera;
  os << in << "Sensor: " << sensorName(scene.sensor) << "\n";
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
  os << in << "SourceShape: " << (b.source.shape == SourceShape::Circle ? "Circle" : "Slit")
     << "\n";
  os << in << "SourceSize: " << b.source.size << " m\n";
  os << in << "SourceModel: " << (b.source.model == SourceModel::Sampled ? "Sampled" : "Analytic")
     << "\n";
  os << in << "LensModel: " << (b.lens.model == LensModel::Thick ? "Thick" : "Ideal") << "\n";
  os << in << "LensDistance: " << b.lens.distance << " m\n";
  os << in << "LensRadius1: " << b.lens.radius1 << " m\n";
  os << in << "LensRadius2: " << b.lens.radius2 << " m\n";
  os << in << "LensThickness: " << b.lens.thickness << " m\n";
  os << in << "GlassIndex: " << b.lens.glassIndex << "\n";
  os << in << "LensAperture: " << b.lens.aperture << " m\n";
}

} // namespace

void printScene(std::ostream& os, const Scene& scene, const std::string& in) {
  printMedium(os, scene.medium, in);
  os << in << "Mode: " << modeName(scene.mode) << "\n";
  os << in << "ReferenceTilt: " << scene.referenceTilt[0] << " " << scene.referenceTilt[1]
     << " rad\n";
  const BackgroundPattern& p = scene.bos.pattern;
  os << in << "BackgroundDistance: " << scene.bos.backgroundDistance << " m\n";
  os << in << "BackgroundImage: "
     << (scene.backgroundImage.empty() ? "(none: random dots)" : scene.backgroundImage) << "\n";
  os << in << "DotSize: " << p.dotSize << (p.dotSize > 0 ? " m\n" : " (3 pixels)\n");
  os << in << "DotDensity: " << p.dotDensity << "\n";
  os << in << "PatternSeed: " << p.seed << "\n";
  os << in << "ViewAxis: " << viewAxisName(scene.viewAxis) << "\n";
  os << in << "ImageResolution: " << scene.imageResolution[0] << " " << scene.imageResolution[1]
     << "\n";
  os << in << "ScreenDistance: " << scene.screenDistance << " m\n";
  os << in << "LengthScale: " << scene.lengthScale << " m per dataset unit\n";
  const std::array<double, 4>& w = scene.imageWindow;
  os << in << "ImageWindow: " << w[0] << " " << w[1] << " " << w[2] << " " << w[3]
     << (w[0] == 0 && w[1] == 0 && w[2] == 0 && w[3] == 0 ? " (the volume's projection)\n"
                                                          : " dataset units\n");
  os << in << "FilmPlane: " << filmPlaneName(scene.filmPlane) << "\n";
  printSensor(os, scene, in);
  printNumerics(os, scene, in);
  printBench(os, scene, in);
}

} // namespace schlieren
