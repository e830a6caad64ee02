#pragma once
// The source-plane map from the film's own trace: values found at the beam
// mesh's vertices (deflection and optical path difference), interpolated
// linearly over each triangular beam to the pixel centres. Linear
// interpolation is second order in the beam edge h: for a smooth map the error
// is at most h^2 / 2 times its largest second derivative (see SourceMapTest).
#include "schlieren/beams/BeamMesh.h"

#include <array>
#include <cstddef>
#include <vector>

namespace schlieren {

// Pixel centres (u0 + i du, v0 + j dv), i < width, j < height, u fastest.
struct PixelCentres {
  double u0 = 0, v0 = 0, du = 1, dv = 1;
  int width = 0, height = 0;
};

// `values` holds `channels` numbers per vertex of `mesh` (NaN where a vertex
// has none); returns `channels` per pixel, from the first beam (in beam order)
// that holds the pixel's centre. A pixel whose beam has a NaN vertex, or that
// no beam holds, is NaN.
std::vector<double> interpolateToPixels(const BeamMesh& mesh, const std::vector<double>& values,
                                        int channels, const PixelCentres& pixels);

} // namespace schlieren
