#pragma once
// The sampled source's passes predicted from a few traces. Take the tilts'
// own axes (e1 along their largest spread, e2 across: a knife edge's
// directions lie on one line) and their extreme tilts A and B along them. A
// direction tilted by (a, b) leaves the medium in a state (position,
// direction, optical path) that is smooth in (a, b) wherever its rays meet no
// body and no total reflection. Only the centre and +-A, +-B are traced, and
// every direction's exits follow from the quadratic through the three traces
// along each axis, the cross term a b left out:
//   f(a, b) ~ f0 + a (f+A - f-A) / 2 + a^2 (f+A + f-A - 2 f0) / 2 + (same in b).
// Exact for a state quadratic in each tilt (a knife edge's directions: one
// axis, to second order). What the cross term and the higher orders leave is
// measured on the direction where they are largest, traced as well, and
// reported (ShadowgraphImage::perturbationFilmError, perturbationCutoffError).
// Vertices whose traces did not all leave the medium are traced per
// direction. The beams are refined once, along the centre, by the film's
// geometry (every beam passing).
#include "schlieren/imager/Pass.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

namespace schlieren {
namespace detail {

template <class Mode, class = void> struct HasPerturbation : std::false_type {};
template <class Mode>
struct HasPerturbation<Mode, std::void_t<decltype(std::declval<const Mode&>().perturbed())>>
    : std::true_type {};

// The mode predicts its passes (PerturbedPasses.h) rather than trace each.
template <class Mode> bool perturbs(const Mode& mode) {
  if constexpr (HasPerturbation<Mode>::value)
    return mode.perturbed();
  else
    return false;
}

// Exit rays of one direction, tilted by `tilt` along the tilts' axes, from
// the traced ones: exits[0] the centre's, then +-A (if A > 0) and +-B (if B > 0).
inline void predictExits(const std::vector<RayBatch>& exits, const double reach[2],
                         const Point2& tilt, RayBatch& out) {
  const RayBatch& c = exits[0];
  const std::size_t n = c.size();
  out.resize(n);
  const int iu = reach[0] > 0 ? 1 : -1, iv = reach[1] > 0 ? (iu > 0 ? 3 : 1) : -1;
  const double a = iu > 0 ? tilt.u / reach[0] : 0.0, b = iv > 0 ? tilt.v / reach[1] : 0.0;
  std::vector<double> RayBatch::*fields[] = {&RayBatch::x,  &RayBatch::y,  &RayBatch::z,
                                             &RayBatch::wx, &RayBatch::wy, &RayBatch::wz,
                                             &RayBatch::opl};
  for (auto f : fields) {
    const std::vector<double>& f0 = c.*f;
    std::vector<double>& o = out.*f;
    for (std::size_t i = 0; i < n; ++i)
      o[i] = f0[i];
    const auto add = [&](int k, double t) {
      const std::vector<double>&p = exits[std::size_t(k)].*f, &m = exits[std::size_t(k + 1)].*f;
      for (std::size_t i = 0; i < n; ++i)
        o[i] += 0.5 * t * (p[i] - m[i]) + 0.5 * t * t * (p[i] + m[i] - 2.0 * f0[i]);
    };
    if (iu > 0) add(iu, a);
    if (iv > 0) add(iv, b);
  }
  for (std::size_t i = 0; i < n; ++i) {
    // The direction keeps the centre's length (1, or n for optical vectors).
    const double want = std::sqrt(c.wx[i] * c.wx[i] + c.wy[i] * c.wy[i] + c.wz[i] * c.wz[i]);
    const double got =
        std::sqrt(out.wx[i] * out.wx[i] + out.wy[i] * out.wy[i] + out.wz[i] * out.wz[i]);
    const double s = got > 0 ? want / got : 1.0;
    out.wx[i] *= s, out.wy[i] *= s, out.wz[i] *= s;
    out.status[i] = c.status[i];
    out.steps[i] = c.steps[i];
  }
}

template <class M, class Mode>
bool perturbedPasses(const M& medium, const ShadowgraphConfig& cfg, RenderPlan& plan, Mode& mode,
                     double traceShare, ProgressObserver* progress, ShadowgraphImage& img,
                     VertexResult& vr, Film& film, RefinementTally& tally, bool adaptive,
                     double rayBudget) {
  if constexpr (!HasPerturbation<Mode>::value) {
    return false;
  } else {
    const int passes = mode.passes();
    std::vector<Point2> tilts(static_cast<std::size_t>(passes));
    for (int k = 0; k < passes; ++k)
      tilts[std::size_t(k)] = mode.tilt(k);
    // The tilts' own axes (a knife edge's source lies on one line, often
    // oblique to u and v): e1 along their largest spread, e2 across it.
    double cuu = 0, cvv = 0, cuv = 0;
    for (const Point2& t : tilts)
      cuu += t.u * t.u, cvv += t.v * t.v, cuv += t.u * t.v;
    const double angle = 0.5 * std::atan2(2.0 * cuv, cuu - cvv);
    const Point2 axes[2] = {{std::cos(angle), std::sin(angle)},
                            {-std::sin(angle), std::cos(angle)}};
    const auto along = [&](const Point2& t) {
      return Point2{t.u * axes[0].u + t.v * axes[0].v, t.u * axes[1].u + t.v * axes[1].v};
    };
    double reach[2] = {0.0, 0.0};
    for (const Point2& t : tilts) {
      const Point2 c = along(t);
      reach[0] = std::max(reach[0], std::fabs(c.u));
      reach[1] = std::max(reach[1], std::fabs(c.v));
    }
    if (reach[1] <= 1e-9 * reach[0]) reach[1] = 0.0; // one line of directions
    // The check: where the prediction's left-out terms are largest, the
    // cross term a b and each quadratic's cubic remainder a (1 - a^2).
    std::size_t check = 0;
    double farthest = -1.0;
    for (std::size_t k = 0; k < tilts.size(); ++k) {
      const Point2 c = along(tilts[k]);
      const double a = reach[0] > 0 ? std::fabs(c.u) / reach[0] : 0.0;
      const double b = reach[1] > 0 ? std::fabs(c.v) / reach[1] : 0.0;
      const double far = a * b + a * (1.0 - a * a) + b * (1.0 - b * b);
      if (far > farthest) farthest = far, check = k;
    }
    const auto tiltOf = [&](double a, double b) {
      return Point2{a * axes[0].u + b * axes[1].u, a * axes[0].v + b * axes[1].v};
    };
    const auto classify = [&](Ray& r, std::size_t i, VertexResult& out) {
      return mode.classify(plan, r, i, out);
    };
    // Progress: the traces, then the passes' deposits.
    const double traced = 0.5 * traceShare;
    if (adaptive) {
      PassProgress sp(progress, 0.0, 0.2 * traced);
      Pass<M, Mode> centre{medium, cfg,  plan,     mode, mode.tilted(plan, Point2{0, 0}),
                           1.0,    sp,   img,      vr,   film,
                           tally,  true, rayBudget};
      if (!centre.trace() || !centre.refine([](std::size_t) { return 1.0; })) return false;
    }
    std::vector<Point2> traces;
    traces.reserve(6);
    traces.push_back(Point2{0, 0});
    for (int a = 0; a < 2; ++a)
      if (reach[a] > 0)
        for (double sign : {1.0, -1.0})
          traces.push_back(a == 0 ? tiltOf(sign * reach[0], 0) : tiltOf(0, sign * reach[1]));
    traces.push_back(tilts[check]);
    std::vector<RayBatch> exits(traces.size());
    const std::size_t n = plan.mesh.vertexCount();
    for (std::size_t t = 0; t < traces.size(); ++t) {
      PassProgress sp(progress, traced * (0.2 + 0.8 * double(t) / double(traces.size())),
                      traced * (0.2 + 0.8 * double(t + 1) / double(traces.size())));
      if (!traceExits(medium, cfg, plan, mode.tilted(plan, traces[t]), sp.trace.get(),
                      img.vertexRays, exits[t]))
        return false;
      tally.tracedRays += std::size_t(wholeVertices(medium, plan));
    }
    RayBatch checkExits = std::move(exits.back());
    exits.pop_back();
    // Vertices whose rays did not all leave the medium: traced per direction.
    std::vector<std::size_t> own;
    for (std::size_t i = 0; i < n; ++i)
      for (const RayBatch& e : exits)
        if (e.status[i] != RayStatus::Exited) {
          own.push_back(i);
          break;
        }
    std::vector<double> aloneCount{0.0};
    for (std::size_t i : own)
      aloneCount[0] += plan.ownsVertex(i) ? 1.0 : 0.0;
    sumOverRanks(medium, aloneCount);
    img.perturbationTracedVertices = std::size_t(aloneCount[0]);
    RayBatch rays, alone;
    VertexResult checked;
    for (int k = 0; k < passes; ++k) {
      const Point2 tilt = tilts[std::size_t(k)];
      const Vec3 dir = mode.tilted(plan, tilt);
      PassProgress sp(progress, traced + (traceShare - traced) * k / passes,
                      traced + (traceShare - traced) * (k + 1) / passes);
      predictExits(exits, reach, along(tilt), rays);
      { // on every process: the trace is collective over a distributed medium's ranks
        alone.resize(own.size());
        for (std::size_t j = 0; j < own.size(); ++j)
          alone.set(j, Ray{plan.frame.point(plan.mesh.u[own[j]], plan.mesh.v[own[j]],
                                            plan.frame.startPlane),
                           dir, 0.0});
        traceBatch(medium, plan.trace, alone, cfg.execution, nullptr);
        tally.tracedRays += img.perturbationTracedVertices;
        for (std::size_t j = 0; j < own.size(); ++j) {
          if (plan.ownsVertex(own[j])) img.vertexRays.steps += alone.steps[j];
          rays.set(own[j], alone.get(j));
          rays.status[own[j]] = alone.status[j];
          rays.steps[own[j]] = alone.steps[j];
        }
      }
      if (!classifyExits(plan, rays, sp.trace.get(), img.vertexRays, vr, classify)) return false;
      if (std::size_t(k) == check) {
        checked = vr;
        for (std::size_t j : own)
          checkExits.set(j, rays.get(j)), checkExits.status[j] = rays.status[j];
      }
      Pass<M, Mode> pass{medium, cfg, plan, mode,  dir,   1.0 / passes, sp,
                         img,    vr,  film, tally, false, 0.0};
      if (!mode.deposit(pass)) return false;
    }
    // The check direction traced, against its prediction.
    VertexResult truth;
    if (!classifyExits(plan, checkExits, nullptr, img.vertexRays, truth, classify)) return false;
    double onFilm = 0.0, onCutoff = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!plan.ownsVertex(i) || truth.fate[i] != Fate::Ok || checked.fate[i] != Fate::Ok) continue;
      onFilm = std::max(onFilm, std::hypot(truth.film[i].u - checked.film[i].u,
                                           truth.film[i].v - checked.film[i].v));
      onCutoff = std::max(onCutoff, std::hypot(truth.cutoff[i].u - checked.cutoff[i].u,
                                               truth.cutoff[i].v - checked.cutoff[i].v));
    }
    std::vector<double> most{onFilm, onCutoff};
    maxOverRanks(medium, most);
    onFilm = most[0], onCutoff = most[1];
    img.perturbationFilmError = onFilm / std::min(plan.pixels.du, plan.pixels.dv);
    img.perturbationCutoffError = onCutoff / (2.0 * std::max(reach[0], reach[1]) * mode.focal());
    return true;
  }
}

} // namespace detail
} // namespace schlieren
