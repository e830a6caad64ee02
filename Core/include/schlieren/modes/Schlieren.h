#pragma once
// Schlieren: the beams through the schlieren head onto the cutoff, the source
// extended (analytic: each beam passes the share of the source's image that
// the cutoff leaves; sampled: one pass per source direction, each a tilted
// collimated beam mesh). Irradiance stays normalised to the unobstructed
// undisturbed light: behind a knife edge at cutoff c with a slit source the
// undisturbed background is 1 - c.
#include "schlieren/imager/RenderSkeleton.h"
#include "schlieren/optics/Cutoff.h"
#include "schlieren/optics/Optics.h"

#include <algorithm>
#include <optional>
#include <type_traits>

namespace schlieren {
namespace modes {

struct Schlieren {
  static constexpr bool kRefines = true;
  static constexpr bool kMapFromVertices = true;
  const SchlierenSetup& bench;
  explicit Schlieren(const SchlierenSetup& setup) : bench(setup) {}
  std::optional<ResolvedCutoff> cutoff; // once: no per-beam dispatch or solving
  std::vector<Point2> samples;          // sampled source: its directions' offsets at the cutoff

  bool sampled() const { return bench.source.model == SourceModel::Sampled; }

  ShadowgraphConfig configure(const ShadowgraphConfig& config, const Box&) const {
    bench.validate();
    ShadowgraphConfig cfg = config;
    cfg.sourceMapTraced = cfg.sourceMapTraced || sampled(); // tilted beams: the map is traced
    // Predicted passes hold every trace's exits and the predicted batch.
    if (perturbed()) cfg.heldRayBatches = directions() + 1;
    return cfg;
  }
  // Traces of the mesh, for the budgets: a perturbed source's centre, its
  // extreme tilts and its check (PerturbedPasses.h), at most 6.
  int directions() const {
    if (!sampled()) return 1;
    return perturbed() ? std::min(bench.source.samples, 6) : bench.source.samples;
  }
  void prepare(const Box& bounds, const ShadowgraphConfig& cfg) {
    checkLensFits(bench.lens, bounds, cfg);
    cutoff = resolveCutoff(bench);
    if (sampled()) samples = sourceSamples(bench.source, *cutoff);
  }
  int passes() const { return sampled() ? int(samples.size()) : 1; }
  // Each sample of the source is a collimated beam mesh tilted by offset / f2.
  Vec3 direction(const detail::RenderPlan& plan, int pass) const {
    return sampled() ? tilted(plan, tilt(pass)) : plan.frame.direction();
  }
  // The predicted passes (imager/PerturbedPasses.h).
  bool perturbed() const {
    return sampled() && bench.source.directions == SourceDirections::Perturbed;
  }
  double focal() const { return bench.lens.effectiveFocalLength(); }
  Point2 tilt(int pass) const {
    const Point2& s = samples[std::size_t(pass)];
    return {s.u / focal(), s.v / focal()};
  }
  Vec3 tilted(const detail::RenderPlan& plan, const Point2& t) const {
    const detail::ViewFrame& vf = plan.frame;
    double d[3];
    d[vf.axis] = vf.sign;
    d[vf.uv[0]] = t.u;
    d[vf.uv[1]] = t.v;
    return normalize({d[0], d[1], d[2]});
  }
  // Through the schlieren head to the cutoff plane: lost if a ray misses the
  // aperture or is totally reflected. The cutoff acts per beam.
  detail::Fate classify(const detail::RenderPlan& plan, Ray& r, std::size_t i,
                        detail::VertexResult& out) const {
    Vec3 p, d;
    detail::lensFrame(plan, r, p, d);
    return toCutoffPlane(bench.lens, p, d, out.cutoff[i]) ? detail::Fate::Ok : detail::Fate::Lost;
  }

  template <class P> bool deposit(P& pass) {
    const auto& tris = pass.plan.mesh.triangles;
    const detail::VertexResult& vr = pass.vertices;
    bool done = true;
    cutoff->visit([&](const auto& shape) {
      using Shape = std::decay_t<decltype(shape)>;
      auto centroid = [&](std::size_t t) {
        const auto& q = tris[t];
        return Point2{(vr.cutoff[q[0]].u + vr.cutoff[q[1]].u + vr.cutoff[q[2]].u) / 3.0,
                      (vr.cutoff[q[0]].v + vr.cutoff[q[1]].v + vr.cutoff[q[2]].v) / 3.0};
      };
      const bool exclude = bench.source.excludePartialBeams;
      auto share = [&](std::size_t t) {
        if (!sampled()) return shape.passing(centroid(t));
        const auto& q = tris[t];
        return beamShare(shape, vr.cutoff[q[0]], vr.cutoff[q[1]], vr.cutoff[q[2]], exclude);
      };
      std::vector<double> power;
      done = pass.refine(share) && pass.deposit(share, &power);
      if constexpr (std::is_same_v<Shape, cutoffs::ColourWheel>) {
        auto colour = [&](std::size_t t) {
          if (!sampled()) return shape.meanColour(centroid(t));
          const auto& q = tris[t];
          return shape.beamColour(vr.cutoff[q[0]], vr.cutoff[q[1]], vr.cutoff[q[2]]);
        };
        done = done &&
               detail::depositColour(pass.config, pass.plan, vr, power, colour, pass.film.colour);
      }
    });
    return done;
  }
  template <class M>
  void finish(const M& medium, detail::FinishInputs& end, ShadowgraphImage& img) {
    detail::finishFilm(medium, end, img);
    if (!end.film.colour[0].empty()) img.colour = detail::colourImage(end.plan, end.film.colour);
  }
};

} // namespace modes

template <class M>
ShadowgraphImage renderSchlieren(const M& medium, const ShadowgraphConfig& config,
                                 const SchlierenSetup& bench,
                                 ProgressObserver* progress = nullptr) {
  modes::Schlieren mode{bench};
  return detail::renderWith(medium, config, mode, progress);
}

} // namespace schlieren
