#pragma once
// Ownership of a curvilinear grid's pieces by logical cells (a distributed
// render of a structured grid, whose pieces are not boxes): a point belongs
// to the rank whose owned cells hold it, as this rank's piece (its owned
// cells and ghosts) locates it. A point in none of the piece's cells (in the
// bounding box, outside a curved grid) stays with the rank holding the ray
// while it lies in that rank's piece's bounds; past them, it goes to the
// first rank whose owned box holds it, which can tell whether it lies in the
// grid there (a ray outside a curved face may run along it past the holder's
// ghosts and meet the grid again). A fresh ray is started by the rank owning
// the first point of a march along it, from where it meets the box, that
// lies in the grid: the one whose cells it meets first.
#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/rays/PieceTrace.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace schlieren {

class CurvilinearOwner final : public PieceOwner {
public:
  // piece: this rank's medium (CurvilinearFrame). owned[r]: rank r's cells of
  // the whole grid, which has wholeCells per axis; boxes[r]: the bounding box
  // of rank r's owned points. march: the step of the march along a fresh
  // ray, metres (at most half the smallest cell: no cell is stepped over;
  // the same on every rank).
  CurvilinearOwner(const CurvilinearMedium& piece, std::vector<PieceExtent> owned,
                   std::vector<Box> boxes, const std::array<int, 3>& wholeCells, int rank,
                   double march);

  int owner(const Vec3& p) const override;
  // As owner(), without a search where only this rank's owned cells can
  // reach p's locator bin (p then lies in them or in none).
  bool keeps(const Vec3& p, int rank) const override;
  // How many of this piece's locator bins that shortcut covers.
  std::size_t binsKeptWithoutSearch() const;
  std::vector<std::size_t> starting(const RayBatch& rays, const Box& global,
                                    PieceExchange& exchange) const override;

  // This rank's part of starting(): per ray, k * ranks + rank for the first
  // march point k that its piece locates, where that point lies in its owned
  // cells; INFINITY otherwise, and for rays that miss `global`.
  std::vector<double> firstContacts(const RayBatch& rays, const Box& global, int ranks) const;
  // The rank owning whole cell c (-1: none).
  int ownerOfCell(const std::array<long, 3>& c) const;

private:
  // The rank owning the cell that holds p, as this piece locates it
  // (kHolderKeeps: p not in the piece's cells).
  int cellOwner(const Vec3& p) const;

  const CurvilinearMedium& piece_;
  std::vector<PieceExtent> owned_;
  std::vector<Box> boxes_;
  std::array<int, 3> cells_;
  int rank_;
  double march_;
  std::vector<std::uint8_t> foreignBins_; // piece_.binsReachedOutside(this rank's cells)
};

} // namespace schlieren
