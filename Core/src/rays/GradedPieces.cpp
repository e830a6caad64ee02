#include "schlieren/rays/GradedPieces.h"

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

GradedPiece fillGradedPiece(const ScatteredSamples& samples, const LevelHierarchy& plan,
                            const PieceExtent& region, const PieceExtent& owned, double reference,
                            const ExecutionSettings& ex, ProgressObserver* progress) {
  GradedPiece out;
  std::vector<std::vector<std::size_t>> from;
  out.levels = cutLevelBoxes(plan, region, owned, &from);
  const double total = out.levels.samples();
  double done = 0;
  for (std::size_t l = 0; l < out.levels.levels.size(); ++l)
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
      c.n = std::move(fit.values);
      done += cells;
    }
  return out;
}

} // namespace schlieren
