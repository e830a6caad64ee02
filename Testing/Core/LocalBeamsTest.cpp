// Local beams: ranks (here threads, ThreadExchange.h)
// each hold their own strips of the beam mesh and a halo, trace the vertices
// they own through the distributed medium (the halo's results come from
// their owners), refine them with the cut agreed over the ranks,
// deposit only their own beams in fixed point and sum the films. The image,
// its map, budget and counts must equal one process's to the bit.
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Schlieren.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/rays/PieceTrace.h"
#include "schlieren/scene/Accuracy.h"

#include "ThreadExchange.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace schlieren;

namespace {

// A lens: a Gaussian bump of n on a 41 x 37 x 45 lattice 1 mm apart, whose
// caustic at 0.3 m folds the beams.
SplineMedium<float> lens() {
  UniformGrid g;
  g.dims = {41, 37, 45};
  g.spacing = {1e-3, 1e-3, 1e-3};
  std::vector<double> n(g.sampleCount());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const double x = (i - 20) * 1e-3, y = (j - 18) * 1e-3, z = (k - 22) * 1e-3;
        n[g.linearIndex(i, j, k)] = 1.0003 + 1e-2 * std::exp(-(x * x + y * y + z * z) / 3e-5);
      }
  return SplineMedium<float>(g, n.data(), n.size(), 1.0003);
}

ShadowgraphConfig config(Accuracy a, int axis) {
  ShadowgraphConfig cfg;
  cfg.axis = axis;
  cfg.width = 48;
  cfg.height = 40;
  cfg.screenDistance = 0.3;
  applyAccuracy(a, 1e-3, cfg);
  cfg.execution.threads = 1;
  return cfg;
}

struct RankRender {
  ShadowgraphImage image;
  PieceTraceStats stats;
};

// The render on `ranks` threads, the volume's owned boxes cut along `cutAxis`.
template <class Render>
std::vector<RankRender> onRanks(const SplineMedium<float>& medium, int ranks, int cutAxis,
                                const Render& render) {
  const Box box = medium.bounds();
  std::vector<Box> owned(std::size_t(ranks), box);
  for (int r = 0; r < ranks; ++r) {
    const double lo = box.lo[cutAxis], hi = box.hi[cutAxis];
    double* from = &owned[std::size_t(r)].lo.x;
    double* to = &owned[std::size_t(r)].hi.x;
    from[cutAxis] = lo + (hi - lo) * r / ranks;
    to[cutAxis] = r + 1 == ranks ? hi : lo + (hi - lo) * (r + 1) / ranks;
  }
  const std::array<double, 3> bound{medium.deflectionBound(0), medium.deflectionBound(1),
                                    medium.deflectionBound(2)};
  std::vector<RankRender> out(static_cast<std::size_t>(ranks));
  schlieren::testing::onRanks(ranks, [&](PieceExchange& ex) {
    DistributedMedium<SplineMedium<float>> d(medium, ex, box, owned, medium.ambientIndex(), bound,
                                             0.0, nullptr);
    out[std::size_t(ex.rank())].image = render(d);
    out[std::size_t(ex.rank())].stats = d.stats();
  });
  return out;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void expectSameImage(const ShadowgraphImage& one, const ShadowgraphImage& r, const char* what) {
  SCOPED_TRACE(what);
  EXPECT_TRUE(sameBits(one.irradiance, r.irradiance));
  EXPECT_TRUE(sameBits(one.deflection, r.deflection));
  EXPECT_TRUE(sameBits(one.opticalPathDifference, r.opticalPathDifference));
  EXPECT_EQ(one.power.source, r.power.source);
  EXPECT_EQ(one.power.sensed, r.power.sensed);
  EXPECT_EQ(one.power.blocked, r.power.blocked);
  EXPECT_EQ(one.power.outside, r.power.outside);
  EXPECT_EQ(one.vertices, r.vertices);
  EXPECT_EQ(one.beams, r.beams);
  EXPECT_EQ(one.tracedRays, r.tracedRays);
  EXPECT_EQ(one.foldedBeams, r.foldedBeams);
  EXPECT_EQ(one.vertexRays.exited, r.vertexRays.exited);
  EXPECT_EQ(one.refinementLevels, r.refinementLevels);
}

} // namespace

TEST(LocalBeams, EveryPresetGivesOneProcesssFilmOnTwoToFourRanks) {
  const SplineMedium<float> medium = lens();
  for (Accuracy a : {Accuracy::Draft, Accuracy::Standard, Accuracy::Reference}) {
    const ShadowgraphConfig cfg = config(a, 2);
    const ShadowgraphImage one = renderShadowgraph(medium, cfg);
    ASSERT_GT(one.tracedRays, one.beams / 2); // refined: more rays than the lattice's
    ASSERT_GT(one.foldedBeams, 0u);           // past the caustic
    for (int ranks : {2, 3, 4})
      for (int cut : {2, 0}) {
        const auto runs =
            onRanks(medium, ranks, cut, [&](const auto& d) { return renderShadowgraph(d, cfg); });
        for (const RankRender& run : runs)
          expectSameImage(one, run.image, "shadowgraph");
        // Each rank held its own strips and a halo: less than the whole mesh
        // on 3 and 4 ranks, whose middle ranks' halos do not reach its ends.
        std::size_t most = 0, launched = 0;
        for (const RankRender& run : runs) {
          most = std::max(most, run.stats.heldVertices);
          launched += run.stats.launchedRays;
        }
        // Each vertex ray traced once, by its vertex's owner (the halo's
        // results come from their owners, none left for its holder to
        // trace): the ranks launch one process's rays.
        EXPECT_EQ(launched, one.tracedRays) << ranks << " ranks, cut " << cut;
        if (ranks >= 3 && a == Accuracy::Standard) {
          EXPECT_LT(most, one.vertices);
        }
      }
  }
}

TEST(LocalBeams, SchlierenAndItsSampledSourceGiveOneProcesssFilm) {
  const SplineMedium<float> medium = lens();
  SchlierenSetup bench; // a knife edge
  for (bool sampled : {false, true}) {
    const ShadowgraphConfig cfg = config(Accuracy::Draft, 2);
    SchlierenSetup b = bench;
    if (sampled) {
      b.source.model = SourceModel::Sampled;
      b.source.samples = 16;
    }
    const ShadowgraphImage one = renderSchlieren(medium, cfg, b);
    const auto runs =
        onRanks(medium, 3, 2, [&](const auto& d) { return renderSchlieren(d, cfg, b); });
    for (const RankRender& run : runs)
      expectSameImage(one, run.image, sampled ? "sampled" : "schlieren");
  }
}

// A traced source map (SourceMapTraced; a sampled source's too): each rank
// traces the pixel rows in its own strips, one process's map to the bit.
TEST(LocalBeams, TracedMapSharesItsRowsOverRanks) {
  const SplineMedium<float> medium = lens();
  ShadowgraphConfig traced = config(Accuracy::Draft, 2);
  traced.sourceMapTraced = true;
  ShadowgraphConfig none = traced;
  none.sourceMap = false;
  const ShadowgraphImage one = renderShadowgraph(medium, traced);
  ASSERT_EQ(one.deflection.size(), 2u * 48u * 40u);
  for (int ranks : {2, 3, 4}) {
    const auto withMap =
        onRanks(medium, ranks, 2, [&](const auto& d) { return renderShadowgraph(d, traced); });
    const auto without =
        onRanks(medium, ranks, 2, [&](const auto& d) { return renderShadowgraph(d, none); });
    std::size_t mapRays = 0;
    for (int r = 0; r < ranks; ++r) {
      expectSameImage(one, withMap[std::size_t(r)].image, "traced map");
      const std::size_t mine =
          withMap[std::size_t(r)].stats.launchedRays - without[std::size_t(r)].stats.launchedRays;
      EXPECT_LT(mine, 48u * 40u) << "rank " << r << " of " << ranks;
      mapRays += mine;
    }
    EXPECT_EQ(mapRays, 48u * 40u) << ranks << " ranks";
  }
}
