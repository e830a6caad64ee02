#pragma once
// Uniform (Cartesian) grid: where samples live in world space.
#include "schlieren/medium/Lattice.h"
#include "schlieren/support/Vec3.h"

#include <array>
#include <cmath>
#include <cstddef>

namespace schlieren {

// Point-centred samples sit on grid points (VTK point data); cell-centred
// samples sit at cell centres (VTK cell data). The convention decides the
// spline's mirror boundary (whole- or half-sample) and the grid's bounds.
enum class Centering { Point, Cell };

// Cells of a lattice `spacing` apart across `extent` (same units): the ratio
// rounded up, except that a ratio within 1e-5 of a whole count is that
// count. Points stored as floats (as most readers store them) round a mesh's
// extent and its cells by about 1e-7, which would otherwise tip a lattice
// that fits the mesh to one cell more.
inline double latticeCells(double extent, double spacing) {
  const double ratio = extent / spacing, whole = std::round(ratio);
  return std::fabs(ratio - whole) <= 1e-5 * whole ? whole : std::ceil(ratio);
}

struct UniformGrid {
  Vec3 origin;                      // world position of grid point (0,0,0), metres
  Vec3 spacing{1, 1, 1};            // metres, > 0
  std::array<int, 3> dims{4, 4, 4}; // samples per axis (points or cells), >= 4
  Centering centering = Centering::Point;

  std::size_t sampleCount() const { return Lattice(dims).count(); }
  // Linear index, x fastest (VTK order).
  std::size_t linearIndex(int i, int j, int k) const {
    return Lattice(dims).index(std::size_t(i), std::size_t(j), std::size_t(k));
  }
  // Sample index space: sample (i,j,k) is at index coordinates (i,j,k).
  Vec3 worldFromIndex(const Vec3& u) const {
    const double c = centering == Centering::Cell ? 0.5 : 0.0;
    return {origin.x + (u.x + c) * spacing.x, origin.y + (u.y + c) * spacing.y,
            origin.z + (u.z + c) * spacing.z};
  }
  Vec3 indexFromWorld(const Vec3& p) const {
    const double c = centering == Centering::Cell ? 0.5 : 0.0;
    return {(p.x - origin.x) / spacing.x - c, (p.y - origin.y) / spacing.y - c,
            (p.z - origin.z) / spacing.z - c};
  }
  // Region the data describes: the points' hull, or the cells' union.
  Box bounds() const {
    const double c = centering == Centering::Cell ? 0.0 : 1.0;
    return {origin,
            {origin.x + (dims[0] - c) * spacing.x, origin.y + (dims[1] - c) * spacing.y,
             origin.z + (dims[2] - c) * spacing.z}};
  }
  // Throws InvalidInput naming the axis and value for non-finite origin,
  // non-positive or non-finite spacing, fewer than 4 samples along an axis, or
  // a sample count that overflows.
  void validate() const;
};

} // namespace schlieren
