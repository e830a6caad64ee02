#pragma once
// The imager's configuration: the view, the film, the beam mesh and the
// trace, as a render takes them (Imager.h renders them).
#include "schlieren/beams/BeamRefinementSettings.h"
#include "schlieren/rays/TraceSettings.h"
#include "schlieren/support/ExecutionSettings.h"

#include <array>
#include <cmath>

namespace schlieren {

// Image axes for a view along world axis `axis` (0 x, 1 y, 2 z), whatever the
// sign of the view direction: (y, z) for x, (z, x) for y, (x, y) for z. The image
// lies in world coordinates, so pixel (i, j) images the focus-plane point at
// u = origin[0] + i spacing[0] along the first, v likewise along the second.
// Every angle on these axes (a ray's deflection, the reference wave's tilt)
// is positive towards +u or +v: atan2(w_u, w along the light) for direction w.
inline std::array<int, 2> imageAxes(int axis) {
  return {(axis + 1) % 3, (axis + 2) % 3};
}

enum class Sampling {
  Box,     // exact pixel/triangle overlap area (the default)
  Impulse, // pixel centres only: for comparison
};

// The film's defaults: pixels per side, beam-mesh vertices per pixel edge.
inline constexpr int kDefaultImageSide = 512;
inline constexpr int kDefaultBeamSubdivision = 2;

struct ShadowgraphConfig {
  int axis = 2;                   // view along world x (0), y (1) or z (2)
  bool negativeDirection = false; // light travels towards -axis
  int width = kDefaultImageSide, height = kDefaultImageSide; // pixels along the image axes
  double screenDistance = 0.0; // m, focus plane from the medium's mid-plane, along the light
  int beamSubdivision = kDefaultBeamSubdivision; // beam-mesh vertices per pixel edge, >= 1
  BeamRefinementSettings refinement; // Adaptive: refine the beam mesh where the film shows it
  double apertureMargin = 2.0;       // smaller pixel sides of undisturbed light added around
  double fillFactor = 1.0;           // light-sensitive share of each pixel, a centred square
  Sampling sampling = Sampling::Box;
  TraceSettings trace; // stepSize in metres
  ExecutionSettings execution;
  bool sourceMap = true; // the source-plane map: deflection and OPD per pixel
  // How: false, from the film's own vertex rays, interpolated over the beams
  // (SourceMap.h; a sampled source, whose beams are tilted, traces); true, a
  // second trace of one ray per pixel centre.
  bool sourceMapTraced = false;
  // Vertex ray batches the render holds at once: 1, or a perturbed sampled
  // source's traces' exits and its predicted batch (PerturbedPasses.h); set by
  // the mode, for the memory estimate.
  int heldRayBatches = 1;
  // Image window (u0, v0, u1, v1) in world metres on the image axes; when
  // unset (u1 <= u0), the medium's bounds projected along the view. Light is
  // launched wherever it can land in it (see launchWindow).
  std::array<double, 4> window{0, 0, 0, 0};
  // The most ray steps one render may take, all passes together (see
  // RenderWork::steps): beyond it the render is refused before it starts
  // rather than run for an hour. 1e10 is about 25 minutes of one core (0.15 us
  // a step); it passes a 2048^2 Standard render of a 256-cell-deep volume
  // (4.0e9) and refuses 100000 source samples even at 16 x 16 pixels (1.4e10).
  double maxRaySteps = 1e10;
  // The farthest (m) a ray can land on the focus plane from its launch point,
  // which sets how far around the window light is launched. NaN: the bound of
  // a medium that has deflectionBound(axis), else 0 (the window and margin
  // alone: right when the window holds the medium's projection). INFINITY:
  // light over the whole projection.
  double maxDisplacement = NAN;
  // Throws InvalidInput for bad sizes, non-finite distances, or memory that would
  // exceed what this machine has (the message gives both amounts).
  void validate() const;
  // Bytes the render will hold at its peak (rays, mesh, framebuffer, maps)
  // with the film over `film` (u0, v0, u1, v1), m: the beam mesh's edge is
  // min(du, dv) / beamSubdivision over the whole film, so thin pixels make a
  // fine mesh. Without an argument over `window`, or, while that is unset, as
  // if the pixels were square.
  double estimatedBytes() const;
  double estimatedBytes(const std::array<double, 4>& film) const;
};

} // namespace schlieren
