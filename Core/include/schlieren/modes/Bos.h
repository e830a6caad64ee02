#pragma once
// Background-oriented schlieren: a background pattern BackgroundDistance
// before the volume's mid-plane (on the side the light comes from), seen
// through the volume by a telecentric camera focused on it. The camera's
// light is traced backwards: the beam mesh is launched over the film from the
// camera side against the light, through the medium, and carried straight to
// the background. Each beam takes the pattern's exact mean over the triangle
// it lands on there (clipped against the pattern's cells, see latticeMean),
// and deposits it over its own triangle on the camera's film, so a pixel
// records the pattern averaged over the light that reaches it. The reference
// is the same background without the medium: the pattern's mean over each
// pixel. A uniform deflection eps shifts what a pixel sees by
// BackgroundDistance x eps.
#include "schlieren/imager/Imager.h"
#include "schlieren/modes/BosSettings.h"

#include <array>
#include <functional>
#include <vector>

namespace schlieren {

// `irradiance`: the background seen through the medium; `referenceIrradiance`:
// without it (white = 1). `power` in camera-side area (m^2): source, the
// light launched; sensed, the part on the film; outside, beside it; failed,
// beams with a failed vertex.
template <class M>
ShadowgraphImage renderBos(const M& medium, const ShadowgraphConfig& config, const BosSetup& setup,
                           ProgressObserver* progress = nullptr);

namespace detail {

// Throws InvalidInput when the background cannot be seen as configured: it
// must lie before the volume (BackgroundDistance over half its depth along
// the view), and dots must not be smaller than 1/1000 of a pixel (DotSize).
void checkBackgroundView(const BosSetup& setup, const Box& bounds, const ShadowgraphConfig& config);

// The pattern as a field on its lattice, in the film's centred coordinates
// (window: the film rectangle there; pixelSize: the smaller pixel side).
CellField patternLattice(const BackgroundPattern& pattern, const std::array<double, 4>& window,
                         double pixelSize);

} // namespace detail

} // namespace schlieren

#include "schlieren/modes/BosImpl.h"
