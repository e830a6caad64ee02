#pragma once
// Implementation of renderShadowgraph (included by Imager.h).
#include "schlieren/Error.h"
#include "schlieren/Summation.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

namespace schlieren {

namespace detail {

// Maps a sub-task's [0, 1] progress onto [begin, end] of the whole render.
class ProgressSpan : public ProgressObserver {
public:
  ProgressSpan(ProgressObserver* parent, double begin, double end)
      : parent_(parent), begin_(begin), end_(end) {}
  bool report(double f) override {
    return parent_ ? parent_->report(begin_ + f * (end_ - begin_)) : true;
  }
  ProgressObserver* get() { return parent_ ? this : nullptr; }

private:
  ProgressObserver* parent_;
  double begin_, end_;
};

struct ViewFrame {
  int axis;
  double sign;           // +1 or -1: the light's direction along axis
  std::array<int, 2> uv; // world axes of image u, v
  double startPlane;     // where rays start: the entry face of the medium's box
  double exitPlane;      // the exit face
  double focusPlane;     // mid-plane + sign * screen distance

  Vec3 point(double u, double v, double s) const {
    double p[3];
    p[axis] = s, p[uv[0]] = u, p[uv[1]] = v;
    return {p[0], p[1], p[2]};
  }
  Vec3 direction() const {
    double d[3] = {0, 0, 0};
    d[axis] = sign;
    return {d[0], d[1], d[2]};
  }
};

inline ViewFrame viewFrame(const Box& b, const ShadowgraphConfig& c) {
  ViewFrame f;
  f.axis = c.axis;
  f.sign = c.negativeDirection ? -1.0 : 1.0;
  f.uv = imageAxes(c.axis);
  const double lo = b.lo[c.axis], hi = b.hi[c.axis];
  f.startPlane = f.sign > 0 ? lo : hi;
  f.exitPlane = f.sign > 0 ? hi : lo;
  f.focusPlane = 0.5 * (lo + hi) + f.sign * c.screenDistance;
  return f;
}

// Carries a ray straight to the plane `s` along the view axis (forwards or
// backwards: a virtual image when the plane lies inside the medium). False if
// the ray runs parallel to the plane.
inline bool toPlane(const ViewFrame& f, const Ray& r, double s, double nAmbient, Point2& out,
                    double* opl = nullptr) {
  const double wa = r.w[f.axis];
  if (!(std::fabs(wa) > 1e-9)) return false;
  const double t = (s - r.r[f.axis]) / wa;
  out = {r.r[f.uv[0]] + t * r.w[f.uv[0]], r.r[f.uv[1]] + t * r.w[f.uv[1]]};
  if (opl) *opl = r.opl + nAmbient * t;
  return std::isfinite(out.u) && std::isfinite(out.v);
}

} // namespace detail

template <class M, class Optics>
ShadowgraphImage renderShadowgraph(const M& medium, const ShadowgraphConfig& cfg,
                                   ProgressObserver* progress, const Optics& optics) {
  cfg.validate();
  const Box box = medium.bounds();
  const detail::ViewFrame f = detail::viewFrame(box, cfg);
  const double nAmb = medium.ambientIndex();

  ShadowgraphImage img;
  img.width = cfg.width;
  img.height = cfg.height;
  img.axes = f.uv;
  img.planeCoordinate = f.focusPlane;
  std::array<double, 4> win = cfg.window;
  if (!(win[2] > win[0] && win[3] > win[1]))
    win = {box.lo[f.uv[0]], box.lo[f.uv[1]], box.hi[f.uv[0]], box.hi[f.uv[1]]};
  PixelGrid pg;
  pg.width = cfg.width;
  pg.height = cfg.height;
  pg.u0 = win[0];
  pg.v0 = win[1];
  pg.du = (win[2] - win[0]) / cfg.width;
  pg.dv = (win[3] - win[1]) / cfg.height;
  img.spacing = {pg.du, pg.dv};
  img.origin = {pg.u0 + 0.5 * pg.du, pg.v0 + 0.5 * pg.dv};
  if (!(pg.du > 0 && pg.dv > 0)) throw InvalidInput("the image window has zero size");

  // Beams over the window plus a margin of undisturbed light.
  const double mu = cfg.apertureMargin * pg.du, mv = cfg.apertureMargin * pg.dv;
  const BeamMesh mesh = makeBeamMesh(win[0] - mu, win[1] - mv, win[2] + mu, win[3] + mv,
                                     std::min(pg.du, pg.dv) / cfg.beamSubdivision);
  img.vertices = mesh.vertexCount();
  img.beams = mesh.triangles.size();

  const Vec3 dir = f.direction();
  RayBatch rays;
  rays.resize(mesh.vertexCount());
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i)
    rays.set(i, Ray{f.point(mesh.u[i], mesh.v[i], f.startPlane), dir, 0.0});
  detail::ProgressSpan traceProgress(progress, 0.0, cfg.sourceMap ? 0.85 : 0.95);
  img.vertexRays = traceBatch(medium, cfg.trace, rays, cfg.execution, traceProgress.get());
  if (img.vertexRays.cancelled) {
    img.cancelled = true;
    return img;
  }

  // Each vertex through the optics to the focus plane; 0 ok, 1 blocked, 2 failed.
  std::vector<Point2> det(mesh.vertexCount());
  std::vector<std::uint8_t> fate(mesh.vertexCount());
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    Ray r = rays.get(i);
    if (rays.status[i] != RayStatus::Exited) {
      fate[i] = 2;
    } else if (!optics.apply(r)) {
      fate[i] = 1;
    } else {
      fate[i] = detail::toPlane(f, r, f.focusPlane, nAmb, det[i]) ? 0 : 2;
    }
  }

  // Power and bookkeeping per beam; what lands off the film is measured by
  // clipping against the film rectangle, independently of the pixel deposits.
  const std::size_t nt = mesh.triangles.size();
  std::vector<double> power(nt, 0.0);
  std::vector<std::uint8_t> live(nt, 0);
  CompensatedSum source, failed, blocked, outside, sensed;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& q = mesh.triangles[t];
    const double p = mesh.area(t); // I_src = 1
    source.add(p);
    const int worst = std::max({fate[q[0]], fate[q[1]], fate[q[2]]});
    if (worst == 2) {
      failed.add(p);
    } else if (worst == 1) {
      blocked.add(p);
    } else {
      power[t] = p;
      live[t] = 1;
      const double signedA = signedArea(det[q[0]], det[q[1]], det[q[2]]);
      const double a = std::fabs(signedA);
      // Source and film share the (u, v) axes and every source beam is
      // counter-clockwise, so a clockwise beam on the film has folded over.
      if (signedA < 0) ++img.foldedBeams;
      const double inside = a > 0 ? std::min(1.0, overlapArea(det[q[0]], det[q[1]], det[q[2]],
                                                              win[0], win[1], win[2], win[3]) /
                                                      a)
                                  : 1.0;
      outside.add(p * (1.0 - inside));
    }
  }

  // Rasterise in bands of pixel rows: each band adds its beams in beam order, so
  // every pixel sums the same terms in the same order for any thread count.
  constexpr int kBand = 8;
  const int bands = (cfg.height + kBand - 1) / kBand;
  std::vector<std::vector<std::uint32_t>> binned(static_cast<std::size_t>(bands));
  for (std::size_t t = 0; t < nt; ++t) {
    if (!live[t]) continue;
    const auto& q = mesh.triangles[t];
    const double vmin = std::min({det[q[0]].v, det[q[1]].v, det[q[2]].v});
    const double vmax = std::max({det[q[0]].v, det[q[1]].v, det[q[2]].v});
    const double b0 = std::floor((vmin - pg.v0) / pg.dv / kBand);
    const double b1 = std::floor((vmax - pg.v0) / pg.dv / kBand);
    if (b1 < 0 || b0 >= bands) continue;
    for (int b = int(std::max(0.0, b0)); b <= int(std::min(double(bands - 1), b1)); ++b)
      binned[std::size_t(b)].push_back(std::uint32_t(t));
  }
  std::vector<double> fb(std::size_t(cfg.width) * std::size_t(cfg.height), 0.0);
  const double degenerate = 1e-14 * pg.du * pg.dv;
  auto rasterBand = [&](int b) {
    const int r0 = b * kBand, r1 = std::min(cfg.height, r0 + kBand);
    for (std::uint32_t t : binned[std::size_t(b)]) {
      const auto& q = mesh.triangles[t];
      if (cfg.sampling == Sampling::Box)
        depositBox(pg, det[q[0]], det[q[1]], det[q[2]], power[t], fb.data(), r0, r1, degenerate);
      else
        depositImpulse(pg, det[q[0]], det[q[1]], det[q[2]], power[t], fb.data(), r0, r1);
    }
  };
  if (cfg.execution.serial || cfg.execution.threads == 1) {
    for (int b = 0; b < bands; ++b)
      rasterBand(b);
  } else {
    tbb::task_arena arena(cfg.execution.threads > 0 ? cfg.execution.threads
                                                    : tbb::task_arena::automatic);
    arena.execute([&] { tbb::parallel_for(0, bands, rasterBand); });
  }
  const double pixelArea = pg.du * pg.dv;
  img.irradiance.resize(fb.size());
  for (std::size_t k = 0; k < fb.size(); ++k) {
    sensed.add(fb[k]);
    img.irradiance[k] = fb[k] / pixelArea;
  }
  img.power = {source.value(), sensed.value(), outside.value(), blocked.value(), failed.value()};
  if (progress && !progress->report(cfg.sourceMap ? 0.9 : 1.0)) {
    img.cancelled = true;
    return img;
  }

  if (cfg.sourceMap) {
    // One ray per pixel centre: deflection angles and optical path difference
    // to the exit plane, against ambient light over the same planes.
    RayBatch map;
    map.resize(fb.size());
    for (int j = 0; j < cfg.height; ++j)
      for (int i = 0; i < cfg.width; ++i)
        map.set(std::size_t(j) * std::size_t(cfg.width) + std::size_t(i),
                Ray{f.point(img.origin[0] + i * pg.du, img.origin[1] + j * pg.dv, f.startPlane),
                    dir, 0.0});
    detail::ProgressSpan mapProgress(progress, 0.9, 1.0);
    const BatchStats ms = traceBatch(medium, cfg.trace, map, cfg.execution, mapProgress.get());
    if (ms.cancelled) {
      img.cancelled = true;
      return img;
    }
    const double reference = nAmb * std::fabs(f.exitPlane - f.startPlane);
    img.deflection.assign(2 * fb.size(), std::nan(""));
    img.opticalPathDifference.assign(fb.size(), std::nan(""));
    for (std::size_t k = 0; k < fb.size(); ++k) {
      if (map.status[k] != RayStatus::Exited) continue; // stays NaN: no meaningful value
      const Ray r = map.get(k);
      const double along = f.sign * r.w[f.axis];
      img.deflection[2 * k] = std::atan2(r.w[f.uv[0]], along);
      img.deflection[2 * k + 1] = std::atan2(r.w[f.uv[1]], along);
      Point2 ignored;
      double opl;
      if (detail::toPlane(f, r, f.exitPlane, nAmb, ignored, &opl))
        img.opticalPathDifference[k] = opl - reference;
    }
  }
  return img;
}

} // namespace schlieren
