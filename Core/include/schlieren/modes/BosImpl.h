#pragma once
// Background-oriented schlieren as an imaging mode (see Bos.h): the camera's
// beams traced backwards onto the background, each pixel recording the
// pattern seen through the beams that cover it.
#include "schlieren/imager/RenderSkeleton.h"
#include "schlieren/support/Error.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace schlieren {
namespace modes {

struct Bos : detail::OnePass {
  static constexpr bool kRefines = false;
  static constexpr const char* kWhyNotRefined =
      "the refinement's estimate measures forward deposits (source area over landed area), while "
      "these beams record the background seen through them";
  // Its vertices run against the light: the map is traced along it.
  static constexpr bool kMapFromVertices = false;
  const BosSetup& setup;
  explicit Bos(const BosSetup& s) : setup(s) {}
  ShadowgraphConfig forward; // the configuration as asked, along the light
  Box box;
  FixedFilm reference; // per pixel: the background without the medium

  // Against the light, from the camera's side, "focused" on the background.
  ShadowgraphConfig configure(const ShadowgraphConfig& config, const Box& bounds) {
    setup.validate();
    config.validate();
    forward = config;
    box = bounds;
    detail::checkBackgroundView(setup, box, config);
    ShadowgraphConfig back = config;
    back.negativeDirection = !config.negativeDirection;
    back.screenDistance = setup.backgroundDistance;
    back.maxDisplacement = 0.0; // camera rays over the film only
    return back;
  }
  detail::Fate classify(const detail::RenderPlan&, Ray&, std::size_t, detail::VertexResult&) {
    return detail::Fate::Ok;
  }

  template <class P> bool deposit(P& pass) {
    const detail::RenderPlan& plan = pass.plan;
    const detail::VertexResult& landed = pass.vertices;
    detail::Budget& budget = pass.film.budget;
    // The beams where they leave the camera's film, in the same centred frame.
    const Point2 centre = detail::filmCentre(plan);
    detail::VertexResult camera;
    camera.fate.assign(plan.mesh.vertexCount(), detail::Fate::Ok);
    camera.film.resize(plan.mesh.vertexCount());
    for (std::size_t i = 0; i < plan.mesh.vertexCount(); ++i)
      camera.film[i] = {plan.mesh.u[i] - centre.u, plan.mesh.v[i] - centre.v};
    reference = plan.film();
    const std::array<double, 4> w{plan.window[0] - centre.u, plan.window[1] - centre.v,
                                  plan.window[2] - centre.u, plan.window[3] - centre.v};
    const CellField lat =
        detail::patternLattice(setup.pattern, w, std::min(plan.pixels.du, plan.pixels.dv));
    // Beams with a failed vertex record nothing; the rest one each (rasterise's key).
    std::vector<double> ok(plan.mesh.triangles.size(), 1.0);
    for (std::size_t t = 0; t < ok.size(); ++t) {
      if (!plan.ownsBeam(t)) { // its owner's to record
        ok[t] = 0.0;
        continue;
      }
      const auto& q = plan.mesh.triangles[t];
      const double A = plan.beamArea[t];
      budget.source.add(A);
      if (std::max({landed.fate[q[0]], landed.fate[q[1]], landed.fate[q[2]]}) != detail::Fate::Ok) {
        budget.failed.add(A);
        ok[t] = 0.0;
        continue;
      }
      const double on = std::min(A, overlapArea(camera.film[q[0]], camera.film[q[1]],
                                                camera.film[q[2]], w[0], w[1], w[2], w[3]));
      budget.sensed.add(on);
      budget.outside.add(A - on);
    }
    const PixelGrid pg = detail::centredPixels(plan);
    auto seen = [&](const detail::VertexResult& through, FixedFilm& out) {
      return detail::rasteriseWith(
          pass.config, plan, camera, ok, nullptr,
          [&](std::uint32_t t, const Point2& a, const Point2& b, const Point2& c, int r0, int r1) {
            const auto& q = plan.mesh.triangles[t];
            depositMapped(pg, a, b, c, through.film[q[0]], through.film[q[1]], through.film[q[2]],
                          lat, out, r0, r1);
          });
    };
    return seen(landed, pass.film.power) && seen(camera, reference);
  }

  void framebuffers(std::vector<FixedFilm*>& out) { out.push_back(&reference); }

  // Outputs and the source map along the light, as the shadowgraph's.
  template <class M>
  void finish(const M& medium, detail::FinishInputs& end, ShadowgraphImage& img) {
    const detail::RenderPlan& plan = end.plan;
    detail::RenderPlan along;
    along.frame = detail::viewFrame(box, forward);
    along.pixels = plan.pixels;
    along.window = plan.window;
    along.launched = plan.launched;
    along.ambient = plan.ambient;
    along.trace = plan.trace;
    // The budget in camera-side area: what the film saw, what fell beside it,
    // what failed (finish adds the film's pattern-weighted sums to `sensed`).
    const detail::Budget& b = end.film.budget;
    const PowerBudget area{
        b.source.value(), b.sensed.value(), b.outside.value(), 0.0, b.failed.value(), 0.0};
    detail::finish(medium, forward, along, end.film.power, end.film.budget, end.done, end.progress,
                   img);
    img.power = area;
    const double pixelArea = plan.pixels.du * plan.pixels.dv * plan.pixels.fillFactor;
    img.referenceIrradiance.assign(img.irradiance.size(), 0.0);
    if (!reference.empty()) // not cancelled before
      for (std::size_t k = 0; k < reference.size(); ++k)
        img.referenceIrradiance[k] = reference.value(k) / pixelArea;
  }
};

} // namespace modes

template <class M>
ShadowgraphImage renderBos(const M& medium, const ShadowgraphConfig& cfg, const BosSetup& setup,
                           ProgressObserver* progress) {
  modes::Bos mode{setup};
  return detail::renderWith(medium, cfg, mode, progress);
}

} // namespace schlieren
