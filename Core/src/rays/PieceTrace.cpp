#include "schlieren/rays/PieceTrace.h"

#include <algorithm>
#include <cmath>

namespace schlieren {

namespace {

void splitBlock(const PieceExtent& block, int first, int count, int align,
                std::vector<PieceExtent>& out) {
  if (count == 1) {
    out[std::size_t(first)] = block;
    return;
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (block.hi[a] - block.lo[a] > block.hi[axis] - block.lo[axis]) axis = a;
  const int lo = block.lo[axis], hi = block.hi[axis];
  const int left = count / 2;
  // In proportion to the pieces each side, rounded to a multiple of align,
  // with at least align samples on each side.
  const double ideal = lo + double(hi - lo) * left / count;
  const int lowest = (lo + 2 * align - 1) / align * align, highest = (hi - align) / align * align;
  if (lowest > highest) {
    out[std::size_t(first)] = block; // too thin to split: the others stay empty
    return;
  }
  const int cut = std::min(std::max(int(std::lround(ideal / align)) * align, lowest), highest);
  PieceExtent a = block, b = block;
  a.hi[axis] = cut;
  b.lo[axis] = cut;
  splitBlock(a, first, left, align, out);
  splitBlock(b, first + left, count - left, align, out);
}

} // namespace

std::vector<PieceExtent> splitPieces(const std::array<int, 3>& dims, int pieces, int align) {
  std::vector<PieceExtent> out(std::size_t(std::max(pieces, 1)));
  PieceExtent whole;
  whole.hi = dims;
  splitBlock(whole, 0, int(out.size()), std::max(align, 1), out);
  return out;
}

PieceExtent withGhosts(const PieceExtent& e, const std::array<int, 3>& dims, int ghosts) {
  if (e.empty()) return e;
  PieceExtent g = e;
  for (int a = 0; a < 3; ++a) {
    g.lo[a] = std::max(0, e.lo[a] - ghosts);
    g.hi[a] = std::min(dims[a], e.hi[a] + ghosts);
  }
  return g;
}

namespace detail {

void packPieceRay(const PieceRay& p, std::vector<double>& out) {
  const double v[kPieceRayDoubles] = {p.y.r.x, p.y.r.y, p.y.r.z, p.y.d.x,         p.y.d.y,
                                      p.y.d.z, p.y.opl, p.h,     double(p.steps), double(p.id)};
  out.insert(out.end(), v, v + kPieceRayDoubles);
}

PieceRay unpackPieceRay(const double* v) {
  PieceRay p;
  p.y = {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, v[6]};
  p.h = v[7];
  p.steps = std::uint32_t(v[8]);
  p.id = std::uint64_t(v[9]);
  return p;
}

std::vector<PieceRay> exchangeRays(PieceExchange& ex, const std::vector<std::vector<PieceRay>>& out,
                                   bool abort, std::size_t finished, std::size_t waiting,
                                   bool& cancelled, std::size_t& finishedAll,
                                   std::size_t& handedAll, std::size_t& waitingAll,
                                   PieceTraceStats& stats) {
  const std::size_t n = std::size_t(ex.size()), me = std::size_t(ex.rank()), row = n + 3;
  std::vector<double> counts(row);
  for (std::size_t r = 0; r < n; ++r)
    counts[r] = double(out[r].size());
  counts[n] = abort ? 1.0 : 0.0;
  counts[n + 1] = double(finished);
  counts[n + 2] = double(waiting);
  const std::vector<double> all = ex.allGather(counts);
  cancelled = false;
  finishedAll = handedAll = waitingAll = 0;
  for (std::size_t s = 0; s < n; ++s) {
    cancelled = cancelled || all[s * row + n] != 0;
    finishedAll += std::size_t(all[s * row + n + 1]);
    waitingAll += std::size_t(all[s * row + n + 2]);
    for (std::size_t r = 0; r < n; ++r)
      handedAll += std::size_t(all[s * row + r]);
  }
  std::vector<PieceRay> received;
  if (cancelled || handedAll == 0) return received;
  for (std::size_t root = 0; root < n; ++root) {
    std::size_t sends = 0;
    for (std::size_t r = 0; r < n; ++r)
      sends += std::size_t(all[root * row + r]);
    if (sends == 0) continue;
    std::vector<std::vector<double>> parts;
    if (root == me) {
      parts.resize(n);
      for (std::size_t r = 0; r < n; ++r) {
        for (const PieceRay& p : out[r])
          packPieceRay(p, parts[r]);
        if (r != me) {
          stats.handedOff += out[r].size();
          stats.bytesSent += double(parts[r].size() * sizeof(double));
        }
      }
    }
    const std::size_t length = std::size_t(all[root * row + me]) * kPieceRayDoubles;
    const std::vector<double> got = ex.scatter(int(root), parts, length);
    for (std::size_t k = 0; k + kPieceRayDoubles <= got.size(); k += kPieceRayDoubles)
      received.push_back(unpackPieceRay(got.data() + k));
  }
  stats.received += received.size();
  return received;
}

namespace {
// One exchange of rays between the ranks, outside the trace's rounds: its
// traffic counts as bytes sent, not as hand-overs.
std::vector<PieceRay> sendRays(PieceExchange& ex, const std::vector<std::vector<PieceRay>>& out,
                               std::size_t& total, PieceTraceStats& stats) {
  const std::size_t handedOff = stats.handedOff, received = stats.received;
  bool cancelled;
  std::size_t finishedAll, waitingAll;
  std::vector<PieceRay> in =
      exchangeRays(ex, out, false, 0, 0, cancelled, finishedAll, total, waitingAll, stats);
  stats.handedOff = handedOff;
  stats.received = received;
  return in;
}
} // namespace

std::vector<PieceRay> routeToEntries(PieceExchange& ex,
                                     const std::vector<std::vector<PieceRay>>& entering,
                                     std::size_t& total, PieceTraceStats& stats) {
  return sendRays(ex, entering, total, stats);
}

std::vector<PieceRay> startingByCells(const PieceOwner& cells, const Box& global, PieceExchange& ex,
                                      const RayBatch& rays, std::size_t& total) {
  constexpr std::size_t kRayDoubles = 7;
  std::vector<double> mine;
  mine.reserve(kRayDoubles * rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Ray r = rays.get(i);
    const double v[kRayDoubles] = {r.r.x, r.r.y, r.r.z, r.w.x, r.w.y, r.w.z, r.opl};
    mine.insert(mine.end(), v, v + kRayDoubles);
  }
  const std::vector<double> counts = ex.allGather({double(rays.size())});
  const std::size_t ranks = counts.size();
  std::vector<std::size_t> lengths(ranks), first(ranks + 1, 0);
  for (std::size_t r = 0; r < ranks; ++r) {
    lengths[r] = std::size_t(counts[r]) * kRayDoubles;
    first[r + 1] = first[r] + std::size_t(counts[r]);
  }
  const std::vector<double> all = ex.allGatherV(mine, lengths);
  RayBatch every;
  every.resize(first[ranks]);
  for (std::size_t k = 0; k < first[ranks]; ++k) {
    const double* v = all.data() + kRayDoubles * k;
    every.set(k, Ray{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, v[6]});
  }
  total = every.size();
  std::vector<PieceRay> fresh;
  for (std::size_t k : cells.starting(every, global, ex)) {
    const std::size_t origin =
        std::size_t(std::upper_bound(first.begin(), first.end(), k) - first.begin()) - 1;
    const Ray ray = every.get(k);
    PieceRay p;
    p.y = {ray.r, ray.w, ray.opl};
    p.id = (k - first[origin]) * ranks + origin;
    fresh.push_back(p);
  }
  return fresh;
}

void returnRays(PieceExchange& ex, RaySystem system, const std::vector<PieceRay>& finished,
                RayBatch& rays, PieceTraceStats& stats) {
  // Status rides in the id's slot: id * kStatusSlots + status (Blocked is 4).
  constexpr std::uint64_t kStatusSlots = 8;
  const std::uint64_t ranks = std::uint64_t(ex.size());
  std::vector<std::vector<PieceRay>> home(static_cast<std::size_t>(ranks));
  for (PieceRay p : finished) {
    const std::size_t origin = std::size_t(p.id % ranks);
    p.id = p.id * kStatusSlots + std::uint64_t(p.status);
    home[origin].push_back(p);
  }
  std::size_t total = 0;
  const std::vector<PieceRay> back = sendRays(ex, home, total, stats);
  stats.gatheredRays = std::max(stats.gatheredRays, back.size());
  for (const PieceRay& p : back) {
    const std::size_t i = std::size_t(p.id / kStatusSlots / ranks);
    const Vec3 w = system == RaySystem::OpticalVector ? normalize(p.y.d) : p.y.d;
    rays.set(i, Ray{p.y.r, w, p.y.opl});
    rays.status[i] = RayStatus(p.id % kStatusSlots);
    rays.steps[i] = p.steps;
  }
}

bool assembleSums(PieceExchange& ex, bool done, const std::vector<FixedFilm*>& films,
                  const std::vector<ExactSum*>& sums, const std::vector<std::size_t*>& counts) {
  // A rank stopped while depositing stops every rank here.
  if (ex.allMax({done ? 0.0 : 1.0})[0] > 0) return false;
  for (FixedFilm* film : films)
    film->setFromLimbs(ex.allSum(film->limbs()));
  // The sums' digits and the counts in one exchange: integers, exact as doubles.
  std::vector<double> mine;
  for (const ExactSum* s : sums) {
    const auto parts = s->parts();
    mine.insert(mine.end(), parts.begin(), parts.end());
  }
  for (const std::size_t* c : counts)
    mine.push_back(double(*c));
  const std::vector<double> all = ex.allSum(mine);
  for (std::size_t k = 0; k < sums.size(); ++k)
    *sums[k] = ExactSum::fromParts(all.data() + k * ExactSum::kParts);
  for (std::size_t k = 0; k < counts.size(); ++k)
    *counts[k] = std::size_t(all[sums.size() * ExactSum::kParts + k]);
  return true;
}

} // namespace detail

} // namespace schlieren
