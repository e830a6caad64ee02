#include "schlieren/medium/GradedLevels.h"

#include "schlieren/medium/ValidMask.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

namespace schlieren {

namespace {

using Index3 = std::array<long, 3>;

// One level's mask of bricks: brick b spans cells [kGradedBrick b, ...), the
// last one per axis to the level's domain (so every brick has >= 8 cells).
struct BrickMask {
  Index3 cells{0, 0, 0};  // the level's domain
  Index3 bricks{0, 0, 0}; // per axis
  std::vector<unsigned char> on;
  std::size_t at(long i, long j, long k) const {
    return std::size_t(i + bricks[0] * (j + bricks[1] * k));
  }
  long brickOfCell(int a, long c) const {
    return std::clamp(c / kGradedBrick, 0L, bricks[std::size_t(a)] - 1);
  }
  long firstCell(int, long b) const { return b * kGradedBrick; }
  long endCell(int a, long b) const {
    return b + 1 == bricks[std::size_t(a)] ? cells[std::size_t(a)] : (b + 1) * kGradedBrick;
  }
};

// `flags` false: the mask's shape only (no flag per brick).
BrickMask emptyMask(const Index3& cells, bool flags = true) {
  BrickMask m;
  m.cells = cells;
  for (std::size_t a = 0; a < 3; ++a)
    m.bricks[a] = std::max(1L, cells[a] / kGradedBrick);
  if (flags) m.on.assign(std::size_t(m.bricks[0] * m.bricks[1] * m.bricks[2]), 0);
  return m;
}

// The mask grown by one brick (26 neighbours).
BrickMask grown(const BrickMask& m) {
  BrickMask g = m;
  for (long k = 0; k < m.bricks[2]; ++k)
    for (long j = 0; j < m.bricks[1]; ++j)
      for (long i = 0; i < m.bricks[0]; ++i) {
        if (!m.on[m.at(i, j, k)]) continue;
        for (long dk = std::max(0L, k - 1); dk <= std::min(m.bricks[2] - 1, k + 1); ++dk)
          for (long dj = std::max(0L, j - 1); dj <= std::min(m.bricks[1] - 1, j + 1); ++dj)
            for (long di = std::max(0L, i - 1); di <= std::min(m.bricks[0] - 1, i + 1); ++di)
              g.on[g.at(di, dj, dk)] = 1;
      }
  return g;
}

// The coarser level's bricks under every brick of `fine` (ratio 2) set in `coarse`.
void markParents(const BrickMask& fine, BrickMask& coarse) {
  for (long k = 0; k < fine.bricks[2]; ++k)
    for (long j = 0; j < fine.bricks[1]; ++j)
      for (long i = 0; i < fine.bricks[0]; ++i) {
        if (!fine.on[fine.at(i, j, k)]) continue;
        const long b[3] = {i, j, k};
        Index3 lo, hi;
        for (int a = 0; a < 3; ++a) {
          lo[std::size_t(a)] = coarse.brickOfCell(a, fine.firstCell(a, b[a]) / 2);
          hi[std::size_t(a)] = coarse.brickOfCell(a, (fine.endCell(a, b[a]) + 1) / 2 - 1);
        }
        for (long z = lo[2]; z <= hi[2]; ++z)
          for (long y = lo[1]; y <= hi[1]; ++y)
            for (long x = lo[0]; x <= hi[0]; ++x)
              coarse.on[coarse.at(x, y, z)] = 1;
      }
}

// The set bricks as few disjoint boxes: from each brick not yet taken, in
// order, a run along x, grown along y, then along z, while every brick it
// would add is set and free.
std::vector<LevelBox> boxesOf(const BrickMask& m) {
  std::vector<unsigned char> taken(m.on.size(), 0);
  auto freeAndOn = [&](long i, long j, long k) {
    const std::size_t q = m.at(i, j, k);
    return m.on[q] && !taken[q];
  };
  std::vector<LevelBox> boxes;
  for (long k = 0; k < m.bricks[2]; ++k)
    for (long j = 0; j < m.bricks[1]; ++j)
      for (long i = 0; i < m.bricks[0]; ++i) {
        if (!freeAndOn(i, j, k)) continue;
        long i1 = i + 1, j1 = j + 1, k1 = k + 1;
        while (i1 < m.bricks[0] && freeAndOn(i1, j, k))
          ++i1;
        auto rowFree = [&](long y, long z) {
          for (long x = i; x < i1; ++x)
            if (!freeAndOn(x, y, z)) return false;
          return true;
        };
        while (j1 < m.bricks[1] && rowFree(j1, k))
          ++j1;
        auto planeFree = [&](long z) {
          for (long y = j; y < j1; ++y)
            if (!rowFree(y, z)) return false;
          return true;
        };
        while (k1 < m.bricks[2] && planeFree(k1))
          ++k1;
        for (long z = k; z < k1; ++z)
          for (long y = j; y < j1; ++y)
            for (long x = i; x < i1; ++x)
              taken[m.at(x, y, z)] = 1;
        const long lo[3] = {i, j, k}, hi[3] = {i1, j1, k1};
        LevelBox box;
        for (int a = 0; a < 3; ++a) {
          box.lo[std::size_t(a)] = int(m.firstCell(a, lo[a]));
          box.cells[std::size_t(a)] = int(m.endCell(a, hi[a] - 1) - m.firstCell(a, lo[a]));
        }
        boxes.push_back(std::move(box));
      }
  return boxes;
}

} // namespace

double sampleSpacing(const ScatteredSamples& s, std::size_t i) {
  const double* e = &s.extent[3 * i];
  return std::sqrt(s.volume[i] / std::max({e[0], e[1], e[2]}));
}

double fineSampleSpacing(const ScatteredSamples& s) {
  if (s.size() == 0) return 0.0;
  std::vector<double> length(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    length[i] = sampleSpacing(s, i);
  const std::size_t k = s.size() / 20;
  std::nth_element(length.begin(), length.begin() + long(k), length.end());
  return length[k];
}

bool samplesAreGraded(const ScatteredSamples& s) {
  return s.size() > 0 && fineSampleSpacing(s) < typicalSampleSpacing(s) / kGradedSpread;
}

LevelHierarchy gradedShape(const Box& bounds, double spacing0) {
  if (!(std::isfinite(spacing0) && spacing0 > 0))
    throw InvalidInput("the graded levels' coarse spacing must be finite and > 0");
  LevelHierarchy h;
  h.ratio = 2;
  h.origin = bounds.lo;
  // A graded mesh's faces are where its wall usually lies: the splines go on
  // as cubics there, keeping the wall layer's slope and curvature (the 100:1
  // benchmark's film errs 5.7 times more with linear ends, more mirrored).
  h.faces = LineEnd::ExactCubic;
  double step[3];
  for (int a = 0; a < 3; ++a) {
    const double extent = bounds.hi[a] - bounds.lo[a];
    if (!(extent > 0))
      throw InvalidInput(
          "the data's cells have no extent along one axis (a surface, not a volume)");
    h.cells0[std::size_t(a)] = int(std::max(4.0, latticeCells(extent, spacing0)));
    step[a] = extent / h.cells0[std::size_t(a)];
  }
  h.spacing0 = {step[0], step[1], step[2]};
  LevelBox whole;
  whole.cells = h.cells0;
  h.levels.push_back({whole});
  return h;
}

GradedBricks gradedBricks(const ScatteredSamples& s, const LevelHierarchy& shape, int maxLevels) {
  if (maxLevels < 1 || maxLevels > kMaxGradedLevels)
    throw InvalidInput("ReconstructionLevels: at most " + std::to_string(maxLevels) +
                       " levels asked for; give 1 .. " + std::to_string(kMaxGradedLevels));
  const double h0 = std::min({shape.spacing0.x, shape.spacing0.y, shape.spacing0.z});
  std::vector<double> length(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    length[i] = sampleSpacing(s, i);
  GradedBricks bricks(std::size_t(maxLevels - 1));
  for (int l = 1; l < maxLevels; ++l) {
    const double scale = std::ldexp(1.0, l);
    const double coarser = h0 / std::ldexp(1.0, l - 1);
    const BrickMask m = emptyMask({long(shape.cells0[0] * scale), long(shape.cells0[1] * scale),
                                   long(shape.cells0[2] * scale)},
                                  false);
    std::vector<std::uint64_t>& on = bricks[std::size_t(l - 1)];
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!(length[i] < kGradedRefine * coarser)) continue;
      long b[3];
      for (int a = 0; a < 3; ++a) {
        const double u =
            (s.position[3 * i + std::size_t(a)] - shape.origin[a]) / (shape.spacing0[a] / scale);
        b[a] = m.brickOfCell(
            a, long(std::clamp(std::floor(u), 0.0, double(m.cells[std::size_t(a)] - 1))));
      }
      on.push_back(std::uint64_t(m.at(b[0], b[1], b[2])));
    }
    std::sort(on.begin(), on.end());
    on.erase(std::unique(on.begin(), on.end()), on.end());
    if (on.empty()) break; // a sample finer than level l is finer than level l - 1
  }
  return bricks;
}

LevelHierarchy layGradedLevels(LevelHierarchy h, const GradedBricks& bricks) {
  // Each level's own bricks (those up to the first level none asks for),
  // grown by one brick.
  std::vector<BrickMask> masks;
  for (std::size_t l = 0; l < bricks.size() && !bricks[l].empty(); ++l) {
    const double scale = std::ldexp(1.0, int(l) + 1);
    BrickMask m = emptyMask(
        {long(h.cells0[0] * scale), long(h.cells0[1] * scale), long(h.cells0[2] * scale)});
    for (std::uint64_t b : bricks[l]) {
      if (b >= m.on.size()) throw InvalidInput("a graded level's brick lies outside its level");
      m.on[std::size_t(b)] = 1;
    }
    masks.push_back(grown(m));
  }
  // Nested: each level holds the bricks under the next finer one.
  for (std::size_t l = masks.size(); l-- > 1;)
    markParents(masks[l], masks[l - 1]);
  h.levels.resize(1 + masks.size());
  for (std::size_t l = 0; l < masks.size(); ++l)
    h.levels[l + 1] = boxesOf(masks[l]);
  return h;
}

LevelHierarchy planGradedLevels(const ScatteredSamples& s, const Box& bounds, double spacing0,
                                int maxLevels) {
  const LevelHierarchy shape = gradedShape(bounds, spacing0);
  return layGradedLevels(shape, gradedBricks(s, shape, maxLevels));
}

UniformGrid gradedBoxLattice(const LevelHierarchy& plan, int level, const LevelBox& box) {
  const Vec3 h = plan.spacing(level);
  UniformGrid g;
  g.centering = Centering::Point;
  g.dims = box.cells;
  g.spacing = h;
  g.origin = {plan.origin.x + (box.lo[0] + 0.5) * h.x, plan.origin.y + (box.lo[1] + 0.5) * h.y,
              plan.origin.z + (box.lo[2] + 0.5) * h.z};
  return g;
}

double gradedCells(const LevelHierarchy& plan) {
  double cells = 0;
  for (const auto& level : plan.levels)
    for (const LevelBox& b : level)
      cells += double(b.cells[0]) * double(b.cells[1]) * double(b.cells[2]);
  return cells;
}

double estimatedGradedBytes(const LevelHierarchy& plan, const ScatteredSamples& s) {
  // One box's fit in flight: the one of most cells (its lattice and its
  // bins; a finer box of fewer cells may hold more bins' references).
  double largest = 0;
  const LevelBox* most = nullptr;
  int level = 0;
  for (std::size_t l = 0; l < plan.levels.size(); ++l)
    for (const LevelBox& b : plan.levels[l]) {
      const double c = double(b.cells[0]) * double(b.cells[1]) * double(b.cells[2]);
      if (c <= largest) continue;
      largest = c;
      most = &b;
      level = int(l);
    }
  if (!most) return 0.0;
  const UniformGrid g = gradedBoxLattice(plan, level, *most);
  return gradedCells(plan) * 8.0 + estimatedFitBytes(s, g, NodeBox{{0, 0, 0}, g.dims});
}

bool fillGradedLevels(const ScatteredSamples& s, LevelHierarchy& plan, const ExecutionSettings& ex,
                      ProgressObserver* progress, GradedFitCounts* counts) {
  const double total = gradedCells(plan);
  double done = 0;
  for (std::size_t l = 0; l < plan.levels.size(); ++l) {
    for (LevelBox& box : plan.levels[l]) {
      const UniformGrid g = gradedBoxLattice(plan, int(l), box);
      const double cells = double(g.sampleCount());
      ProgressPart part(progress, done / total, (done + cells) / total);
      LatticeFit fit = fitOnLattice(s, g, ex, progress ? &part : nullptr);
      if (fit.values.empty()) return false;
      if (counts) {
        counts->reached += double(fit.values.size() - fit.unreached);
        counts->reduced += double(fit.reduced);
      }
      if (fit.unreached == fit.values.size()) {
        // No sample reaches the box (it lies in a gap): the samples' mean.
        double mean = 0;
        for (double v : s.value)
          mean += v;
        std::fill(fit.values.begin(), fit.values.end(), mean / double(s.size()));
      } else if (fit.unreached > 0) {
        fillMaskedSamples(g.dims, fit.reached.data(), fit.values.data(), ex);
      }
      box.n = std::move(fit.values);
      done += cells;
    }
  }
  return true;
}

} // namespace schlieren
