// Local beams: ranks (here threads, talking through an in-process exchange)
// each hold their own strips of the beam mesh and a halo, trace them through
// the distributed medium, refine them with the cut agreed over the ranks,
// deposit only their own beams in fixed point and sum the films. The image,
// its map, budget and counts must equal one process's to the bit.
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Schlieren.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/rays/PieceTrace.h"
#include "schlieren/scene/Accuracy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>

using namespace schlieren;

namespace {

// Collectives between threads: each call writes this rank's part, waits for
// every rank, reads, and waits again before the parts are reused.
class ThreadExchange final : public PieceExchange {
public:
  struct Shared {
    explicit Shared(int n) : ranks(n), parts(std::size_t(n)), scattered(std::size_t(n)) {}
    int ranks;
    std::mutex m;
    std::condition_variable cv;
    int arrived = 0;
    long generation = 0;
    std::vector<std::vector<double>> parts;
    std::vector<std::vector<double>> scattered;
    void wait() {
      std::unique_lock<std::mutex> lock(m);
      const long g = generation;
      if (++arrived == ranks) {
        arrived = 0;
        ++generation;
        cv.notify_all();
      } else {
        cv.wait(lock, [&] { return generation != g; });
      }
    }
  };
  ThreadExchange(Shared& s, int rank) : s_(s), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return s_.ranks; }
  std::vector<double> allGather(const std::vector<double>& mine) override { return gather(mine); }
  std::vector<double> allGatherV(const std::vector<double>& mine,
                                 const std::vector<std::size_t>&) override {
    return gather(mine);
  }
  std::vector<double> allMax(const std::vector<double>& mine) override {
    return reduce(mine, [](double a, double b) { return std::max(a, b); });
  }
  std::vector<double> allSum(const std::vector<double>& mine) override {
    return reduce(mine, [](double a, double b) { return a + b; });
  }
  std::vector<double> scatter(int root, const std::vector<std::vector<double>>& parts,
                              std::size_t) override {
    if (rank_ == root) s_.scattered = parts;
    s_.wait();
    std::vector<double> out = s_.scattered[std::size_t(rank_)];
    s_.wait();
    return out;
  }

private:
  std::vector<double> gather(const std::vector<double>& mine) {
    s_.parts[std::size_t(rank_)] = mine;
    s_.wait();
    std::vector<double> all;
    for (const auto& p : s_.parts)
      all.insert(all.end(), p.begin(), p.end());
    s_.wait();
    return all;
  }
  template <class Op> std::vector<double> reduce(const std::vector<double>& mine, const Op& op) {
    s_.parts[std::size_t(rank_)] = mine;
    s_.wait();
    std::vector<double> out = s_.parts[0];
    for (std::size_t r = 1; r < s_.parts.size(); ++r)
      for (std::size_t k = 0; k < out.size(); ++k)
        out[k] = op(out[k], s_.parts[r][k]);
    s_.wait();
    return out;
  }
  Shared& s_;
  int rank_;
};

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
  ThreadExchange::Shared shared(ranks);
  std::vector<RankRender> out(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r)
    threads.emplace_back([&, r] {
      ThreadExchange ex(shared, r);
      DistributedMedium<SplineMedium<float>> d(medium, ex, box, owned, medium.ambientIndex(), bound,
                                               0.0, nullptr);
      out[std::size_t(r)].image = render(d);
      out[std::size_t(r)].stats = d.stats();
    });
  for (auto& t : threads)
    t.join();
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
        std::size_t most = 0;
        for (const RankRender& run : runs)
          most = std::max(most, run.stats.heldVertices);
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
