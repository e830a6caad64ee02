#include "schlieren/rays/CurvilinearOwner.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace schlieren {

CurvilinearOwner::CurvilinearOwner(const CurvilinearMedium& piece, std::vector<PieceExtent> owned,
                                   std::vector<Box> boxes, const std::array<int, 3>& wholeCells,
                                   int rank, double march)
    : piece_(piece), owned_(std::move(owned)), boxes_(std::move(boxes)), cells_(wholeCells),
      rank_(rank), march_(march) {
  // The flags' transient boxes (28 bytes a point) come after the build's
  // peak, which held more (CurvilinearMedium::estimatedBuildBytes).
  const PieceExtent& e = owned_[std::size_t(rank_)];
  if (!e.empty())
    foreignBins_ =
        piece_.binsReachedOutside({e.lo[0], e.lo[1], e.lo[2]}, {e.hi[0], e.hi[1], e.hi[2]});
}

bool CurvilinearOwner::keeps(const Vec3& p, int rank) const {
  // Each step of every ray asks this: a Newton search here cost as much as
  // the trace's own lookups on 2 ranks.
  if (rank == rank_ && !foreignBins_.empty() && piece_.bounds().contains(p) &&
      !foreignBins_[piece_.binOf(p)])
    return true;
  return PieceOwnership::keeps(p, rank);
}

std::size_t CurvilinearOwner::binsKeptWithoutSearch() const {
  return std::size_t(std::count(foreignBins_.begin(), foreignBins_.end(), 0));
}

int CurvilinearOwner::ownerOfCell(const std::array<long, 3>& c) const {
  for (std::size_t r = 0; r < owned_.size(); ++r) {
    const PieceExtent& e = owned_[r];
    if (c[0] >= e.lo[0] && c[0] < e.hi[0] && c[1] >= e.lo[1] && c[1] < e.hi[1] && c[2] >= e.lo[2] &&
        c[2] < e.hi[2])
      return int(r);
  }
  return -1;
}

int CurvilinearOwner::cellOwner(const Vec3& p) const {
  Vec3 xi;
  if (!piece_.locate(p, xi)) return kHolderKeeps;
  // xi is the whole's (bit for bit near the owned cells), so every rank that
  // locates p names the same cell; on a cut face floor() gives the upper one,
  // on the grid's last face the last cell.
  std::array<long, 3> c;
  for (int a = 0; a < 3; ++a)
    c[std::size_t(a)] = std::clamp(long(std::floor(xi[a])), 0L, long(cells_[std::size_t(a)]) - 1);
  const int o = ownerOfCell(c);
  return o < 0 ? kHolderKeeps : o;
}

int CurvilinearOwner::owner(const Vec3& p) const {
  if (p.hasNaN()) return -1;
  const int o = cellOwner(p);
  if (o != kHolderKeeps || piece_.bounds().contains(p)) return o;
  // Past the holder's piece, which sees no cell there. The rank it goes to
  // holds p in its piece (its owned box), so never sends it straight back.
  for (std::size_t r = 0; r < boxes_.size(); ++r)
    if (boxes_[r].contains(p)) return int(r);
  return kHolderKeeps;
}

std::vector<double> CurvilinearOwner::firstContacts(const RayBatch& rays, const Box& global,
                                                    int ranks) const {
  std::vector<double> first(rays.size(), INFINITY);
  const Box mine = piece_.bounds();
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Ray ray = rays.get(i);
    double t0, t1;
    if (!intersectBox(global, ray.r, ray.w, t0, t1) || t1 <= 0.0) continue;
    const Vec3 entry = t0 > 0.0 ? ray.r + t0 * ray.w : ray.r;
    const double length = t1 - std::max(t0, 0.0);
    // The march points k march_ along the ray from its entry: only those in
    // this piece's bounds can be located here.
    double s0, s1;
    if (!intersectBox(mine, entry, ray.w, s0, s1) || s1 < 0.0) continue;
    const double last = std::min(s1, length);
    for (long k = s0 > 0.0 ? long(std::floor(s0 / march_)) : 0L; double(k) * march_ <= last; ++k) {
      const int o = cellOwner(entry + (double(k) * march_) * ray.w);
      if (o == kHolderKeeps) continue;
      // In the grid: this rank's first contact, which only counts where it
      // owns it (an earlier one in another's cells is theirs to report).
      if (o == rank_) first[i] = double(k) * double(ranks) + double(rank_);
      break;
    }
  }
  return first;
}

std::vector<std::size_t> CurvilinearOwner::starting(const RayBatch& rays, const Box& global,
                                                    PieceExchange& exchange) const {
  const std::vector<double> first = firstContacts(rays, global, exchange.size());
  // The least over the ranks, as the maximum of the negated values.
  std::vector<double> negated(first.size());
  for (std::size_t i = 0; i < first.size(); ++i)
    negated[i] = -first[i];
  const std::vector<double> least = exchange.allMax(negated);
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (std::isinf(least[i])) {
      // No rank's cells on its way: rank 0 carries it straight through the box.
      double t0, t1;
      const Ray ray = rays.get(i);
      if (rank_ == 0 && intersectBox(global, ray.r, ray.w, t0, t1) && t1 > 0.0) mine.push_back(i);
    } else if (-least[i] == first[i]) {
      mine.push_back(i);
    }
  }
  return mine;
}

} // namespace schlieren
