#pragma once
// The render of a scene through a built medium, in the scene's imaging mode:
// one template for every medium, instantiated once per medium type (one
// source file each, so that they build side by side). Internal to the core.
#include "schlieren/modes/Bos.h"
#include "schlieren/modes/Interferometer.h"
#include "schlieren/modes/Schlieren.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/render/Render.h"
#include "schlieren/support/Error.h"
#include "support/Describe.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace schlieren {

class CurvilinearMedium;
class BodyMedium;

namespace detail {

// A mode that does not refine its beams says why (its kWhyNotRefined); a user
// who asked for refinement by hand is told.
template <class Mode> void warnIfNotRefined(const Scene& scene, const RenderOptions& options) {
  if constexpr (!Mode::kRefines) {
    if (scene.accuracy == Accuracy::Custom &&
        scene.custom.refinement.mode == BeamRefinementMode::Adaptive)
      options.warning(std::string("BeamRefinement Adaptive does not apply to ") +
                      modeName(scene.mode) + ": " + Mode::kWhyNotRefined +
                      "; its beams stay uniform (raise BeamSubdivision instead).");
  }
}

// Light the schlieren head did not pass (outside its clear aperture, or
// totally reflected) is accounted as Lost; say so when it is a visible share.
inline void warnOfLostLight(const Scene& scene, const ShadowgraphImage& image,
                            const RenderOptions& options) {
  if (scene.mode != ImagingMode::Schlieren || !(image.power.source > 0)) return;
  const double share = image.power.lost / image.power.source;
  if (!(share > 1e-3)) return;
  std::ostringstream s;
  s << 100.0 * share
    << " % of the light missed the schlieren lens (its clear aperture, LensAperture, or a thick "
       "lens's rim, where LensRadius1, LensRadius2 and LensThickness make its surfaces meet) "
       "and is lost; the PowerBudget field data has the amount.";
  options.warning(s.str());
}

// Light whose rays failed (non-finite, turned back, or stopped at their step
// limit) is dark on the film: a visible share is said, with the likely causes.
inline void warnOfFailedLight(const Scene& scene, const ShadowgraphImage& image,
                              const RenderOptions& options) {
  if (!(image.power.source > 0)) return;
  const double share = image.power.failed / image.power.source;
  if (!(share > 1e-2)) return;
  std::ostringstream s;
  s << 100.0 * share << " % of the light failed (rays that became non-finite, turned back or "
    << "reached their step limit) and is missing from the film; ";
  if (scene.mode == ImagingMode::BackgroundOrientedSchlieren)
    s << "a BackgroundDistance of " << detail::formatValue(scene.bos.backgroundDistance)
      << " m carries the rays far past any pattern the film can resolve: bring the background "
         "closer. ";
  s << "Check the index field for jumps, or lower StepSize; the PowerBudget field data has the "
       "amount.";
  options.warning(s.str());
}

// Fringes finer than two pixels alias into false, coarser ones: said, with
// the remedies.
inline void warnOfAliasedFringes(const Scene& scene, const ShadowgraphImage& image,
                                 const RenderOptions& options) {
  if (scene.mode != ImagingMode::Interferometry || image.aliasedFringeBeams == 0) return;
  std::ostringstream s;
  s << "the interferogram's fringes are aliased: the optical path changes by up to "
    << image.fringeWavesPerPixel << " waves across a pixel (more than half a wave) in "
    << image.aliasedFringeBeams
    << " beams, so the film shows false, coarser fringes there; raise ImageResolution, zoom in "
       "with ImageWindow, or tilt the reference (ReferenceTilt) against the path's gradient.";
  options.warning(s.str());
}

// A perturbed source whose check direction lands far from its prediction
// says so: the film is then only as right as that error. A quarter pixel on
// the film, or 5 % of the source image on the cutoff plane (where it moves
// the light a beam passes by about as much).
constexpr double kPerturbationWarnPixels = 0.25, kPerturbationWarnSource = 0.05;
inline void warnOfPerturbationError(const ShadowgraphImage& image, const RenderOptions& options) {
  const double film = image.perturbationFilmError, cutoff = image.perturbationCutoffError;
  if (!(film > kPerturbationWarnPixels || cutoff > kPerturbationWarnSource)) return;
  std::ostringstream s;
  s << "the perturbed source's check direction left the medium up to " << film
    << " pixels on the film and " << cutoff
    << " of the source image on the cutoff plane from where its prediction put it (more than "
    << kPerturbationWarnPixels << " pixel or " << kPerturbationWarnSource
    << "): set SourceDirections to Traced for every direction traced, or make the source smaller "
       "(SourceSize).";
  options.warning(s.str());
}

// A refinement the ray budget stopped short of its tolerance says so: the
// image is then refined only where its errors were largest.
inline void warnOfUnrefinedBeams(const Scene& scene, const ShadowgraphImage& image,
                                 const RenderOptions& options) {
  if (image.unrefinedBeams == 0) return;
  std::ostringstream s;
  s << "beam refinement stopped at its budget of " << image.refinementBudget
    << " new rays per pass (the ray-step budget, or half the memory this process may have) with "
    << image.unrefinedBeams << " beams still over the tolerance and under the level cap; "
    << (scene.accuracy == Accuracy::Custom
            ? "raise RefinementTolerance or lower MaxRefinementLevels"
            : "choose a coarser Accuracy")
    << " (or lower ImageResolution) for a render refined to its tolerance.";
  options.warning(s.str());
}

// Upsampling and the gradients other than the spline derivative need a
// uniform grid's samples; a medium built otherwise says it ignores them and
// `how` it is traced instead.
inline void warnOfUniformGridOptions(const Scene& scene, const RenderOptions& options,
                                     const std::string& how) {
  if (scene.medium.upsampling > 1 || scene.medium.gradient != GradientMethod::SplineDerivative)
    options.warning("Upsampling and the Finite Difference and Spectral gradients apply to "
                    "uniform grids; " +
                    how);
}

// A film whose lit pixels' irradiance varies by less than one grey level of
// 256 over its grey range (standard deviation, away from unlit pixels)
// shows nothing: say why it
// likely is (the first Apply's ScreenDistance 0, or an index that barely
// varies, as normalised solver units give).
inline void warnIfUniform(const Scene& scene, const ShadowgraphImage& image,
                          const RenderOptions& options) {
  double sum = 0, sum2 = 0, count = 0;
  // Pixels no light reaches (a solid body's shadow, a dark field) are left
  // out, and so are those within kEdge pixels of them: a body's outline, dark
  // and partly lit, is no sign that the flow shows.
  constexpr int kEdge = 2;
  const int w = image.width, h = image.height;
  const std::vector<double>& e = image.irradiance;
  if (w < 1 || h < 1 || e.size() != std::size_t(w) * std::size_t(h)) return;
  const auto dark = [&](int i, int j) {
    const double v = e[std::size_t(j) * std::size_t(w) + std::size_t(i)];
    return !std::isfinite(v) || v == 0;
  };
  // Rows first: the distance along u to the nearest dark pixel, capped.
  std::vector<int> nearU(e.size(), kEdge + 1);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      if (dark(i, j))
        for (int k = std::max(0, i - kEdge); k <= std::min(w - 1, i + kEdge); ++k)
          nearU[std::size_t(j) * std::size_t(w) + std::size_t(k)] = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      bool edge = false;
      for (int k = std::max(0, j - kEdge); k <= std::min(h - 1, j + kEdge) && !edge; ++k)
        edge = nearU[std::size_t(k) * std::size_t(w) + std::size_t(i)] == 0;
      if (edge) continue;
      const double v = e[std::size_t(j) * std::size_t(w) + std::size_t(i)];
      sum += v, sum2 += v * v, ++count;
    }
  if (!(count > 1)) return;
  const double mean = sum / count, sd = std::sqrt(std::max(0.0, sum2 / count - mean * mean));
  // The irradiance's own grey range, also under a camera.
  const std::array<double, 2> grey = irradianceGreyRange(scene);
  if (!(sd * 256.0 < grey[1] - grey[0])) return;
  std::ostringstream s;
  s << "The film shows almost nothing: its lit pixels' irradiance varies by " << sd
    << " (standard deviation), less than one grey level of 256 over " << grey[0] << " .. "
    << grey[1] << ". ";
  if (scene.mode == ImagingMode::Shadowgraph && scene.screenDistance == 0)
    s << "A shadowgraph at ScreenDistance 0 lies on the volume's mid-plane, where no shadow has "
         "formed yet: set ScreenDistance (m) to the film's distance from it (shadows grow with "
         "it).";
  else
    s << "The refractive index barely varies: check the density's units. A solver in "
         "normalised units (p and T of order 1) needs that system's GasConstant with Ideal Gas, "
         "or a GladstoneDaleCoefficient for its density; check LengthScale too.";
  options.warning(s.str());
}

template <class M, class Mode>
void renderIn(const M& medium, const ShadowgraphConfig& config, Mode&& mode, const Scene& scene,
              const RenderOptions& options, ProgressObserver* progress, RenderOutputs& out) {
  warnIfNotRefined<std::decay_t<Mode>>(scene, options);
  out.image = renderWith(medium, config, mode, progress);
}

template <class M>
RenderOutputs renderMode(const M& medium, const Scene& scene, const ResolvedScene& plan,
                         const RenderOptions& options, ProgressObserver* progress) {
  RenderOutputs out;
  if (progress && !progress->report(0.1)) {
    out.cancelled = true;
    return out;
  }
  ProgressSpan trace(progress, 0.1, 1.0);
  ShadowgraphConfig config = plan.config;
  config.sourceMap = options.sourceMap;
  switch (scene.mode) {
  case ImagingMode::Schlieren:
    renderIn(medium, config, modes::Schlieren{plan.bench}, scene, options, trace.get(), out);
    break;
  case ImagingMode::Interferometry:
    renderIn(medium, config, modes::Interferometry{plan.interferometer}, scene, options,
             trace.get(), out);
    break;
  case ImagingMode::BackgroundOrientedSchlieren: {
    BosSetup bos = plan.bos;
    if (!scene.backgroundImage.empty()) {
      if (!options.readBackground)
        throw InvalidInput("BackgroundImage is set but this front end reads no image files");
      bos.pattern = options.readBackground(scene.backgroundImage);
    }
    renderIn(medium, config, modes::Bos{bos}, scene, options, trace.get(), out);
    break;
  }
  default:
    const NoOptics none;
    renderIn(medium, config, modes::Shadowgraph<>{none}, scene, options, trace.get(), out);
  }
  out.layout = imageLayout(medium.bounds(), config);
  out.cancelled = out.image.cancelled;
  if (!out.cancelled) {
    warnOfLostLight(scene, out.image, options);
    warnOfUnrefinedBeams(scene, out.image, options);
    warnOfPerturbationError(out.image, options);
    warnOfFailedLight(scene, out.image, options);
    warnOfAliasedFringes(scene, out.image, options);
    warnIfUniform(scene, out.image, options);
  }
  return out;
}

// One per medium type (RenderUniform.cpp, RenderCurvilinear.cpp, RenderBodies.cpp).
RenderOutputs renderThrough(const SplineMedium<float>& medium, const Scene& scene,
                            const ResolvedScene& plan, const RenderOptions& options,
                            ProgressObserver* progress);
RenderOutputs renderThrough(const CurvilinearMedium& medium, const Scene& scene,
                            const ResolvedScene& plan, const RenderOptions& options,
                            ProgressObserver* progress);
RenderOutputs renderThrough(const BodyMedium& medium, const Scene& scene, const ResolvedScene& plan,
                            const RenderOptions& options, ProgressObserver* progress);

} // namespace detail
} // namespace schlieren
