#include "schlieren/rays/GradedPieces.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace schlieren {

bool sampleMeetsRegion(const ScatteredSamples& s, std::size_t i, const LevelHierarchy& plan,
                       const PieceExtent& region) {
  double reach[3];
  sampleReach(s, i, reach);
  for (int a = 0; a < 3; ++a) {
    const double p = s.position[3 * i + std::size_t(a)];
    const double lo = plan.origin[a] + double(region.lo[a]) * plan.spacing0[a];
    const double hi = plan.origin[a] + double(region.hi[a]) * plan.spacing0[a];
    if (p + reach[a] < lo || p - reach[a] > hi) return false;
  }
  return true;
}

namespace {

// The fit's counts over the cells of box c (a level's, `per` of its cells to
// a level-0 cell) that the piece owns.
void countOwned(const LatticeFit& fit, const LevelBox& c, const LevelHierarchy& piece, long per,
                GradedFitCounts& counts) {
  long lo[3], hi[3];
  for (std::size_t a = 0; a < 3; ++a) {
    lo[a] = std::max(long(c.lo[a]), piece.ownedLo[a] * per) - c.lo[a];
    hi[a] = std::min(long(c.lo[a]) + c.cells[a], piece.ownedHi[a] * per) - c.lo[a];
    if (hi[a] <= lo[a]) return;
  }
  for (long k = lo[2]; k < hi[2]; ++k)
    for (long j = lo[1]; j < hi[1]; ++j)
      for (long i = lo[0]; i < hi[0]; ++i) {
        const std::uint8_t r = fit.reached[std::size_t(i + c.cells[0] * (j + c.cells[1] * k))];
        counts.reached += r != 0;
        counts.reduced += r == 2;
      }
}

} // namespace

GradedPiece fillGradedPiece(const ScatteredSamples& samples, const LevelHierarchy& plan,
                            const PieceExtent& region, const PieceExtent& owned, double reference,
                            const ExecutionSettings& ex, ProgressObserver* progress) {
  GradedPiece out;
  std::vector<std::vector<std::size_t>> from;
  out.levels = cutLevelBoxes(plan, region, owned, &from);
  const double total = out.levels.samples();
  double done = 0;
  long per = 1;
  for (std::size_t l = 0; l < out.levels.levels.size(); ++l, per *= plan.ratio)
    for (std::size_t k = 0; k < out.levels.levels[l].size(); ++k) {
      LevelBox& c = out.levels.levels[l][k];
      const LevelBox& whole = plan.levels[l][from[l][k]];
      const UniformGrid g = gradedBoxLattice(plan, int(l), whole);
      NodeBox nodes;
      for (std::size_t a = 0; a < 3; ++a) {
        nodes.lo[a] = c.lo[a] - whole.lo[a];
        nodes.dims[a] = c.cells[a];
      }
      const double cells = double(c.cells[0]) * double(c.cells[1]) * double(c.cells[2]);
      ProgressPart part(progress, done / total, (done + cells) / total);
      LatticeFit fit =
          fitLatticePiece(samples, g, nodes, reference, ex, progress ? &part : nullptr);
      if (fit.values.empty()) {
        out.cancelled = true;
        return out;
      }
      out.unreached += fit.unreached;
      countOwned(fit, c, out.levels, per, out.owned);
      c.n = std::move(fit.values);
      done += cells;
    }
  return out;
}

} // namespace schlieren
