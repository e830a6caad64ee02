#pragma once
// Implementation of renderShadowgraph (included by Imager.h).
#include "schlieren/Error.h"
#include "schlieren/Memory.h"
#include "schlieren/Summation.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>
#include <utility>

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

namespace detail {

// Media that bound their deflection (deflectionBound(axis)) let the launch
// follow the largest displacement (cfg.maxDisplacement NaN); for the others it
// is 0 unless the caller sets it.
template <class M, class = void> struct BoundsDeflection : std::false_type {};
template <class M>
struct BoundsDeflection<M, std::void_t<decltype(std::declval<const M&>().deflectionBound(0))>>
    : std::true_type {};

template <class M> double largestDisplacement(const M& medium, const ShadowgraphConfig& cfg) {
  if (!std::isnan(cfg.maxDisplacement)) return cfg.maxDisplacement;
  if constexpr (BoundsDeflection<M>::value) {
    const Box b = medium.bounds();
    return displacementBound(medium.deflectionBound(cfg.axis),
                             std::fabs(b.hi[cfg.axis] - b.lo[cfg.axis]), cfg.screenDistance);
  } else {
    return 0.0;
  }
}

// Everything a render holds fixed across its passes.
struct RenderPlan {
  ViewFrame frame;
  PixelGrid pixels;
  std::array<double, 4> window;   // film rectangle (u0, v0, u1, v1)
  std::array<double, 4> launched; // the beams' rectangle on the source plane
  BeamMesh mesh;
  std::vector<double> beamArea; // A_src per beam
  double ambient = 1.0;
};

template <class M> RenderPlan makePlan(const M& medium, const ShadowgraphConfig& cfg) {
  cfg.validate();
  RenderPlan plan;
  const Box box = medium.bounds();
  plan.frame = viewFrame(box, cfg);
  plan.ambient = medium.ambientIndex();
  const ImageLayout layout = imageLayout(box, cfg);
  plan.window = layout.window;
  PixelGrid& pg = plan.pixels;
  pg.width = cfg.width;
  pg.height = cfg.height;
  pg.u0 = plan.window[0];
  pg.v0 = plan.window[1];
  pg.du = layout.spacing[0];
  pg.dv = layout.spacing[1];
  pg.fillFactor = cfg.fillFactor;
  // Beams wherever light can land on the film, plus a margin of undisturbed light.
  const std::array<double, 4> l = plan.launched =
      launchWindow(box, layout, largestDisplacement(medium, cfg), cfg.apertureMargin);
  const double lu = (l[2] - l[0]) / pg.du, lv = (l[3] - l[1]) / pg.dv;
  if (lu > cfg.width + 2 * cfg.apertureMargin + 1e-9 * lu ||
      lv > cfg.height + 2 * cfg.apertureMargin + 1e-9 * lv) {
    std::ostringstream what;
    what << "launching light over " << lu << " x " << lv
         << " pixels, wherever it can land in the image window (ImageWindow)";
    checkMemory(cfg.estimatedBytes(lu, lv), what.str());
  }
  plan.mesh = makeBeamMesh(l[0], l[1], l[2], l[3], std::min(pg.du, pg.dv) / cfg.beamSubdivision);
  plan.beamArea.resize(plan.mesh.triangles.size());
  for (std::size_t t = 0; t < plan.beamArea.size(); ++t)
    plan.beamArea[t] = plan.mesh.area(t);
  return plan;
}

// What became of a vertex ray after the medium.
enum class Fate : std::uint8_t { Ok = 0, Blocked = 1, Lost = 2, Failed = 3 };

struct VertexResult {
  std::vector<Point2> film;   // position on the focus plane (image axes)
  std::vector<Point2> cutoff; // position on the cutoff plane (schlieren only)
  std::vector<Fate> fate;
};

struct Budget {
  CompensatedSum source, sensed, outside, blocked, lost, failed;
};

// Traces the beam mesh with all vertices launched along `dir`; returns false if
// cancelled. `classify(ray, index, result)` sets fate, film and cutoff points.
template <class M, class Classify>
bool traceVertices(const M& medium, const ShadowgraphConfig& cfg, const RenderPlan& plan,
                   const Vec3& dir, ProgressObserver* progress, BatchStats& stats,
                   VertexResult& out, const Classify& classify) {
  const BeamMesh& mesh = plan.mesh;
  RayBatch rays;
  rays.resize(mesh.vertexCount());
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i)
    rays.set(i, Ray{plan.frame.point(mesh.u[i], mesh.v[i], plan.frame.startPlane), dir, 0.0});
  const BatchStats st = traceBatch(medium, cfg.trace, rays, cfg.execution, progress);
  stats.steps += st.steps;
  stats.exited += st.exited;
  stats.stepLimit += st.stepLimit;
  stats.nonFinite += st.nonFinite;
  stats.reversed += st.reversed;
  if (st.cancelled) {
    stats.cancelled = true;
    return false;
  }
  out.film.assign(mesh.vertexCount(), Point2{});
  out.cutoff.assign(mesh.vertexCount(), Point2{});
  out.fate.assign(mesh.vertexCount(), Fate::Failed);
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    if (rays.status[i] != RayStatus::Exited) continue;
    Ray r = rays.get(i);
    Fate fate = classify(r, i, out);
    if (fate == Fate::Ok &&
        !toPlane(plan.frame, r, plan.frame.focusPlane, plan.ambient, out.film[i]))
      fate = Fate::Failed;
    out.fate[i] = fate;
  }
  return true;
}

// Deposits one pass of beams: beam t carries weight(t) x passWeight x A_src of
// light; the rest of its share of the pass is blocked. Beams with a vertex
// blocked, lost or failed are excluded whole.
template <class Weight>
void depositPass(const ShadowgraphConfig& cfg, const RenderPlan& plan, const VertexResult& vr,
                 double passWeight, const Weight& weight, std::vector<double>& fb, Budget& budget,
                 std::size_t& folded) {
  const BeamMesh& mesh = plan.mesh;
  const PixelGrid& pg = plan.pixels;
  const std::array<double, 4>& win = plan.window;
  const std::size_t nt = mesh.triangles.size();
  std::vector<double> power(nt, 0.0);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& q = mesh.triangles[t];
    const double p = plan.beamArea[t] * passWeight; // I_src = 1
    budget.source.add(p);
    const Fate worst = std::max({vr.fate[q[0]], vr.fate[q[1]], vr.fate[q[2]]});
    if (worst == Fate::Failed) {
      budget.failed.add(p);
      continue;
    }
    if (worst == Fate::Lost) {
      budget.lost.add(p);
      continue;
    }
    if (worst == Fate::Blocked) {
      budget.blocked.add(p);
      continue;
    }
    const double w = weight(t);
    budget.blocked.add(p * (1.0 - w));
    power[t] = p * w;
    const Point2 &a = vr.film[q[0]], &b = vr.film[q[1]], &c = vr.film[q[2]];
    const double signedA = signedArea(a, b, c), area = std::fabs(signedA);
    // Source and film share the (u, v) axes and every source beam is
    // counter-clockwise, so a clockwise beam on the film has folded over.
    if (signedA < 0) ++folded;
    // What lands off the film is measured by clipping against the film
    // rectangle, independently of the pixel deposits.
    const double inside =
        area > 0 ? std::min(1.0, overlapArea(a, b, c, win[0], win[1], win[2], win[3]) / area) : 1.0;
    budget.outside.add(power[t] * (1.0 - inside));
  }
  // Rasterise in bands of pixel rows: each band adds its beams in beam order, so
  // every pixel sums the same terms in the same order for any thread count.
  constexpr int kBand = 8;
  const int bands = (cfg.height + kBand - 1) / kBand;
  std::vector<std::vector<std::uint32_t>> binned(static_cast<std::size_t>(bands));
  for (std::size_t t = 0; t < nt; ++t) {
    if (!(power[t] > 0)) continue;
    const auto& q = mesh.triangles[t];
    const double vmin = std::min({vr.film[q[0]].v, vr.film[q[1]].v, vr.film[q[2]].v});
    const double vmax = std::max({vr.film[q[0]].v, vr.film[q[1]].v, vr.film[q[2]].v});
    const double b0 = std::floor((vmin - pg.v0) / pg.dv / kBand);
    const double b1 = std::floor((vmax - pg.v0) / pg.dv / kBand);
    if (b1 < 0 || b0 >= bands) continue;
    for (int b = int(std::max(0.0, b0)); b <= int(std::min(double(bands - 1), b1)); ++b)
      binned[std::size_t(b)].push_back(std::uint32_t(t));
  }
  const double degenerate = 1e-14 * pg.du * pg.dv;
  auto rasterBand = [&](int b) {
    const int r0 = b * kBand, r1 = std::min(cfg.height, r0 + kBand);
    for (std::uint32_t t : binned[std::size_t(b)]) {
      const auto& q = mesh.triangles[t];
      const Point2 &a = vr.film[q[0]], &bb = vr.film[q[1]], &c = vr.film[q[2]];
      if (cfg.sampling == Sampling::Box)
        depositBox(pg, a, bb, c, power[t], fb.data(), r0, r1, degenerate);
      else
        depositImpulse(pg, a, bb, c, power[t], fb.data(), r0, r1);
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
}

// Image geometry, irradiance and budget from the accumulated framebuffer.
inline void finishImage(const ShadowgraphConfig& cfg, const RenderPlan& plan,
                        const std::vector<double>& fb, Budget& budget, ShadowgraphImage& img) {
  const PixelGrid& pg = plan.pixels;
  img.width = cfg.width;
  img.height = cfg.height;
  img.axes = plan.frame.uv;
  img.planeCoordinate = plan.frame.focusPlane;
  img.spacing = {pg.du, pg.dv};
  img.origin = {pg.u0 + 0.5 * pg.du, pg.v0 + 0.5 * pg.dv};
  img.vertices = plan.mesh.vertexCount();
  img.beams = plan.mesh.triangles.size();
  img.launched = plan.launched;
  const double pixelArea = pg.du * pg.dv * pg.fillFactor; // the sensitive area
  img.irradiance.resize(fb.size());
  for (std::size_t k = 0; k < fb.size(); ++k) {
    budget.sensed.add(fb[k]);
    img.irradiance[k] = fb[k] / pixelArea;
  }
  img.power = {budget.source.value(),  budget.sensed.value(), budget.outside.value(),
               budget.blocked.value(), budget.failed.value(), budget.lost.value()};
  // Pixels that sense part of their area: what reached the film is the rest
  // of the budget.
  if (pg.fillFactor < 1.0)
    img.power.sensed = img.power.source - img.power.outside - img.power.blocked - img.power.failed -
                       img.power.lost;
}

// One ray per pixel centre: deflection angles and optical path difference to
// the exit plane, against ambient light over the same planes.
template <class M>
bool sourceMap(const M& medium, const ShadowgraphConfig& cfg, const RenderPlan& plan,
               ProgressObserver* progress, ShadowgraphImage& img) {
  const ViewFrame& f = plan.frame;
  const std::size_t n = std::size_t(cfg.width) * std::size_t(cfg.height);
  RayBatch map;
  map.resize(n);
  for (int j = 0; j < cfg.height; ++j)
    for (int i = 0; i < cfg.width; ++i)
      map.set(std::size_t(j) * std::size_t(cfg.width) + std::size_t(i),
              Ray{f.point(img.origin[0] + i * img.spacing[0], img.origin[1] + j * img.spacing[1],
                          f.startPlane),
                  f.direction(), 0.0});
  if (traceBatch(medium, cfg.trace, map, cfg.execution, progress).cancelled) return false;
  const double reference = plan.ambient * std::fabs(f.exitPlane - f.startPlane);
  img.deflection.assign(2 * n, std::nan(""));
  img.opticalPathDifference.assign(n, std::nan(""));
  for (std::size_t k = 0; k < n; ++k) {
    if (map.status[k] != RayStatus::Exited) continue; // stays NaN: no meaningful value
    const Ray r = map.get(k);
    const double along = f.sign * r.w[f.axis];
    img.deflection[2 * k] = std::atan2(r.w[f.uv[0]], along);
    img.deflection[2 * k + 1] = std::atan2(r.w[f.uv[1]], along);
    Point2 ignored;
    double opl;
    if (toPlane(f, r, f.exitPlane, plan.ambient, ignored, &opl))
      img.opticalPathDifference[k] = opl - reference;
  }
  return true;
}

// The common ending of a render: the image from the framebuffer, then the
// source-plane map unless the render was cancelled.
template <class M>
void finish(const M& medium, const ShadowgraphConfig& cfg, const RenderPlan& plan,
            const std::vector<double>& fb, Budget& budget, bool done, ProgressObserver* progress,
            ShadowgraphImage& img) {
  finishImage(cfg, plan, fb, budget, img);
  img.cancelled = !done || (progress && !progress->report(cfg.sourceMap ? 0.9 : 1.0));
  if (!img.cancelled && cfg.sourceMap) {
    ProgressSpan mapProgress(progress, 0.9, 1.0);
    img.cancelled = !sourceMap(medium, cfg, plan, mapProgress.get(), img);
  }
}

// A ray in the schlieren lens frame: z along the light from the mid-plane,
// (x, y) image (u, v) relative to the film window's centre (the lens axis).
inline void lensFrame(const RenderPlan& plan, const Ray& r, Vec3& p, Vec3& d) {
  const ViewFrame& f = plan.frame;
  const double uc = 0.5 * (plan.window[0] + plan.window[2]),
               vc = 0.5 * (plan.window[1] + plan.window[3]);
  const double midPlane = 0.5 * (f.startPlane + f.exitPlane);
  p = {r.r[f.uv[0]] - uc, r.r[f.uv[1]] - vc, f.sign * (r.r[f.axis] - midPlane)};
  d = {r.w[f.uv[0]], r.w[f.uv[1]], f.sign * r.w[f.axis]};
}

} // namespace detail

template <class M, class Optics>
ShadowgraphImage renderShadowgraph(const M& medium, const ShadowgraphConfig& cfg,
                                   ProgressObserver* progress, const Optics& optics) {
  const detail::RenderPlan plan = detail::makePlan(medium, cfg);
  ShadowgraphImage img;
  detail::Budget budget;
  detail::VertexResult vr;
  detail::ProgressSpan traceProgress(progress, 0.0, cfg.sourceMap ? 0.85 : 0.95);
  const bool done =
      detail::traceVertices(medium, cfg, plan, plan.frame.direction(), traceProgress.get(),
                            img.vertexRays, vr, [&](Ray& r, std::size_t, detail::VertexResult&) {
                              return optics.apply(r) ? detail::Fate::Ok : detail::Fate::Blocked;
                            });
  std::vector<double> fb(std::size_t(cfg.width) * std::size_t(cfg.height), 0.0);
  if (done)
    detail::depositPass(
        cfg, plan, vr, 1.0, [](std::size_t) { return 1.0; }, fb, budget, img.foldedBeams);
  detail::finish(medium, cfg, plan, fb, budget, done, progress, img);
  return img;
}

template <class M>
ShadowgraphImage renderSchlieren(const M& medium, const ShadowgraphConfig& cfg,
                                 const SchlierenSetup& bench, ProgressObserver* progress) {
  bench.validate();
  const detail::RenderPlan plan = detail::makePlan(medium, cfg);
  checkLensFits(bench.lens, medium.bounds(), cfg);
  const ResolvedCutoff cutoff = resolveCutoff(bench); // once: no per-beam dispatch or solving
  ShadowgraphImage img;
  detail::Budget budget;
  std::vector<double> fb(std::size_t(cfg.width) * std::size_t(cfg.height), 0.0);
  const double f2 = bench.lens.effectiveFocalLength();
  const detail::ViewFrame& vf = plan.frame;
  // Vertices through the schlieren head to the cutoff plane (lost if they miss
  // the aperture or are totally reflected); the cutoff acts per beam.
  auto classifier = [&](Ray& r, std::size_t i, detail::VertexResult& out) {
    Vec3 p, d;
    detail::lensFrame(plan, r, p, d);
    return toCutoffPlane(bench.lens, p, d, out.cutoff[i]) ? detail::Fate::Ok : detail::Fate::Lost;
  };
  const double traceShare = cfg.sourceMap ? 0.85 : 0.95;
  bool done = true;
  if (bench.source.model == SourceModel::Analytic) {
    detail::VertexResult vr;
    detail::ProgressSpan sp(progress, 0.0, traceShare);
    done = detail::traceVertices(medium, cfg, plan, vf.direction(), sp.get(), img.vertexRays, vr,
                                 classifier);
    if (done) {
      const auto& tris = plan.mesh.triangles;
      cutoff.visit([&](const auto& shape) {
        detail::depositPass(
            cfg, plan, vr, 1.0,
            [&](std::size_t t) {
              const auto& q = tris[t];
              const Point2 shift{(vr.cutoff[q[0]].u + vr.cutoff[q[1]].u + vr.cutoff[q[2]].u) / 3.0,
                                 (vr.cutoff[q[0]].v + vr.cutoff[q[1]].v + vr.cutoff[q[2]].v) / 3.0};
              return shape.passing(shift);
            },
            fb, budget, img.foldedBeams);
      });
    }
  } else {
    // Each sample of the source is a collimated beam mesh tilted by offset / f2.
    const std::vector<Point2> samples = sourceSamples(bench.source, cutoff);
    const double weight = 1.0 / double(samples.size());
    for (std::size_t k = 0; k < samples.size() && done; ++k) {
      double d[3];
      d[vf.axis] = vf.sign;
      d[vf.uv[0]] = samples[k].u / f2;
      d[vf.uv[1]] = samples[k].v / f2;
      const Vec3 dir = normalize({d[0], d[1], d[2]});
      detail::VertexResult vr;
      detail::ProgressSpan sp(progress, traceShare * k / samples.size(),
                              traceShare * (k + 1) / samples.size());
      done =
          detail::traceVertices(medium, cfg, plan, dir, sp.get(), img.vertexRays, vr, classifier);
      if (done) {
        const auto& tris = plan.mesh.triangles;
        const bool exclude = bench.source.excludePartialBeams;
        cutoff.visit([&](const auto& shape) {
          detail::depositPass(
              cfg, plan, vr, weight,
              [&](std::size_t t) {
                const auto& q = tris[t];
                return beamShare(shape, vr.cutoff[q[0]], vr.cutoff[q[1]], vr.cutoff[q[2]], exclude);
              },
              fb, budget, img.foldedBeams);
        });
      }
    }
  }
  detail::finish(medium, cfg, plan, fb, budget, done, progress, img);
  return img;
}

} // namespace schlieren
