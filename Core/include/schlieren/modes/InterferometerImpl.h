#pragma once
// The interferometer as an imaging mode (see Interferometer.h): each vertex
// carries its optical path difference at the focus plane; each beam deposits
// its irradiance and its fringe term.
#include "schlieren/imager/RenderSkeleton.h"
#include "schlieren/support/Constants.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace schlieren {

namespace detail {

// Adds each beam's 2 sqrt(I_b) cos(dphi) / 4 term, integrated over the film's
// pixels, to fb; opd per vertex.
inline bool depositFringes(const ShadowgraphConfig& cfg, const RenderPlan& plan,
                           const VertexResult& vr, const std::vector<double>& power,
                           const std::vector<double>& opd, const InterferometerSetup& setup,
                           FixedFilm& fb, ProgressObserver* progress) {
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
        depositCosine(pg, a, b, c, amplitude, {phase(q[0]), phase(q[1]), phase(q[2])}, fb, r0, r1,
                      degenerate);
      });
}

// Beams on the film whose fringes the pixels alias: the phase (tilt
// included) changing by more than pi, half a wave, across a pixel along u or
// v. Returns how many, and the largest change in waves.
inline std::size_t aliasedFringes(const RenderPlan& plan, const VertexResult& vr,
                                  const std::vector<double>& opd, const InterferometerSetup& setup,
                                  double& mostWaves) {
  const PixelGrid pg = centredPixels(plan);
  const double degenerate = 1e-14 * pg.du * pg.dv;
  const double u1 = pg.u0 + pg.width * pg.du, v1 = pg.v0 + pg.height * pg.dv;
  std::size_t count = 0;
  mostWaves = 0;
  for (std::size_t t = 0; t < plan.mesh.triangles.size(); ++t) {
    if (!plan.ownsBeam(t)) continue; // its owner's to count
    const auto& q = plan.mesh.triangles[t];
    if (vr.fate[q[0]] != Fate::Ok || vr.fate[q[1]] != Fate::Ok || vr.fate[q[2]] != Fate::Ok)
      continue;
    const Point2 &a = vr.film[q[0]], &b = vr.film[q[1]], &c = vr.film[q[2]];
    const double cu = (a.u + b.u + c.u) / 3, cv = (a.v + b.v + c.v) / 3;
    if (!(cu >= pg.u0 && cu <= u1 && cv >= pg.v0 && cv <= v1)) continue;
    const double area2 = (b.u - a.u) * (c.v - a.v) - (c.u - a.u) * (b.v - a.v);
    if (!(std::fabs(area2) > 2 * degenerate)) continue; // a caustic's point: no gradient
    const auto path = [&](std::size_t i, const Point2& p) {
      return opd[i] - setup.tilt[0] * p.u - setup.tilt[1] * p.v;
    };
    const double d1 = path(q[1], b) - path(q[0], a), d2 = path(q[2], c) - path(q[0], a);
    const double gu = (d1 * (c.v - a.v) - d2 * (b.v - a.v)) / area2;
    const double gv = ((b.u - a.u) * d2 - (c.u - a.u) * d1) / area2;
    const double waves = std::max(std::fabs(gu) * pg.du, std::fabs(gv) * pg.dv) / setup.wavelength;
    if (waves > 0.5) ++count;
    if (waves > mostWaves) mostWaves = waves;
  }
  return count;
}

} // namespace detail

namespace modes {

struct Interferometry : detail::OnePass {
  static constexpr bool kRefines = false;
  static constexpr const char* kWhyNotRefined =
      "the refinement's estimate follows the irradiance, while a fringe's error follows the "
      "phase across a beam, which it does not see";
  static constexpr bool kMapFromVertices = true;
  const InterferometerSetup& setup;
  explicit Interferometry(const InterferometerSetup& s) : setup(s) {}
  FixedFilm fringes;       // per pixel: the fringe terms' power
  std::size_t aliased = 0; // beams whose fringes the pixels alias
  double mostWaves = 0;    // the largest path change across a pixel, waves

  ShadowgraphConfig configure(const ShadowgraphConfig& config, const Box&) const {
    setup.validate();
    return config;
  }
  // The vertex's optical path difference at the focus plane (m) in out.phase.
  detail::Fate classify(const detail::RenderPlan& plan, Ray& r, std::size_t i,
                        detail::VertexResult& out) {
    const detail::ViewFrame& f = plan.frame;
    // Undisturbed ambient light's optical path from the entry face to the focus plane.
    const double reference = plan.ambient * f.sign * (f.focusPlane - f.startPlane);
    std::vector<double>& opd = out.phase;
    if (opd.size() < plan.mesh.vertexCount()) opd.resize(plan.mesh.vertexCount(), 0.0);
    Point2 p;
    double opl;
    if (!detail::toPlane(f, r, f.focusPlane, plan.ambient, p, &opl)) return detail::Fate::Failed;
    opd[i] = opl - reference;
    return std::isfinite(opd[i]) ? detail::Fate::Ok : detail::Fate::Failed;
  }
  template <class P> bool deposit(P& pass) {
    std::vector<double> power;
    fringes = pass.plan.film();
    std::vector<double>& opd = pass.vertices.phase;
    opd.resize(pass.plan.mesh.vertexCount(), 0.0);
    if (!pass.deposit([](std::size_t) { return 1.0; }, &power) ||
        !detail::depositFringes(pass.config, pass.plan, pass.vertices, power, opd, setup, fringes,
                                nullptr))
      return false;
    aliased = detail::aliasedFringes(pass.plan, pass.vertices, opd, setup, mostWaves);
    return true;
  }
  void framebuffers(std::vector<FixedFilm*>& out) {
    if (!fringes.empty()) out.push_back(&fringes);
  }
  template <class M>
  void finish(const M& medium, detail::FinishInputs& end, ShadowgraphImage& img) {
    detail::finishFilm(medium, end, img);
    const PixelGrid& pg = end.plan.pixels;
    const double pixelArea = pg.du * pg.dv * pg.fillFactor;
    for (std::size_t k = 0; k < img.irradiance.size(); ++k)
      img.irradiance[k] =
          0.25 * (img.irradiance[k] + 1.0) + (fringes.empty() ? 0.0 : fringes.value(k)) / pixelArea;
    std::vector<double> count{double(aliased)}, most{mostWaves};
    using detail::maxOverRanks, detail::sumOverRanks; // and a distributed medium's (ADL)
    sumOverRanks(medium, count);
    maxOverRanks(medium, most);
    img.aliasedFringeBeams = std::size_t(count[0]);
    img.fringeWavesPerPixel = most[0];
  }
};

} // namespace modes

template <class M>
ShadowgraphImage renderInterferogram(const M& medium, const ShadowgraphConfig& cfg,
                                     const InterferometerSetup& setup, ProgressObserver* progress) {
  modes::Interferometry mode{setup};
  return detail::renderWith(medium, cfg, mode, progress);
}

} // namespace schlieren
