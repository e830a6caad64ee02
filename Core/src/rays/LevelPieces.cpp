#include "schlieren/rays/LevelPieces.h"

#include "schlieren/support/Error.h"

#include <algorithm>
#include <string>

namespace schlieren {

std::vector<PieceExtent> levelPieces(const LevelHierarchy& whole, int pieces) {
  return splitPieces(whole.cells0, pieces, 1);
}

int levelGhostCells(int ratio) {
  const int r = std::max(ratio, 2);
  return (33 * r + r - 2) / (r - 1) + 4; // ceil(33 r / (r - 1)) + 4
}

PieceExtent levelRegion(const LevelHierarchy& whole, const PieceExtent& owned) {
  return withGhosts(owned, whole.cells0, levelGhostCells(whole.ratio));
}

std::vector<Box> levelOwnedBoxes(const LevelHierarchy& whole,
                                 const std::vector<PieceExtent>& owned) {
  std::vector<Box> boxes;
  for (const PieceExtent& e : owned) {
    if (e.empty()) {
      boxes.push_back({{1, 1, 1}, {0, 0, 0}});
      continue;
    }
    // As LevelMedium places its bounds: origin + cells * spacing.
    Box b;
    for (int a = 0; a < 3; ++a) {
      (a == 0   ? b.lo.x
       : a == 1 ? b.lo.y
                : b.lo.z) = whole.origin[a] + double(e.lo[a]) * whole.spacing0[a];
      (a == 0   ? b.hi.x
       : a == 1 ? b.hi.y
                : b.hi.z) = whole.origin[a] + double(e.hi[a]) * whole.spacing0[a];
    }
    boxes.push_back(b);
  }
  return boxes;
}

LevelHierarchy cutLevelBoxes(const LevelHierarchy& whole, const PieceExtent& region,
                             const PieceExtent& owned,
                             std::vector<std::vector<std::size_t>>* from) {
  for (int a = 0; a < 3; ++a)
    if (region.empty() || region.lo[a] < 0 || region.hi[a] > whole.cells0[std::size_t(a)])
      throw InvalidInput("the piece's level-0 cells " + std::to_string(region.lo[a]) + " .. " +
                         std::to_string(region.hi[a] - 1) + " along axis " + std::to_string(a) +
                         " are empty or outside the domain's 0 .. " +
                         std::to_string(whole.cells0[std::size_t(a)] - 1) +
                         ": cut a piece of levelPieces grown by withGhosts");
  LevelHierarchy piece;
  piece.origin = whole.origin;
  piece.spacing0 = whole.spacing0;
  piece.cells0 = whole.cells0;
  piece.ratio = whole.ratio;
  piece.faces = whole.faces;
  piece.levels.resize(whole.levels.size());
  piece.regionLo = region.lo;
  piece.regionHi = region.hi;
  piece.ownedLo = owned.empty() ? region.lo : owned.lo;
  piece.ownedHi = owned.empty() ? region.hi : owned.hi;
  piece.layout.resize(whole.levels.size());
  for (std::size_t l = 0; l < whole.levels.size(); ++l)
    for (const LevelBox& b : whole.levels[l])
      piece.layout[l].push_back({b.lo, b.cells, {}});
  if (from) from->assign(whole.levels.size(), {});
  long per = 1;
  for (std::size_t l = 0; l < whole.levels.size(); ++l, per *= whole.ratio) {
    for (std::size_t k = 0; k < whole.levels[l].size(); ++k) {
      const LevelBox& b = whole.levels[l][k];
      LevelBox c;
      bool empty = false;
      for (std::size_t a = 0; a < 3; ++a) {
        const long lo = std::max(long(b.lo[a]), region.lo[a] * per),
                   hi = std::min(long(b.lo[a]) + b.cells[a], region.hi[a] * per);
        empty = empty || hi <= lo;
        c.lo[a] = int(lo);
        c.cells[a] = int(hi - lo);
      }
      if (empty) continue;
      piece.levels[l].push_back(std::move(c));
      if (from) (*from)[l].push_back(k);
    }
  }
  return piece;
}

LevelHierarchy cutLevels(const LevelHierarchy& whole, const PieceExtent& region,
                         const PieceExtent& owned) {
  std::vector<std::vector<std::size_t>> from;
  LevelHierarchy piece = cutLevelBoxes(whole, region, owned, &from);
  for (std::size_t l = 0; l < piece.levels.size(); ++l)
    for (std::size_t k = 0; k < piece.levels[l].size(); ++k) {
      const LevelBox& b = whole.levels[l][from[l][k]];
      LevelBox& c = piece.levels[l][k];
      if (b.n.size() != std::size_t(b.cells[0]) * std::size_t(b.cells[1]) * std::size_t(b.cells[2]))
        throw InvalidInput("level " + std::to_string(l) + "'s box at cells " +
                           std::to_string(b.lo[0]) + " " + std::to_string(b.lo[1]) + " " +
                           std::to_string(b.lo[2]) + " meets the piece but holds " +
                           std::to_string(b.n.size()) +
                           " values: give every box that meets the piece's region its values");
      c.n.reserve(std::size_t(c.cells[0]) * std::size_t(c.cells[1]) * std::size_t(c.cells[2]));
      for (int k2 = 0; k2 < c.cells[2]; ++k2)
        for (int j = 0; j < c.cells[1]; ++j) {
          const std::size_t row = (std::size_t(c.lo[2] - b.lo[2] + k2) * std::size_t(b.cells[1]) +
                                   std::size_t(c.lo[1] - b.lo[1] + j)) *
                                      std::size_t(b.cells[0]) +
                                  std::size_t(c.lo[0] - b.lo[0]);
          c.n.insert(c.n.end(), b.n.begin() + std::ptrdiff_t(row),
                     b.n.begin() + std::ptrdiff_t(row + std::size_t(c.cells[0])));
        }
    }
  return piece;
}

ExactSum levelFaceSum(const LevelHierarchy& piece, const PieceExtent& owned, std::size_t& count) {
  ExactSum sum;
  count = 0;
  if (piece.levels.empty()) return sum;
  for (const LevelBox& b : piece.levels[0]) {
    std::size_t q = 0;
    for (int k = 0; k < b.cells[2]; ++k)
      for (int j = 0; j < b.cells[1]; ++j)
        for (int i = 0; i < b.cells[0]; ++i, ++q) {
          const int ijk[3] = {b.lo[0] + i, b.lo[1] + j, b.lo[2] + k};
          bool mine = true, face = false;
          for (int a = 0; a < 3; ++a) {
            mine = mine && ijk[a] >= owned.lo[a] && ijk[a] < owned.hi[a];
            face = face || ijk[a] == 0 || ijk[a] == piece.cells0[std::size_t(a)] - 1;
          }
          if (!mine || !face) continue;
          sum.add(b.n[q]);
          ++count;
        }
  }
  return sum;
}

} // namespace schlieren
