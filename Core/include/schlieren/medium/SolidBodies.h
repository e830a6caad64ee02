#pragma once
// Solid bodies in the flow: the regions of a reconstruction lattice that no
// cell of the data fills, classified as the user asked (SolidBodies), and the
// occupancy that stops light inside them. A ray is stopped where the
// trilinear interpolant of the nodes' occupancy exceeds 1/2: the body's
// outline to a fraction of a lattice cell, without the staircase of the
// nodes themselves. A node on a body's wall (a lattice that fits the mesh
// puts whole planes of nodes there: cells fill part of its neighbourhood) is
// half solid, so that the outline runs through it, where the wall is.
#include "schlieren/medium/Grid.h"
#include "schlieren/medium/Lattice.h"
#include "schlieren/medium/ReconstructionSettings.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace schlieren {

// The unit of a node's coverage and occupancy: the whole of its
// neighbourhood (a wall's node: kCoverageFull / 2).
inline constexpr int kCoverageFull = 240;

struct SolidClassification {
  // Per node, its occupancy in units of 1 / kCoverageFull: kCoverageFull
  // inside a body, half that on its walls, else 0.
  std::vector<std::uint8_t> solid;
  int bodies = 0;  // connected gaps made solid
  int gasGaps = 0; // connected gaps left as gas
  std::size_t solidNodes = 0, gasGapNodes = 0;
};

// covered: per lattice node (x fastest), the share of its neighbourhood
// within the data's bounds that cells of the data fill, in units of
// 1 / kCoverageFull (0: a gap's node; kCoverageFull: inside the data).
// viewAxis: the world axis (0, 1, 2) the light travels along.
SolidClassification classifyGaps(const std::array<int, 3>& dims,
                                 const std::vector<std::uint8_t>& covered, SolidBodies rule,
                                 int viewAxis);

// Where light is stopped, on the lattice `grid` (point-centred).
class SolidMask {
public:
  SolidMask() = default;
  // solid: per node, its occupancy (SolidClassification::solid).
  SolidMask(const UniformGrid& grid, std::vector<std::uint8_t> solid);
  bool empty() const { return solid_.empty(); }
  // A mask over a piece of `whole` (same spacing) whose first node is the
  // whole's node `offset`, a multiple of the bricks' edge: lookups then take
  // their coordinates in the whole's frame and round as the whole mask's do.
  void placeInWhole(const UniformGrid& whole, const std::array<int, 3>& offset);
  // Whether p (metres) lies inside a body.
  bool blocks(const Vec3& p) const;
  // Straight-line distance from p along unit dir before the first brick that
  // holds a body's node: INFINITY if none lies ahead inside the lattice.
  double clearDistance(const Vec3& p, const Vec3& dir) const;

private:
  UniformGrid grid_; // the frame lookups use (a whole's, see placeInWhole)
  double shift_[3] = {0, 0, 0};
  long brickShift_[3] = {0, 0, 0};
  Lattice nodes_;
  std::vector<std::uint8_t> solid_;
  Lattice bricks_;
  std::vector<std::uint8_t> clear_; // per brick: no solid node among its corners
};

} // namespace schlieren
