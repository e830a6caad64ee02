#include "SchlierenGradedPieces.h"

#include "SchlierenScatteredPieces.h"

#include "schlieren/medium/GradedLevels.h"
#include "schlieren/rays/GradedPieces.h"
#include "schlieren/render/RenderLevels.h"
#include "schlieren/support/Memory.h"

#include <algorithm>
#include <cstdint>
#include <exception>
#include <sstream>
#include <utility>

namespace schlierenvtk {

namespace {

// Collective: the union of every rank's bricks, level by level, up to the
// first level no rank asks for.
schlieren::GradedBricks MergedBricks(ControllerExchange& exchange,
                                     const schlieren::GradedBricks& mine, int maxLevels) {
  schlieren::GradedBricks merged;
  for (std::size_t l = 0; l + 1 < std::size_t(maxLevels); ++l) {
    std::vector<double> own;
    if (l < mine.size())
      for (std::uint64_t b : mine[l])
        own.push_back(double(b)); // brick indices are far below 2^53
    const std::vector<double> all = AllGatherAny(exchange, own);
    if (all.empty()) break;
    std::vector<std::uint64_t> level(all.size());
    std::transform(all.begin(), all.end(), level.begin(),
                   [](double b) { return std::uint64_t(b); });
    std::sort(level.begin(), level.end());
    level.erase(std::unique(level.begin(), level.end()), level.end());
    merged.push_back(std::move(level));
  }
  return merged;
}

} // namespace

GradedPieces FitGradedPieces(ControllerExchange& exchange, schlieren::ScatteredSamples mine,
                             const schlieren::Box& bounds, double spacing, int maxLevels,
                             double reference, const std::string& kind, bool countSamples,
                             double& sentSamples, double& sentBytes) {
  GradedPieces out;
  std::string problem;
  schlieren::LevelHierarchy shape;
  schlieren::GradedBricks bricks;
  try {
    shape = schlieren::gradedShape(bounds, spacing);
    bricks = schlieren::gradedBricks(mine, shape, maxLevels);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  const schlieren::GradedBricks merged = MergedBricks(exchange, bricks, maxLevels);
  bricks = {};
  try {
    shape = schlieren::layGradedLevels(std::move(shape), merged);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  const int ranks = exchange.size();
  const std::size_t me = std::size_t(exchange.rank());
  out.Owned = schlieren::levelPieces(shape, ranks);
  for (const schlieren::PieceExtent& e : out.Owned)
    if (e.empty()) {
      out.Reason = "level 0's cells are too few to give every rank a piece: the levels are "
                   "fitted on rank 0";
      return out;
    }
  std::vector<schlieren::PieceExtent> regions;
  for (const schlieren::PieceExtent& e : out.Owned)
    regions.push_back(schlieren::levelRegion(shape, e));
  const auto targets = [&](std::size_t i, std::vector<int>& to) {
    for (std::size_t r = 0; r < regions.size(); ++r)
      if (schlieren::sampleMeetsRegion(mine, i, shape, regions[r])) to.push_back(int(r));
  };
  const schlieren::ScatteredSamples near =
      RouteSamples(exchange, mine, targets, countSamples, sentSamples, sentBytes);
  mine = {};
  schlieren::GradedPiece fit;
  try {
    const schlieren::LevelHierarchy boxes =
        schlieren::cutLevelBoxes(shape, regions[me], out.Owned[me]);
    std::ostringstream what;
    what << "reconstructing this rank's piece of the " << kind << " on " << shape.levels.size()
         << " levels of " << long(schlieren::gradedCells(boxes))
         << " cells (ReconstructionLevels; 1: one lattice)";
    schlieren::checkMemory(double(near.size()) * 8.0 * 8.0 +
                               schlieren::estimatedGradedBytes(boxes, near) +
                               schlieren::estimatedLevelBuildBytes(boxes),
                           what.str());
    fit = schlieren::fillGradedPiece(near, shape, regions[me], out.Owned[me], reference);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  out.Held = exchange.allGather({double(near.size()), fit.levels.samples()});
  if (exchange.allMax({double(fit.unreached)})[0] > 0) {
    out.Reason = "cells of the levels that no sample reaches: the levels are fitted on rank 0";
    return out;
  }
  const std::vector<double> counts = exchange.allSum({fit.owned.reached, fit.owned.reduced});
  out.ReducedText = schlieren::reducedFitWarning(counts[1], counts[0], "level cells"); // exact
  out.Shape = std::move(shape);
  out.Piece = std::move(fit.levels);
  out.Fitted = true;
  return out;
}

} // namespace schlierenvtk
