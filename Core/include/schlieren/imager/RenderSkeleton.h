#pragma once
// The one render every imaging mode runs: plan the beams wherever light can
// land on the film, then for each pass (a direction of the source) trace the
// beam mesh's vertex rays, let the mode refine and deposit the beams, and
// finish the outputs. What differs between modes is a small type (modes/):
//
//   struct SomeMode {
//     static constexpr bool kRefines; // adaptive refinement applies (if not: kWhyNotRefined)
//     static constexpr bool kMapFromVertices; // the source map may come from its vertices
//     // Checks the mode's settings; the configuration the light is traced with.
//     ShadowgraphConfig configure(const ShadowgraphConfig& config, const Box& bounds);
//     int directions() const; // how often the mesh is traced, for the budget checks
//     void prepare(const Box& bounds, const ShadowgraphConfig& config); // once planned
//     int passes() const;     // 1, or the sampled source's directions (after prepare)
//     Vec3 direction(const RenderPlan& plan, int pass) const;
//     // What a vertex ray carries past the medium (film, cutoff point, phase).
//     Fate classify(const RenderPlan& plan, Ray& ray, std::size_t vertex, VertexResult& out);
//     template <class P> bool deposit(P& pass);       // the pass's beams (Pass.h)
//     template <class M> void finish(const M&, FinishInputs&, ShadowgraphImage&);
//     // Optional (PerturbedPasses.h): the passes predicted from a few traces.
//     bool perturbed() const; Point2 tilt(int pass) const;
//     Vec3 tilted(const RenderPlan& plan, const Point2& tilt) const;
//     // Optional: framebuffers of the film's size it deposits into beside
//     // the film's own (brought together over ranks before finish).
//     void framebuffers(std::vector<FixedFilm*>& out);
//   };
//
// A mode of one pass along the view takes directions, prepare, passes and
// direction from OnePass. A mode defined anywhere, a test's included,
// renders through renderWith.
#include "schlieren/imager/Pass.h"
#include "schlieren/imager/PerturbedPasses.h"

namespace schlieren {
namespace detail {

template <class Mode, class = void> struct HasFramebuffers : std::false_type {};
template <class Mode>
struct HasFramebuffers<Mode, std::void_t<decltype(std::declval<Mode&>().framebuffers(
                                 std::declval<std::vector<FixedFilm*>&>()))>> : std::true_type {};

// Collective over a distributed medium's ranks: each deposited the beams it
// owns (RenderPlan::ownsBeam); every rank then holds the sums of every
// rank's film, mode framebuffers, budget and folded beams. False on every
// rank if any was cancelled.
template <class M, class Mode>
bool assembleFilms(const M& medium, const RenderPlan& plan, Film& film, Mode& mode,
                   ShadowgraphImage& img, bool done) {
  std::vector<FixedFilm*> buffers{&film.power};
  for (auto& c : film.colour)
    if (!c.empty()) buffers.push_back(&c);
  if constexpr (HasFramebuffers<Mode>::value) mode.framebuffers(buffers);
  Budget& b = film.budget;
  img.vertices = img.beams = 0;
  for (std::size_t i = 0; i < plan.mesh.vertexCount(); ++i)
    img.vertices += plan.ownsVertex(i) ? 1 : 0;
  for (std::size_t t = 0; t < plan.mesh.triangles.size(); ++t)
    img.beams += plan.ownsBeam(t) ? 1 : 0;
  const std::size_t owned = img.beams;
  BatchStats& st = img.vertexRays;
  return assembleFilm(medium, done, buffers,
                      {&b.source, &b.sensed, &b.outside, &b.blocked, &b.lost, &b.failed},
                      {&img.foldedBeams, &img.vertices, &img.beams, &st.steps, &st.exited,
                       &st.stepLimit, &st.nonFinite, &st.reversed, &st.blocked},
                      owned, plan.mesh.vertexCount());
}

// A render that runs out of memory despite the estimate (other programs took
// it) ends in InvalidInput, like one refused up front.
template <class Render>
ShadowgraphImage guardAllocations(const ShadowgraphConfig& cfg, Render&& r) {
  try {
    return r();
  } catch (const std::bad_alloc&) {
    std::ostringstream what;
    what << "the render's beam mesh, rays and framebuffer for ImageResolution " << cfg.width
         << " x " << cfg.height << " with BeamSubdivision " << cfg.beamSubdivision;
    throwOutOfMemory(what.str(), cfg.estimatedBytes());
  }
}

template <class M, class Mode>
ShadowgraphImage renderPasses(const M& medium, const ShadowgraphConfig& config, Mode& mode,
                              ProgressObserver* progress) {
  const Box box = medium.bounds();
  const ShadowgraphConfig cfg = mode.configure(config, box);
  RenderPlan plan = makePlan(medium, cfg, mode.directions(), progress);
  ShadowgraphImage img;
  if (plan.cancelled) { // nothing traced: an empty image, with the vertices laid
    img.vertices = plan.mesh.vertexCount();
    img.launched = plan.launched;
    img.cancelled = true;
    return img;
  }
  mode.prepare(box, cfg);
  const int passes = mode.passes();
  // Adaptive: each pass refines the initial mesh (kept here) its own way.
  const bool adaptive = Mode::kRefines && cfg.refinement.mode == BeamRefinementMode::Adaptive;
  const double rayBudget =
      adaptive ? refinementRayBudget(medium, cfg, plan, box, mode.directions()) : 0.0;
  const BeamMesh initialMesh = adaptive && passes > 1 && !perturbs(mode) ? plan.mesh : BeamMesh{};
  Film film;
  film.power = plan.film();
  RefinementTally tally;
  VertexResult vr;
  vr.withMap = Mode::kMapFromVertices && mapFromVertices(cfg);
  const double traceShare = cfg.sourceMap && !vr.withMap ? 0.85 : 0.95;
  bool done = true;
  if (perturbs(mode) && passes > 1) {
    done = perturbedPasses(medium, cfg, plan, mode, traceShare, progress, img, vr, film, tally,
                           adaptive, rayBudget);
  } else {
    for (int k = 0; k < passes && done; ++k) {
      PassProgress sp(progress, traceShare * k / passes, traceShare * (k + 1) / passes);
      if (adaptive && k > 0) setBeams(plan, initialMesh);
      Pass<M, Mode> pass{medium,       cfg,      plan,     mode, mode.direction(plan, k),
                         1.0 / passes, sp,       img,      vr,   film,
                         tally,        adaptive, rayBudget};
      done = pass.trace() && mode.deposit(pass);
    }
  }
  done = assembleFilms(medium, plan, film, mode, img, done);
  FinishInputs end{cfg, plan, film, vr, done, progress};
  mode.finish(medium, end, img);
  img.tracedRays = tally.tracedRays;
  img.refinementLevels = tally.levels;
  img.unrefinedBeams = tally.unrefined;
  img.refinementBudget = tally.budget;
  return img;
}

// The common ending: the image from the film's sums, then the source-plane
// map unless cancelled (from the vertices' values when they have them).
template <class M> void finishFilm(const M& medium, FinishInputs& end, ShadowgraphImage& img) {
  finish(medium, end.config, end.plan, end.film.power, end.film.budget, end.done, end.progress, img,
         &end.vertices);
}

// Renders through `medium` with imaging mode `mode` (see the top of this file).
template <class M, class Mode>
ShadowgraphImage renderWith(const M& medium, const ShadowgraphConfig& config, Mode& mode,
                            ProgressObserver* progress = nullptr) {
  return guardAllocations(config, [&] { return renderPasses(medium, config, mode, progress); });
}

} // namespace detail
} // namespace schlieren
