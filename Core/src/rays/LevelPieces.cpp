#include "schlieren/rays/LevelPieces.h"

#include "schlieren/support/Error.h"

#include <algorithm>
#include <string>

namespace schlieren {

std::vector<PieceExtent> levelPieces(const LevelHierarchy& whole, int pieces) {
  return splitPieces(whole.cells0, pieces, 1);
}

LevelHierarchy cutLevels(const LevelHierarchy& whole, const PieceExtent& region) {
  for (int a = 0; a < 3; ++a)
    if (region.empty() || region.lo[a] < 0 || region.hi[a] > whole.cells0[std::size_t(a)])
      throw InvalidInput("the piece's level-0 cells " + std::to_string(region.lo[a]) + " .. " +
                         std::to_string(region.hi[a] - 1) + " along axis " + std::to_string(a) +
                         " are empty or outside the domain's 0 .. " +
                         std::to_string(whole.cells0[std::size_t(a)] - 1) +
                         ": cut a piece of levelPieces grown by withGhosts");
  LevelHierarchy piece = whole;
  piece.regionLo = region.lo;
  piece.regionHi = region.hi;
  long per = 1;
  for (std::size_t l = 0; l < whole.levels.size(); ++l, per *= whole.ratio) {
    std::vector<LevelBox>& out = piece.levels[l];
    out.clear();
    for (const LevelBox& b : whole.levels[l]) {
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
      c.n.reserve(std::size_t(c.cells[0]) * std::size_t(c.cells[1]) * std::size_t(c.cells[2]));
      for (int k = 0; k < c.cells[2]; ++k)
        for (int j = 0; j < c.cells[1]; ++j) {
          const std::size_t row = (std::size_t(c.lo[2] - b.lo[2] + k) * std::size_t(b.cells[1]) +
                                   std::size_t(c.lo[1] - b.lo[1] + j)) *
                                      std::size_t(b.cells[0]) +
                                  std::size_t(c.lo[0] - b.lo[0]);
          c.n.insert(c.n.end(), b.n.begin() + std::ptrdiff_t(row),
                     b.n.begin() + std::ptrdiff_t(row + std::size_t(c.cells[0])));
        }
      out.push_back(std::move(c));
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
