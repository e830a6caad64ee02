// The scene's render through a rank's piece of nested levels, and the
// collectives that give the piece the whole's ambient index and bounds.
#include "render/RenderModes.h"
#include "schlieren/rays/LevelPieces.h"
#include "schlieren/render/RenderLevels.h"

#include <algorithm>
#include <cmath>

namespace schlieren {

RenderOutputs renderThrough(const DistributedMedium<LevelMedium>& medium, const Scene& scene,
                            const ResolvedScene& plan, const RenderOptions& options,
                            ProgressObserver* progress) {
  // One rank's warning (renderLevels').
  detail::warnOfUniformGridOptions(scene, options,
                                   "these levels use each level's spline derivative as it is.");
  return detail::renderMode(medium, scene, plan, options, progress);
}

double wholeLevelAmbient(PieceExchange& exchange, const LevelHierarchy& piece) {
  PieceExtent owned;
  owned.lo = piece.isPiece() ? piece.ownedLo : std::array<int, 3>{0, 0, 0};
  owned.hi = piece.isPiece() ? piece.ownedHi : piece.cells0;
  std::size_t count = 0;
  const ExactSum sum = levelFaceSum(piece, owned, count);
  constexpr std::size_t parts = ExactSum::kParts;
  std::vector<double> send(parts + 1);
  const std::array<double, parts> p = sum.parts();
  std::copy(p.begin(), p.end(), send.begin());
  send[parts] = double(count);
  const std::vector<double> all = exchange.allGather(send);
  ExactSum whole;
  double cells = 0;
  for (std::size_t r = 0; r + parts < all.size(); r += parts + 1) {
    whole.add(ExactSum::fromParts(all.data() + r));
    cells += all[r + parts];
  }
  return cells > 0 ? whole.value() / cells : 1.0;
}

std::array<double, 3> wholeLevelBounds(PieceExchange& exchange, LevelMedium& piece, int axis,
                                       DeflectionColumns& columns) {
  piece.setResiduals(exchange.allMax(piece.residuals()));
  columns = piece.deflectionColumns(axis);
  double lowest = 0;
  std::vector<double> v = piece.deflectionSlabs(axis, lowest);
  const std::size_t slabs = v.size(), cells = columns.across.size();
  v.insert(v.end(), columns.across.begin(), columns.across.end());
  v.insert(v.end(), columns.along.begin(), columns.along.end());
  v.push_back(-lowest);
  v.push_back(-columns.lowestIndex);
  v = exchange.allMax(v);
  for (std::size_t q = 0; q < cells; ++q) {
    columns.across[q] = float(v[slabs + q]);
    columns.along[q] = float(v[slabs + cells + q]);
  }
  columns.lowestIndex = -v.back();
  lowest = -v[v.size() - 2];
  v.resize(slabs);
  std::array<double, 3> bound{INFINITY, INFINITY, INFINITY};
  bound[std::size_t(std::min(std::max(axis, 0), 2))] = piece.boundOfSlabs(axis, v, lowest);
  return bound;
}

} // namespace schlieren
