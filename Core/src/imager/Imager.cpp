#include "schlieren/imager/Imager.h"
#include "support/Describe.h"

#include "schlieren/support/Memory.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace schlieren {

namespace {

// The beam mesh makePlan builds over `film` plus the aperture margin.
BeamMeshSize meshOver(const ShadowgraphConfig& c, const std::array<double, 4>& film) {
  const double du = (film[2] - film[0]) / c.width, dv = (film[3] - film[1]) / c.height;
  const double m = c.apertureMargin * std::min(du, dv); // see launchWindow
  return beamMeshSize(film[0] - m, film[1] - m, film[2] + m, film[3] + m,
                      std::min(du, dv) / c.beamSubdivision);
}

constexpr double kMinPixelSize = 1e-100, kMaxPixelSize = 1e100; // m

bool windowSet(const std::array<double, 4>& w) {
  return w[2] > w[0] && w[3] > w[1];
}

std::string resolutionText(const ShadowgraphConfig& c) {
  std::ostringstream s;
  s << "image resolution (ImageResolution) " << c.width << " x " << c.height
    << " with beam subdivision (BeamSubdivision) " << c.beamSubdivision;
  return s.str();
}

// What sets the beam mesh's size, for memory messages.
std::string filmText(const ShadowgraphConfig& c, const std::array<double, 4>& film) {
  std::ostringstream s;
  s << resolutionText(c) << " over a film of " << film[2] - film[0] << " x " << film[3] - film[1]
    << " m (pixels " << (film[2] - film[0]) / c.width << " x " << (film[3] - film[1]) / c.height
    << " m: the beam mesh's edge follows the smaller side, so thin pixels make a fine mesh)";
  return s.str();
}

// Per vertex: mesh (16), ray batches (61 each), film and cutoff points and
// fate (33), the source map's values there (24) unless traced; per beam:
// indices (12), area and power (16), band bins (4 or more).
double meshBytes(const ShadowgraphConfig& c, const BeamMeshSize& mesh) {
  const double map = c.sourceMap && !c.sourceMapTraced ? 24 : 0;
  const double rays = 61.0 * std::max(1, c.heldRayBatches);
  return mesh.vertices() * (16 + rays + 33 + map) + mesh.triangles() * 32;
}

} // namespace

double ShadowgraphConfig::estimatedBytes(const std::array<double, 4>& film) const {
  const double pixels = double(width) * double(height);
  // Framebuffer and image (16), source map outputs (24) and its pixel-centre
  // rays (61) or a pixel flag (1).
  const double perPixel = 16 + (sourceMap ? 24 + (sourceMapTraced ? 61 : 1) : 0);
  return meshBytes(*this, meshOver(*this, film)) + pixels * perPixel;
}

double ShadowgraphConfig::estimatedBytes() const {
  if (windowSet(window)) return estimatedBytes(window);
  return estimatedBytes({0.0, 0.0, double(width), double(height)}); // square pixels
}

ImageLayout imageLayout(const Box& box, const ShadowgraphConfig& cfg) {
  if (cfg.axis < 0 || cfg.axis > 2 || cfg.width < 1 || cfg.height < 1)
    throw InvalidInput("no image layout for view axis " + std::to_string(cfg.axis) + " at " +
                       std::to_string(cfg.width) + " x " + std::to_string(cfg.height) + " pixels");
  const detail::ViewFrame f = detail::viewFrame(box, cfg);
  ImageLayout l;
  l.axes = f.uv;
  l.axis = f.axis;
  l.window = cfg.window;
  if (!(l.window[2] > l.window[0] && l.window[3] > l.window[1]))
    l.window = {box.lo[f.uv[0]], box.lo[f.uv[1]], box.hi[f.uv[0]], box.hi[f.uv[1]]};
  l.spacing = {(l.window[2] - l.window[0]) / cfg.width, (l.window[3] - l.window[1]) / cfg.height};
  if (!(l.spacing[0] > 0 && l.spacing[1] > 0)) throw InvalidInput("the image window has zero size");
  l.origin = {l.window[0] + 0.5 * l.spacing[0], l.window[1] + 0.5 * l.spacing[1]};
  l.pixels = {cfg.width, cfg.height};
  l.focusPlane = f.focusPlane;
  l.sourcePlane = f.startPlane;
  const double m = cfg.apertureMargin * std::min(l.spacing[0], l.spacing[1]);
  l.lightDiameter =
      std::hypot(l.window[2] - l.window[0] + 2 * m, l.window[3] - l.window[1] + 2 * m);
  return l;
}

double displacementBound(double deflection, double depth, double screenDistance) {
  if (!(deflection >= 0 && deflection < 0.25) || !std::isfinite(depth) ||
      !std::isfinite(screenDistance))
    return INFINITY;
  // The unit direction turns by at most |grad n| / n per metre of path, and a
  // path deflected by under 0.27 rad is at most 1.04 times longer than along
  // the axis: 1.1 covers it. The slope is tan, not sin, of the angle.
  const double s = 1.1 * deflection, slope = s / std::sqrt(1.0 - s * s);
  return slope * (depth + std::fabs(screenDistance - 0.5 * depth));
}

std::array<double, 4> launchWindow(const Box& box, const ImageLayout& l, double displacement,
                                   double marginPixels) {
  const int u = l.axes[0], v = l.axes[1];
  std::array<double, 4> r = l.window;
  // The medium's projection within `displacement` of the window: light from
  // there can be bent into it.
  const double d = std::isnan(displacement) ? INFINITY : displacement;
  const double lo[2] = {std::max(box.lo[u], l.window[0] - d), std::max(box.lo[v], l.window[1] - d)};
  const double hi[2] = {std::min(box.hi[u], l.window[2] + d), std::min(box.hi[v], l.window[3] + d)};
  if (lo[0] < hi[0] && lo[1] < hi[1]) {
    r = {std::min(r[0], lo[0]), std::min(r[1], lo[1]), std::max(r[2], hi[0]),
         std::max(r[3], hi[1])};
  }
  // In the smaller pixel side, the beam mesh's scale: on thin pixels the long
  // side's margin would launch several films' worth of light beside the film.
  const double m = marginPixels * std::min(l.spacing[0], l.spacing[1]);
  return {r[0] - m, r[1] - m, r[2] + m, r[3] + m};
}

void checkLensFits(const SchlierenLens& lens, const Box& box, const ShadowgraphConfig& cfg) {
  const ImageLayout layout = imageLayout(box, cfg);
  lens.checkPlacement(0.5 * std::fabs(box.hi[layout.axis] - box.lo[layout.axis]));
  lens.checkCoverage(layout.lightDiameter);
}

void ShadowgraphConfig::validate() const {
  std::ostringstream s;
  if (axis < 0 || axis > 2)
    s << "view axis must be 0 (x), 1 (y) or 2 (z), got " << axis;
  else if (width < 1 || height < 1 || width > 65536 || height > 65536)
    s << "image resolution (ImageResolution) " << width << " x " << height
      << " is outside 1 .. 65536 per side";
  else if (beamSubdivision < 1 || beamSubdivision > 64)
    s << "beam subdivision (BeamSubdivision) must be 1 .. 64, got " << beamSubdivision;
  else if (!std::isfinite(screenDistance))
    s << "screen distance (ScreenDistance) must be finite, got "
      << detail::formatValue(screenDistance);
  else if (!std::isfinite(apertureMargin) || apertureMargin < 0 || apertureMargin > 64)
    s << "aperture margin must be finite and within 0 .. 64 pixels, got " << apertureMargin;
  else if (!(std::isnan(maxDisplacement) || maxDisplacement >= 0))
    s << "largest displacement must be NaN (from the medium) or >= 0, got " << maxDisplacement;
  else if (!(fillFactor > 0 && fillFactor <= 1))
    s << "fill factor (FillFactor) must be > 0 and <= 1, got " << detail::formatValue(fillFactor);
  else if (!(std::isfinite(window[0]) && std::isfinite(window[1]) && std::isfinite(window[2]) &&
             std::isfinite(window[3])))
    s << "image window must be finite";
  else if (!(maxRaySteps > 0))
    s << "the ray-step budget (maxRaySteps) must be positive, got " << maxRaySteps;
  if (!s.str().empty()) throw InvalidInput(s.str());
  trace.validate();
  refinement.validate();
  if (refinement.mode == BeamRefinementMode::Adaptive &&
      double(beamSubdivision) * std::ldexp(1.0, refinement.maxLevels) > kFinestBeamsPerPixel) {
    int most = 0;
    while (double(beamSubdivision) * std::ldexp(1.0, most + 1) <= kFinestBeamsPerPixel)
      ++most;
    std::ostringstream r;
    r << "refinement levels (MaxRefinementLevels) " << refinement.maxLevels
      << " with beam subdivision (BeamSubdivision) " << beamSubdivision
      << " would bisect beams to 1/"
      << double(beamSubdivision) * std::ldexp(1.0, refinement.maxLevels)
      << " of a pixel; beams stop at 1/" << kFinestBeamsPerPixel
      << ", so MaxRefinementLevels must be 0 .. " << most
      << " here: lower MaxRefinementLevels or BeamSubdivision";
    throw InvalidInput(r.str());
  }
  checkMemory(estimatedBytes(),
              windowSet(window) ? filmText(*this, window) : resolutionText(*this));
}

RenderWork estimateWork(const ShadowgraphConfig& c, const std::array<double, 4>& film,
                        const Box& bounds, int directions) {
  RenderWork w;
  w.vertexRays = meshOver(c, film).vertices();
  w.directions = std::max(1, directions);
  w.mapRays = c.sourceMap && c.sourceMapTraced ? double(c.width) * double(c.height) : 0.0;
  w.path = bounds.hi[c.axis] - bounds.lo[c.axis];
  // At least one: a ray costs its launch and landing even through no depth.
  const Vec3 view{c.axis == 0 ? 1.0 : 0.0, c.axis == 1 ? 1.0 : 0.0, c.axis == 2 ? 1.0 : 0.0};
  w.step = c.trace.stepSize * c.trace.stepScale(view); // StepSize in cells along the view
  w.stepsPerRay = std::max(1.0, std::ceil(w.path / w.step));
  return w;
}

void checkRenderBudget(const ShadowgraphConfig& c, const std::array<double, 4>& film,
                       const Box& bounds, int directions) {
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(bounds.lo[a]) && std::isfinite(bounds.hi[a]) &&
          std::isfinite(bounds.hi[a] - bounds.lo[a]) && bounds.hi[a] >= bounds.lo[a])) {
      std::ostringstream s;
      s << "the medium's box along axis " << a << " [" << bounds.lo[a] << ", " << bounds.hi[a]
        << "] is not finite";
      throw InvalidInput(s.str());
    }
  // Beam areas and irradiance are products of two pixel sides: outside these
  // sizes they overflow or underflow a double.
  const double du = (film[2] - film[0]) / c.width, dv = (film[3] - film[1]) / c.height;
  if (!(du >= kMinPixelSize && du <= kMaxPixelSize && dv >= kMinPixelSize && dv <= kMaxPixelSize)) {
    std::ostringstream s;
    s << "the film's pixels are " << du << " x " << dv << " m (" << resolutionText(c);
    if (windowSet(c.window))
      s << " over the image window (ImageWindow) " << c.window[0] << " .. " << c.window[2] << " x "
        << c.window[1] << " .. " << c.window[3] << " m); they must measure " << kMinPixelSize
        << " .. " << kMaxPixelSize
        << " m: set an ImageWindow of a sensible size around the volume, or none";
    else
      s << " over the volume's " << film[2] - film[0] << " x " << film[3] - film[1]
        << " m); they must measure " << kMinPixelSize << " .. " << kMaxPixelSize
        << " m: check the grid's spacing and LengthScale";
    throw InvalidInput(s.str());
  }
  checkMemory(c.estimatedBytes(film), filmText(c, film));
  const RenderWork w = estimateWork(c, film, bounds, directions);
  if (w.steps() <= c.maxRaySteps) return;
  std::ostringstream s;
  s << "the render would take about " << w.steps() << " ray steps, more than its budget of "
    << c.maxRaySteps << " (StepBudget): " << w.vertexRays << " beam-mesh rays ("
    << resolutionText(c) << ") x " << w.directions << " source direction(s) (SourceSamples)";
  if (w.mapRays > 0) s << " + " << w.mapRays << " source-map rays";
  s << ", each about " << w.stepsPerRay << " steps (the volume's depth " << w.path
    << " m along the view over a step of " << w.step
    << " m: StepSize times the cell spacing along the view, which thin cells along it, "
       "anisotropic or not, make small)"
    << " and " << RenderWork::kLaunchSteps << " for its launch and deposit."
    << " Lower ImageResolution, BeamSubdivision or SourceSamples, raise StepSize, resample "
       "the volume to coarser cells along the view, or raise StepBudget if the time is "
       "acceptable";
  throw InvalidInput(s.str());
}

void checkLaunchBudget(const ShadowgraphConfig& c, const std::array<double, 4>& film,
                       const std::array<double, 4>& l, const Box& bounds, int directions) {
  const double du = (film[2] - film[0]) / c.width, dv = (film[3] - film[1]) / c.height;
  const BeamMeshSize mesh =
      beamMeshSize(l[0], l[1], l[2], l[3], std::min(du, dv) / c.beamSubdivision);
  const BeamMeshSize onFilm = meshOver(c, film);
  if (!(mesh.vertices() > onFilm.vertices())) return; // the film's own, checked already
  const RenderWork w = estimateWork(c, film, bounds, directions);
  const double rays = mesh.vertices() * w.directions + w.mapRays;
  const double steps = rays * (w.stepsPerRay + RenderWork::kLaunchSteps);
  const double bytes = c.estimatedBytes(film) + meshBytes(c, mesh) - meshBytes(c, onFilm);
  std::ostringstream what;
  what << "light launched over " << l[2] - l[0] << " x " << l[3] - l[1] << " m ("
       << (l[2] - l[0]) / du << " x " << (l[3] - l[1]) / dv
       << " pixels: wherever the medium can bend light into the image window (ImageWindow) of "
       << film[2] - film[0] << " x " << film[3] - film[1] << " m) at the film's beam size, "
       << mesh.vertices() << " rays with " << resolutionText(c);
  const std::string remedy =
      ": widen ImageWindow (zoom less), or lower ImageResolution or BeamSubdivision";
  try {
    checkMemory(bytes, what.str());
  } catch (const InvalidInput& e) {
    throw InvalidInput(e.what() + remedy);
  }
  if (steps <= c.maxRaySteps) return;
  std::ostringstream s;
  s << what.str() << " would take about " << steps
    << " ray steps, more than the render's budget of " << c.maxRaySteps << " (StepBudget)"
    << remedy;
  throw InvalidInput(s.str());
}

std::uint32_t perRayStepLimit(const ShadowgraphConfig& c, const RenderWork& w) {
  const double share = c.maxRaySteps / std::max(1.0, w.rays());
  const double limit = std::max({1024.0, 64.0 * w.stepsPerRay, share});
  return limit >= double(c.trace.maxSteps) ? c.trace.maxSteps : std::uint32_t(limit);
}

} // namespace schlieren
