#include "schlieren/Imager.h"

#include "schlieren/Memory.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace schlieren {

double ShadowgraphConfig::estimatedBytes(double launchU, double launchV) const {
  const double sub = beamSubdivision, margin = 2.0 * apertureMargin;
  const double lu = launchU > 0 ? launchU : double(width) + margin;
  const double lv = launchV > 0 ? launchV : double(height) + margin;
  const double verts = lu * sub * (lv * sub / 0.866);
  // Per vertex: mesh (16), ray batch (61), detected point and fate (17); two
  // beams per vertex: indices (12), power and flag (9), band bins (4 or more).
  const double perVertex = 16 + 61 + 17 + 2 * (12 + 9 + 6);
  const double pixels = double(width) * double(height);
  // Framebuffer and image (16), source map rays and outputs (61 + 24).
  const double perPixel = 16 + (sourceMap ? 85 : 0);
  return verts * perVertex + pixels * perPixel;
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
  l.focusPlane = f.focusPlane;
  l.sourcePlane = f.startPlane;
  const double mu = cfg.apertureMargin * l.spacing[0], mv = cfg.apertureMargin * l.spacing[1];
  l.lightDiameter =
      std::hypot(l.window[2] - l.window[0] + 2 * mu, l.window[3] - l.window[1] + 2 * mv);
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
  const double mu = marginPixels * l.spacing[0], mv = marginPixels * l.spacing[1];
  return {r[0] - mu, r[1] - mv, r[2] + mu, r[3] + mv};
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
    s << "image resolution " << width << " x " << height << " is outside 1 .. 65536 per side";
  else if (beamSubdivision < 1 || beamSubdivision > 64)
    s << "beam subdivision must be 1 .. 64, got " << beamSubdivision;
  else if (!std::isfinite(screenDistance))
    s << "screen distance must be finite, got " << screenDistance;
  else if (!std::isfinite(apertureMargin) || apertureMargin < 0)
    s << "aperture margin must be finite and >= 0, got " << apertureMargin;
  else if (!(std::isnan(maxDisplacement) || maxDisplacement >= 0))
    s << "largest displacement must be NaN (from the medium) or >= 0, got " << maxDisplacement;
  else if (!(fillFactor > 0 && fillFactor <= 1))
    s << "fill factor must be > 0 and <= 1, got " << fillFactor;
  else if (!(std::isfinite(window[0]) && std::isfinite(window[1]) && std::isfinite(window[2]) &&
             std::isfinite(window[3])))
    s << "image window must be finite";
  if (!s.str().empty()) throw InvalidInput(s.str());
  trace.validate();
  s << "image resolution " << width << " x " << height << " with beam subdivision "
    << beamSubdivision;
  checkMemory(estimatedBytes(), s.str());
}

} // namespace schlieren
