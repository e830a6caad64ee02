#pragma once
// The classical methods the beam imager is measured against, on the same film
// and sensor conventions as schlieren::renderShadowgraph:
//  - point rays with histogram splatting: random ray positions, each ray's
//    share of the launched power lands in the one pixel it hits (Monte Carlo;
//    the noise falls as 1/sqrt(rays per pixel));
//  - straight-line integration: grad n integrated along the undeflected line
//    (no bending), the thin-object law X = x + L eps maps it to the film, and
//    the same beam mesh and exact rasteriser as the imager deposit the light.
// Both support the schlieren bench with the analytic source (ideal lens).
#include "Harness.h"

#include "schlieren/beams/BeamMesh.h"
#include "schlieren/imager/Imager.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/optics/Optics.h"
#include "schlieren/rays/TraceBatch.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

namespace bench {

inline schlieren::Vec3 worldPoint(int axis, double u, double v, double s) {
  const auto uv = schlieren::imageAxes(axis);
  double p[3];
  p[axis] = s, p[uv[0]] = u, p[uv[1]] = v;
  return {p[0], p[1], p[2]};
}

// A ray in the schlieren lens frame (the imager's convention): z along the
// light from the medium's mid-plane, (x, y) relative to the window's centre.
inline void lensFrame(const Film& f, const schlieren::Box& box, const schlieren::Vec3& r,
                      const schlieren::Vec3& w, schlieren::Vec3& p, schlieren::Vec3& d) {
  const auto uv = schlieren::imageAxes(f.axis);
  const double uc = 0.5 * (f.window[0] + f.window[2]), vc = 0.5 * (f.window[1] + f.window[3]);
  const double mid = 0.5 * (box.lo[f.axis] + box.hi[f.axis]);
  p = {r[uv[0]] - uc, r[uv[1]] - vc, r[f.axis] - mid};
  d = {w[uv[0]], w[uv[1]], w[f.axis]};
}

// Refraction at a planar exit face normal to the view axis into a medium of
// index nOut: the tangential part of n w is kept (Snell). The tracer leaves a
// ray with its inside direction, so a solid slab in air needs this after it.
template <class M> struct PlanarExitRefraction {
  const M* medium = nullptr;
  double nOut = 1.0;
  int axis = 2;
  bool apply(schlieren::Ray& r) const {
    const double n = medium->sample(r.r).n;
    schlieren::Vec3 t = n * r.w;
    const double along = nOut * nOut - (dot(t, t) - t[axis] * t[axis]);
    if (!(along > 0)) return false; // totally reflected
    double c[3] = {t.x, t.y, t.z};
    c[axis] = std::sqrt(along);
    r.w = schlieren::Vec3{c[0], c[1], c[2]} * (1.0 / nOut);
    return true;
  }
};

// Point rays launched uniformly at random over the launch rectangle, about
// raysPerPixel per pixel, traced in chunks (memory stays bounded).
template <class M, class Optics = schlieren::NoOptics>
Rendered splat(const M& medium, const Film& film, const schlieren::TraceSettings& ts,
               const schlieren::ExecutionSettings& ex, double raysPerPixel, std::uint64_t seed,
               const schlieren::SchlierenSetup* bench = nullptr, const Optics& optics = Optics{}) {
  const schlieren::PixelGrid pg = film.pixels();
  const auto L = film.launch();
  const auto uv = schlieren::imageAxes(film.axis);
  const schlieren::Box box = medium.bounds();
  const double start = box.lo[film.axis];
  const double focus = 0.5 * (box.lo[film.axis] + box.hi[film.axis]) + film.screenDistance;
  const double area = (L[2] - L[0]) * (L[3] - L[1]);
  const std::size_t total = std::size_t(std::llround(raysPerPixel * area / (pg.du * pg.dv)));
  const double power = area / double(total); // I_src = 1
  schlieren::Vec3 dir;
  {
    double d[3] = {0, 0, 0};
    d[film.axis] = 1;
    dir = {d[0], d[1], d[2]};
  }
  const std::optional<schlieren::ResolvedCutoff> cutoff =
      bench ? std::optional(schlieren::resolveCutoff(*bench)) : std::nullopt;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> fb(std::size_t(pg.width) * std::size_t(pg.height), 0.0);
  Rendered out;
  constexpr std::size_t kChunk = std::size_t(1) << 16;
  schlieren::RayBatch rays;
  for (std::size_t first = 0; first < total; first += kChunk) {
    const std::size_t n = std::min(kChunk, total - first);
    rays.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = L[0] + (L[2] - L[0]) * U(rng), v = L[1] + (L[3] - L[1]) * U(rng);
      rays.set(i, schlieren::Ray{worldPoint(film.axis, u, v, start), dir, 0.0});
    }
    out.steps += schlieren::traceBatch(medium, ts, rays, ex).steps;
    for (std::size_t i = 0; i < n; ++i) {
      if (rays.status[i] != schlieren::RayStatus::Exited) continue;
      schlieren::Ray r = rays.get(i);
      double weight = 1.0;
      if (bench) {
        schlieren::Vec3 p, d;
        lensFrame(film, box, r.r, r.w, p, d);
        schlieren::Point2 cut;
        if (!schlieren::toCutoffPlane(bench->lens, p, d, cut)) continue;
        weight = cutoff->passing(cut);
      } else if (!optics.apply(r)) {
        continue;
      }
      const double wa = r.w[film.axis];
      if (!(wa > 1e-9)) continue;
      const double t = (focus - r.r[film.axis]) / wa;
      const double fu = r.r[uv[0]] + t * r.w[uv[0]], fv = r.r[uv[1]] + t * r.w[uv[1]];
      const double pu = std::floor((fu - pg.u0) / pg.du), pv = std::floor((fv - pg.v0) / pg.dv);
      if (pu < 0 || pv < 0 || pu >= pg.width || pv >= pg.height) continue;
      fb[std::size_t(pv) * std::size_t(pg.width) + std::size_t(pu)] += power * weight;
    }
  }
  out.rays = total;
  out.irradiance.resize(fb.size());
  for (std::size_t k = 0; k < fb.size(); ++k)
    out.irradiance[k] = fb[k] / (pg.du * pg.dv);
  return out;
}

// Straight-line integration on the imager's beam mesh: composite Simpson
// along each vertex's undeflected line, with about `step` between nodes.
// nOut is the index the light leaves into (the deflection is grad Phi / nOut).
template <class M>
Rendered straightLine(const M& medium, const Film& film, int subdivision, double step, double nOut,
                      const schlieren::SchlierenSetup* bench = nullptr) {
  const schlieren::PixelGrid pg = film.pixels();
  const auto L = film.launch();
  const auto uv = schlieren::imageAxes(film.axis);
  const schlieren::Box box = medium.bounds();
  const double z0 = box.lo[film.axis], z1 = box.hi[film.axis];
  const int intervals = 2 * std::max(1, int(std::ceil((z1 - z0) / (2 * step))));
  const double h = (z1 - z0) / intervals;
  const schlieren::BeamMesh mesh =
      schlieren::makeBeamMesh(L[0], L[1], L[2], L[3], std::min(pg.du, pg.dv) / subdivision);
  const std::size_t nv = mesh.vertexCount();
  const std::optional<schlieren::ResolvedCutoff> cutoff =
      bench ? std::optional(schlieren::resolveCutoff(*bench)) : std::nullopt;
  std::vector<schlieren::Point2> filmPt(nv), cutPt(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    double gu = 0, gv = 0;
    for (int k = 0; k <= intervals; ++k) {
      const double w = (k == 0 || k == intervals) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      const schlieren::Vec3 g =
          medium.sample(worldPoint(film.axis, mesh.u[i], mesh.v[i], z0 + k * h)).grad;
      gu += w * g[uv[0]];
      gv += w * g[uv[1]];
    }
    const double eu = gu * h / 3.0 / nOut, ev = gv * h / 3.0 / nOut;
    filmPt[i] = {mesh.u[i] + film.screenDistance * eu, mesh.v[i] + film.screenDistance * ev};
    if (bench) {
      const double uc = 0.5 * (film.window[0] + film.window[2]),
                   vc = 0.5 * (film.window[1] + film.window[3]);
      const schlieren::Vec3 p{mesh.u[i] - uc, mesh.v[i] - vc, 0.0};
      if (!schlieren::toCutoffPlane(bench->lens, p, schlieren::normalize({eu, ev, 1.0}), cutPt[i]))
        cutPt[i] = {INFINITY, INFINITY};
    }
  }
  std::vector<double> fb(std::size_t(pg.width) * std::size_t(pg.height), 0.0);
  const double degenerate = 1e-14 * pg.du * pg.dv;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& q = mesh.triangles[t];
    double weight = 1.0;
    if (bench) {
      const schlieren::Point2 c{(cutPt[q[0]].u + cutPt[q[1]].u + cutPt[q[2]].u) / 3.0,
                                (cutPt[q[0]].v + cutPt[q[1]].v + cutPt[q[2]].v) / 3.0};
      if (!std::isfinite(c.u)) continue;
      weight = cutoff->passing(c);
    }
    schlieren::depositBox(pg, filmPt[q[0]], filmPt[q[1]], filmPt[q[2]], mesh.area(t) * weight,
                          fb.data(), 0, pg.height, degenerate);
  }
  Rendered out;
  out.steps = std::uint64_t(intervals) * nv;
  out.rays = nv;
  out.irradiance.resize(fb.size());
  for (std::size_t k = 0; k < fb.size(); ++k)
    out.irradiance[k] = fb[k] / (pg.du * pg.dv);
  return out;
}

} // namespace bench
