#pragma once
// Collimated light as a conforming mesh of triangular beams over a rectangle of
// the source plane: vertices are rays, adjacent beams share them, and the
// triangles tile the rectangle exactly (watertight, no gaps, no overlaps).
#include "schlieren/support/Progress.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace schlieren {

// The lattice makeBeamMesh lays: rows of vertices equally spaced in v, even
// rows at columns + 1 equal steps in u, odd ones at u0, the columns' midpoints
// and u1. Its vertices come first in the mesh, row by row, before any that
// refinement adds. rows == 0: a mesh made otherwise. A window of the whole
// lattice (layBeamMesh's rows) holds its rows from `firstRow`, an even one,
// of `wholeRows`, each at the v the whole lattice puts it.
struct BeamLattice {
  std::size_t columns = 0, rows = 0;
  std::size_t firstRow = 0, wholeRows = 0;
  double v0 = 0, v1 = 0; // the whole lattice's first and last rows
  std::size_t rowStart(std::size_t j) const {
    return (j + 1) / 2 * (columns + 1) + j / 2 * (columns + 2);
  }
  std::size_t rowLength(std::size_t j) const { return j % 2 ? columns + 2 : columns + 1; }
  std::size_t vertices() const { return rowStart(rows); }
  double wholeRowV(std::size_t j) const;
};

struct BeamMesh {
  std::vector<double> u, v;                            // vertex positions, m
  std::vector<std::array<std::uint32_t, 3>> triangles; // counter-clockwise in (u, v)
  BeamLattice lattice;

  std::size_t vertexCount() const { return u.size(); }
  double area(std::size_t t) const; // source area A_src of beam t, m^2
};

// What makeBeamMesh builds over a rectangle, counted without building it
// (for memory and work estimates): columns and rows of its lattice.
struct BeamMeshSize {
  double columns = 0, rows = 0;
  double vertices() const; // even rows hold columns + 1, the shifted ones columns + 2
  double triangles() const { return (rows - 1) * (2 * columns + 1); }
};
BeamMeshSize beamMeshSize(double u0, double v0, double u1, double v1, double edge);

// Triangular lattice over [u0, u1] x [v0, v1] with edges of about `edge`: rows
// sqrt(3)/2 edge apart, every other row shifted by half an edge, so the beams
// are near-equilateral and not all cut the same way as split squares would be.
// Each row ends exactly on the rectangle's sides. Throws InvalidInput for an
// empty rectangle, a non-positive edge, or more than 2^31 vertices.
BeamMesh makeBeamMesh(double u0, double v0, double u1, double v1, double edge);

// The same, asking `progress` (if given) every kBeamMeshPoll vertices and
// beams whether to go on: report(0), as the render has not advanced. A large
// mesh (a thin image's follows its short pixel side) takes seconds to lay.
// False if it said no: `out` then stops where the build did. `rows`, if
// given, lays only rows [rows[0], rows[1]) of the whole lattice (rows[0]
// even), vertices and beams as the whole mesh holds them.
inline constexpr std::size_t kBeamMeshPoll = std::size_t(1) << 16;
bool layBeamMesh(double u0, double v0, double u1, double v1, double edge,
                 ProgressObserver* progress, BeamMesh& out,
                 std::array<std::size_t, 2> rows = {0, SIZE_MAX});

// Row j's v in the lattice makeBeamMesh lays over [v0, v1] with `rows` rows.
inline double latticeRowV(double v0, double v1, std::size_t rows, std::size_t j) {
  return j + 1 == rows ? v1 : v0 + double(j) * ((v1 - v0) / double(rows - 1));
}
inline double BeamLattice::wholeRowV(std::size_t j) const {
  return latticeRowV(v0, v1, wholeRows, j);
}

} // namespace schlieren
