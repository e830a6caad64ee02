#pragma once
// Implementation of renderInterferogram (included by Interferometer.h).
#include "schlieren/support/Constants.h"

#include <cmath>
#include <vector>

namespace schlieren {

namespace detail {

// Adds each beam's 2 sqrt(I_b) cos(dphi) / 4 term, integrated over the film's
// pixels, to fb; opd per vertex.
inline bool depositFringes(const ShadowgraphConfig& cfg, const RenderPlan& plan,
                           const VertexResult& vr, const std::vector<double>& power,
                           const std::vector<double>& opd, const InterferometerSetup& setup,
                           std::vector<double>& fb, ProgressObserver* progress) {
  const PixelGrid pg = centredPixels(plan);
  const double degenerate = 1e-14 * pg.du * pg.dv;
  const double k = 2.0 * kPi / setup.wavelength;
  auto phase = [&](std::size_t i) {
    return k * (opd[i] - setup.tilt[0] * vr.film[i].u - setup.tilt[1] * vr.film[i].v);
  };
  return rasteriseWith(
      cfg, plan, vr, power, progress,
      [&](std::uint32_t t, const Point2& a, const Point2& b, const Point2& c, int r0, int r1) {
        const auto& q = plan.mesh.triangles[t];
        const double area = std::fabs(signedArea(a, b, c));
        if (!(area > degenerate)) return;
        const double amplitude = 0.5 * std::sqrt(power[t] / area);
        depositCosine(pg, a, b, c, amplitude, {phase(q[0]), phase(q[1]), phase(q[2])}, fb.data(),
                      r0, r1, degenerate);
      });
}

template <class M>
ShadowgraphImage traceInterferogram(const M& medium, const ShadowgraphConfig& cfg,
                                    const InterferometerSetup& setup, ProgressObserver* progress) {
  setup.validate();
  const RenderPlan plan = makePlan(medium, cfg);
  const ViewFrame& f = plan.frame;
  ShadowgraphImage img;
  Budget budget;
  VertexResult vr;
  vr.withMap = mapFromVertices(cfg);
  // Undisturbed ambient light's optical path from the entry face to the focus plane.
  const double reference = plan.ambient * f.sign * (f.focusPlane - f.startPlane);
  std::vector<double> opd(plan.mesh.vertexCount(), 0.0);
  PassProgress sp(progress, 0.0, cfg.sourceMap && !vr.withMap ? 0.85 : 0.95);
  bool done = traceVertices(medium, cfg, plan, f.direction(), sp.trace.get(), img.vertexRays, vr,
                            [&](Ray& r, std::size_t i, VertexResult&) {
                              Point2 p;
                              double opl;
                              if (!toPlane(f, r, f.focusPlane, plan.ambient, p, &opl))
                                return Fate::Failed;
                              opd[i] = opl - reference;
                              return std::isfinite(opd[i]) ? Fate::Ok : Fate::Failed;
                            });
  const std::size_t n = std::size_t(cfg.width) * std::size_t(cfg.height);
  std::vector<double> fb(n, 0.0), fringes(n, 0.0), power;
  done = done &&
         depositPass(
             cfg, plan, vr, 1.0, [](std::size_t) { return 1.0; }, fb, budget, img.foldedBeams,
             sp.deposit.get(), &power) &&
         depositFringes(cfg, plan, vr, power, opd, setup, fringes, nullptr);
  finish(medium, cfg, plan, fb, budget, done, progress, img, &vr);
  const double pixelArea = plan.pixels.du * plan.pixels.dv * plan.pixels.fillFactor;
  for (std::size_t k = 0; k < img.irradiance.size(); ++k)
    img.irradiance[k] = 0.25 * (img.irradiance[k] + 1.0) + fringes[k] / pixelArea;
  return img;
}

} // namespace detail

template <class M>
ShadowgraphImage renderInterferogram(const M& medium, const ShadowgraphConfig& cfg,
                                     const InterferometerSetup& setup, ProgressObserver* progress) {
  return detail::guardAllocations(
      cfg, [&] { return detail::traceInterferogram(medium, cfg, setup, progress); });
}

} // namespace schlieren
