#pragma once
// Implementation of renderBos (included by Bos.h).
#include "schlieren/support/Error.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace schlieren {

namespace detail {

template <class M>
ShadowgraphImage traceBos(const M& medium, const ShadowgraphConfig& cfg, const BosSetup& setup,
                          ProgressObserver* progress) {
  setup.validate();
  cfg.validate();
  const Box box = medium.bounds();
  const double half = 0.5 * std::fabs(box.hi[cfg.axis] - box.lo[cfg.axis]);
  if (!(setup.backgroundDistance > half)) {
    std::ostringstream s;
    s << "BackgroundDistance must be more than half the volume's depth along the view, " << half
      << " m (the background lies before the volume), got " << setup.backgroundDistance;
    throw InvalidInput(s.str());
  }
  const ImageLayout layout = imageLayout(box, cfg);
  const double pixel = std::min(layout.spacing[0], layout.spacing[1]);
  const double dot = setup.pattern.dotSize;
  if (setup.pattern.image.empty() && dot > 0 && !(dot >= 1e-3 * pixel)) {
    std::ostringstream s;
    s << "DotSize must be 0 (3 pixels) or at least 1/1000 of a pixel, " << 1e-3 * pixel
      << " m, got " << dot;
    throw InvalidInput(s.str());
  }
  // Against the light, from the camera's side, "focused" on the background.
  ShadowgraphConfig back = cfg;
  back.negativeDirection = !cfg.negativeDirection;
  back.screenDistance = setup.backgroundDistance;
  back.maxDisplacement = 0.0; // camera rays over the film only
  const RenderPlan plan = makePlan(medium, back);
  ShadowgraphImage img;
  VertexResult landed;
  PassProgress sp(progress, 0.0, cfg.sourceMap ? 0.85 : 0.95);
  bool done =
      traceVertices(medium, back, plan, plan.frame.direction(), sp.trace.get(), img.vertexRays,
                    landed, [](Ray&, std::size_t, VertexResult&) { return Fate::Ok; });
  // The beams where they leave the camera's film, in the same centred frame.
  const Point2 centre = filmCentre(plan);
  VertexResult camera;
  camera.fate.assign(plan.mesh.vertexCount(), Fate::Ok);
  camera.film.resize(plan.mesh.vertexCount());
  for (std::size_t i = 0; i < plan.mesh.vertexCount(); ++i)
    camera.film[i] = {plan.mesh.u[i] - centre.u, plan.mesh.v[i] - centre.v};
  const std::size_t n = std::size_t(cfg.width) * std::size_t(cfg.height);
  std::vector<double> fb(n, 0.0), fbRef(n, 0.0);
  Budget budget;
  if (done) {
    const std::array<double, 4> w{plan.window[0] - centre.u, plan.window[1] - centre.v,
                                  plan.window[2] - centre.u, plan.window[3] - centre.v};
    const CellField lat =
        patternLattice(setup.pattern, w, std::min(plan.pixels.du, plan.pixels.dv));
    // Beams with a failed vertex record nothing; the rest one each (rasterise's key).
    std::vector<double> ok(plan.mesh.triangles.size(), 1.0);
    for (std::size_t t = 0; t < ok.size(); ++t) { // in beam order: the sums are deterministic
      const auto& q = plan.mesh.triangles[t];
      const double A = plan.beamArea[t];
      budget.source.add(A);
      if (std::max({landed.fate[q[0]], landed.fate[q[1]], landed.fate[q[2]]}) != Fate::Ok) {
        budget.failed.add(A);
        ok[t] = 0.0;
        continue;
      }
      const double on = std::min(A, overlapArea(camera.film[q[0]], camera.film[q[1]],
                                                camera.film[q[2]], w[0], w[1], w[2], w[3]));
      budget.sensed.add(on);
      budget.outside.add(A - on);
    }
    const PixelGrid pg = centredPixels(plan);
    auto seen = [&](const VertexResult& through, std::vector<double>& out) {
      return rasteriseWith(
          back, plan, camera, ok, nullptr,
          [&](std::uint32_t t, const Point2& a, const Point2& b, const Point2& c, int r0, int r1) {
            const auto& q = plan.mesh.triangles[t];
            depositMapped(pg, a, b, c, through.film[q[0]], through.film[q[1]], through.film[q[2]],
                          lat, out.data(), r0, r1);
          });
    };
    done = seen(landed, fb) && seen(camera, fbRef);
  }
  // Outputs and the source map along the light, as the shadowgraph's.
  RenderPlan forward;
  forward.frame = viewFrame(box, cfg);
  forward.pixels = plan.pixels;
  forward.window = plan.window;
  forward.launched = plan.launched;
  forward.ambient = plan.ambient;
  forward.trace = plan.trace;
  // The budget in camera-side area: what the film saw, what fell beside it,
  // what failed (finish adds the film's pattern-weighted sums to `sensed`).
  const PowerBudget area{budget.source.value(),  budget.sensed.value(),
                         budget.outside.value(), 0.0,
                         budget.failed.value(),  0.0};
  finish(medium, cfg, forward, fb, budget, done, progress, img);
  img.power = area;
  img.vertices = plan.mesh.vertexCount();
  img.beams = plan.mesh.triangles.size();
  const double pixelArea = plan.pixels.du * plan.pixels.dv * plan.pixels.fillFactor;
  img.referenceIrradiance.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    img.referenceIrradiance[k] = fbRef[k] / pixelArea;
  return img;
}

} // namespace detail

template <class M>
ShadowgraphImage renderBos(const M& medium, const ShadowgraphConfig& cfg, const BosSetup& setup,
                           ProgressObserver* progress) {
  return detail::guardAllocations(cfg,
                                  [&] { return detail::traceBos(medium, cfg, setup, progress); });
}

} // namespace schlieren
