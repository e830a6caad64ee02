#pragma once
// The source-plane map from the film's own trace: values found at the beam
// mesh's vertices (deflection and optical path difference), interpolated to
// the pixel centres. Linear interpolation over each beam is second order in
// the beam edge h (at most h^2 / 2 times the map's largest second
// derivative), which at coarse pixels is far above the trace's own error: a
// Gaussian bump of 7.5 cells a sigma at 100^2 pixels (h = sigma / 12.5) is
// off by 1.8e-3 of its peak deflection. So wherever the mesh's lattice gives
// a full stencil, the map is cubic instead: of order h^4 (see SourceMapTest).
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
// has none); returns `channels` per pixel. Where the mesh has its lattice
// (BeamLattice) and the pixel's centre lies in `smooth` (u0, v0, u1, v1),
// the medium's projection, at whose edge the map jumps to that of light that
// missed the medium: Lagrange cubics through the 4 nearest vertices inside
// `smooth` of each of its 4 nearest rows inside it, then across those rows,
// exact for maps cubic in u and in v. Elsewhere, and where the stencil holds
// a vertex without a value or one of a refined beam (where the map has
// features the lattice does not resolve), linear over the first beam (in beam
// order) that holds the pixel's centre. A pixel whose beam has a NaN vertex,
// or that no beam holds, is NaN.
std::vector<double> interpolateToPixels(const BeamMesh& mesh, const std::vector<double>& values,
                                        int channels, const PixelCentres& pixels,
                                        const std::array<double, 4>& smooth);

// The linear interpolation alone.
std::vector<double> interpolateLinearly(const BeamMesh& mesh, const std::vector<double>& values,
                                        int channels, const PixelCentres& pixels);

} // namespace schlieren
