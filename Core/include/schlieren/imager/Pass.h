#pragma once
// One pass of the render skeleton (RenderSkeleton.h): the film's sums, what a
// mode's finish step has, and the trace, refinement and deposit of one
// direction's beams as a mode's deposit sees them.
#include "schlieren/imager/AdaptiveBeams.h"
#include "schlieren/imager/Imager.h"

namespace schlieren {
namespace detail {

// The film's sums over all passes.
struct Film {
  FixedFilm power;      // per pixel, u fastest
  ColourBuffers colour; // the colour wheel's, when it deposits
  Budget budget;
};

// What a mode's finish step has: the render as it ended.
struct FinishInputs {
  const ShadowgraphConfig& config; // as traced (the mode's configure)
  const RenderPlan& plan;
  Film& film;
  const VertexResult& vertices;
  bool done; // false: cancelled
  ProgressObserver* progress;
};

// One pass of a render, as a mode's deposit sees it: refine(share) and
// deposit(share) are the standard steps, share(t) beam t's passing share.
template <class M, class Mode> struct Pass {
  const M& medium;
  const ShadowgraphConfig& config;
  RenderPlan& plan;
  Mode& mode;
  Vec3 direction;
  double weight; // the pass's share of the source's light
  PassProgress& progress;
  ShadowgraphImage& image;
  VertexResult& vertices;
  Film& film;
  RefinementTally& tally;
  bool adaptive; // the mode refines and the configuration asks for it
  double rayBudget;

  auto classifier() {
    return
        [this](Ray& r, std::size_t i, VertexResult& out) { return mode.classify(plan, r, i, out); };
  }
  bool trace() {
    progress.trace.stage("tracing the light");
    const bool done = traceVertices(medium, config, plan, direction, progress.trace.get(),
                                    image.vertexRays, vertices, classifier());
    if (!adaptive) tally.tracedRays += std::size_t(wholeVertices(medium, plan));
    return done;
  }
  // Adaptive: bisect the beams where the film shows the mesh, tracing the new vertices.
  template <class Share> bool refine(const Share& share) {
    if (adaptive) progress.trace.stage("refining the beams");
    return !adaptive ||
           refineBeams(medium, config, plan, direction, progress.trace.get(), image.vertexRays,
                       vertices, classifier(), share, rayBudget, tally);
  }
  // Each beam's power times its share onto the film; `power`, if given, keeps
  // each beam's power.
  template <class Share> bool deposit(const Share& share, std::vector<double>* power = nullptr) {
    progress.deposit.stage("depositing the beams");
    return depositPass(config, plan, vertices, weight, share, film.power, film.budget,
                       image.foldedBeams, progress.deposit.get(), power);
  }
};

// What most modes share: one pass along the view, nothing to prepare.
struct OnePass {
  int directions() const { return 1; }
  void prepare(const Box&, const ShadowgraphConfig&) {}
  int passes() const { return 1; }
  Vec3 direction(const RenderPlan& plan, int) const { return plan.frame.direction(); }
};

} // namespace detail
} // namespace schlieren
