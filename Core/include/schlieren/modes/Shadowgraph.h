#pragma once
// Shadowgraph: the collimated light straight from the medium to the focus
// plane, each beam depositing A_src / A_det (undisturbed light = 1).
#include "schlieren/imager/RenderSkeleton.h"

namespace schlieren {

// Optics between the medium and the film: an object with
//   bool apply(Ray& ray) const;   // false: the ray is blocked
// applied to each vertex ray after it leaves the medium. The default passes all.
struct NoOptics {
  bool apply(Ray&) const { return true; }
};

namespace modes {

template <class Optics = NoOptics> struct Shadowgraph : detail::OnePass {
  static constexpr bool kRefines = true;
  static constexpr bool kMapFromVertices = true;
  const Optics& optics;
  explicit Shadowgraph(const Optics& o) : optics(o) {}

  ShadowgraphConfig configure(const ShadowgraphConfig& config, const Box&) const { return config; }
  detail::Fate classify(const detail::RenderPlan&, Ray& r, std::size_t, detail::VertexResult&) {
    return optics.apply(r) ? detail::Fate::Ok : detail::Fate::Blocked;
  }
  template <class P> bool deposit(P& pass) {
    auto whole = [](std::size_t) { return 1.0; };
    return pass.refine(whole) && pass.deposit(whole);
  }
  template <class M>
  void finish(const M& medium, detail::FinishInputs& end, ShadowgraphImage& img) {
    detail::finishFilm(medium, end, img);
  }
};

} // namespace modes

template <class M, class Optics = NoOptics>
ShadowgraphImage renderShadowgraph(const M& medium, const ShadowgraphConfig& config,
                                   ProgressObserver* progress = nullptr,
                                   const Optics& optics = Optics{}) {
  modes::Shadowgraph<Optics> mode{optics};
  return detail::renderWith(medium, config, mode, progress);
}

} // namespace schlieren
