#pragma once
// Collimated light as a conforming mesh of triangular beams over a rectangle of
// the source plane: vertices are rays, adjacent beams share them, and the
// triangles tile the rectangle exactly (watertight, no gaps, no overlaps).
#include <array>
#include <cstdint>
#include <vector>

namespace schlieren {

struct BeamMesh {
  std::vector<double> u, v;                            // vertex positions, m
  std::vector<std::array<std::uint32_t, 3>> triangles; // counter-clockwise in (u, v)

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

} // namespace schlieren
