// The levels traced over ranks (threads standing in for them): each rank
// builds its piece's medium with the whole's ambient index and bounds
// (wholeLevelAmbient, wholeLevelBounds) and the film through
// DistributedMedium<LevelMedium> is the one rank's film to the bit, with
// light crossing every cut.
#include "schlieren/rays/LevelPieces.h"
#include "schlieren/render/RenderLevels.h"

#include "LevelFields.h"
#include "ThreadExchange.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

using namespace schlieren;
using schlieren::testing::longLevels;
using schlieren::testing::onRanks;

namespace {

struct RankFilm {
  std::vector<double> irradiance;
  PieceTraceStats stats;
  double samples = 0;
};

// Rank `ex.rank()`'s render of its piece; the film is rank 0's.
RankFilm renderPiece(const Scene& scene, const LevelHierarchy& whole, PieceExchange& ex) {
  const std::vector<PieceExtent> owned = levelPieces(whole, ex.size());
  const PieceExtent& own = owned[std::size_t(ex.rank())];
  const LevelHierarchy piece = cutLevels(whole, levelRegion(whole, own), own);
  const ResolvedScene plan = planLevels(scene, piece, {0, 0, 0});
  const double ambient = wholeLevelAmbient(ex, piece);
  LevelMedium medium(piece, ambient);
  DeflectionColumns columns;
  const std::array<double, 3> bound = wholeLevelBounds(ex, medium, plan.config.axis, columns);
  PieceExtent all;
  all.hi = whole.cells0;
  const Box global = levelOwnedBoxes(whole, {all})[0];
  DistributedMedium<LevelMedium> d(medium, ex, global, levelOwnedBoxes(whole, owned), ambient,
                                   bound, 2 * whole.spacing0.x, nullptr);
  d.setColumns(columns);
  const RenderOutputs out = renderThrough(d, scene, plan, RenderOptions{}, nullptr);
  return {out.image.irradiance, d.stats(), piece.samples()};
}

void expectTheOneRanksFilm(const Scene& scene) {
  const LevelHierarchy whole = longLevels();
  const RenderOutputs one = renderLevels(scene, whole, RenderOptions{});
  double contrast = 0;
  for (double v : one.image.irradiance)
    contrast = std::max(contrast, std::fabs(v - 1));
  EXPECT_GT(contrast, 1e-3) << "the features must show";
  for (int ranks : {2, 3, 4}) {
    std::vector<RankFilm> films(static_cast<std::size_t>(ranks));
    onRanks(ranks, [&](PieceExchange& ex) {
      films[std::size_t(ex.rank())] = renderPiece(scene, whole, ex);
    });
    const std::vector<double>& got = films[0].irradiance;
    ASSERT_EQ(got.size(), one.image.irradiance.size());
    double worst = 0;
    for (std::size_t i = 0; i < got.size(); ++i)
      worst = std::max(worst, std::fabs(got[i] - one.image.irradiance[i]));
    EXPECT_EQ(worst, 0.0) << ranks << " ranks";
    std::size_t handed = 0;
    for (const RankFilm& f : films) {
      handed += f.stats.handedOff;
      // On 3 ranks the middle piece's ghosts reach both faces of the 200 cells.
      if (ranks != 3) {
        EXPECT_LT(f.samples, whole.samples()) << "a rank held every level's samples";
      }
    }
    EXPECT_GT(handed, 0u) << "the light must cross the cuts";
  }
}

TEST(LevelPieceRender, AShadowgraphAlongTheCutsIsTheOneRanksFilm) {
  Scene scene;
  scene.mode = ImagingMode::Shadowgraph;
  scene.viewAxis = 0; // +X: every ray crosses every cut
  scene.screenDistance = 0.5;
  scene.imageResolution = {40, 32}; // 4 bands of rows: one for each of 4 ranks
  expectTheOneRanksFilm(scene);
}

TEST(LevelPieceRender, AZoomedSchlierenFilmIsTheOneRanksFilm) {
  Scene scene;
  scene.mode = ImagingMode::Schlieren;
  scene.viewAxis = 0;
  scene.imageResolution = {32, 32};               // 4 bands of rows: one for each of 4 ranks
  scene.imageWindow = {-0.04, -0.03, 0.03, 0.03}; // launches by the columns' bounds
  expectTheOneRanksFilm(scene);
}

} // namespace
