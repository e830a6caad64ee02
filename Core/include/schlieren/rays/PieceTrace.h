#pragma once
// Distributed tracing. Each rank holds a medium over its own piece of the
// volume plus ghost layers; rays start on the rank that owns their entry
// point, each rank advances the rays it owns until they leave its owned box,
// and hands those to the rank that owns where they are, in rounds, until no
// ray is handed over. Handed-over rays carry the integrator's whole state
// (PieceRay), so the steps are those of one rank. The ranks talk through a
// PieceExchange (the filter's: ParaView's vtkMultiProcessController); the core
// knows nothing of MPI.
//
// To the imager DistributedMedium looks like a medium with the whole
// volume's box, ambient index and deflection bound; the overloads below
// (traceBatch, beamStrips, beamHalo, vertexSharing, sumOverRanks,
// maxOverRanks, assembleFilm) are what the render calls for it. Each rank
// holds its own strips of the beam mesh and a halo of them (beamStrips,
// beamHalo): the rays of the vertices it owns go to the ranks that own their
// entry points and come back traced, so no rank holds every vertex's exit
// state; its halo's vertices' results come from their owners (the imager's
// shareVertexResults), so each ray is traced once (the perturbed sampled
// source's few full traces still trace the halo: its prediction needs their
// exit states). Its halo's beams it refines as their owners do, with the
// refinement's budget and cut agreed over the ranks (sumOverRanks), so its
// own beams are the whole mesh's; it deposits only those, in fixed point,
// and the ranks' films are summed exactly (assembleFilm): the image does not
// depend on the rank count. Every rank holds the summed film.
#include "schlieren/medium/DeflectionColumns.h"
#include "schlieren/rays/Trace.h"
#include "schlieren/rays/TraceBatch.h"
#include "schlieren/support/FixedFilm.h"
#include "schlieren/support/Parallel.h"
#include "schlieren/support/Progress.h"
#include "schlieren/support/Summation.h"

#include <array>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace schlieren {

// Samples [lo, hi) along each axis of the whole volume's sample lattice.
struct PieceExtent {
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
  bool empty() const { return hi[0] <= lo[0] || hi[1] <= lo[1] || hi[2] <= lo[2]; }
};

// Splits a lattice of dims samples into `pieces` by recursive bisection of the
// longest axis, in proportion to the pieces each side gets, at a multiple of
// `align` samples (the quiet bricks', so that every piece's bricks are the
// whole volume's). A block that cannot give both sides `align` samples goes
// whole to its first piece; its other pieces are empty.
std::vector<PieceExtent> splitPieces(const std::array<int, 3>& dims, int pieces, int align);

// `extent` grown by `ghosts` samples on every side, within the lattice.
PieceExtent withGhosts(const PieceExtent& extent, const std::array<int, 3>& dims, int ghosts);

// What a distributed trace needs from the ranks. Every call is collective:
// every rank makes the same calls in the same order.
class PieceExchange {
public:
  virtual ~PieceExchange() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Every rank's `mine` (of one length on all ranks), in rank order.
  virtual std::vector<double> allGather(const std::vector<double>& mine) = 0;
  // Element-wise maximum over the ranks.
  virtual std::vector<double> allMax(const std::vector<double>& mine) = 0;
  // Rank `root` sends parts[r] to rank r; every rank returns its part, of
  // `length` values.
  virtual std::vector<double> scatter(int root, const std::vector<std::vector<double>>& parts,
                                      std::size_t length) = 0;
  // Every rank returns every rank's `mine` (lengths[r] values each) in rank
  // order.
  virtual std::vector<double> allGatherV(const std::vector<double>& mine,
                                         const std::vector<std::size_t>& lengths) = 0;
  // Element-wise sum over the ranks (of one length on all ranks), exact where
  // every value is an integer and every sum of them below 2^53: a
  // FixedFilm's limbs.
  virtual std::vector<double> allSum(const std::vector<double>& mine) = 0;
};

// Ownership by something other than boxes (PieceOwnership), and which fresh
// rays each rank starts under it.
class PieceOwner : public PieceOwnership {
public:
  // Collective: the rays of `rays` this rank starts, in order: each ray that
  // meets `global` is started by exactly one rank.
  virtual std::vector<std::size_t> starting(const RayBatch& rays, const Box& global,
                                            PieceExchange& exchange) const = 0;
};

// Counts of the last distributed trace on this rank, for the benchmarks.
struct PieceTraceStats {
  std::size_t rounds = 0, handedOff = 0, received = 0;
  double bytesSent = 0;
  std::size_t depositedBeams = 0; // beams this rank deposited (beamStrips)
  std::size_t gatheredRays = 0;   // the most exit states it held from one trace (a chunk's)
  std::size_t heldVertices = 0;   // the beam mesh's vertices it held (its strips and halo)
  std::size_t launchedRays = 0;   // the rays of its own batches, over every trace
};

// Rank `rank`'s share of [0, bands): an even, contiguous share in rank order.
inline std::pair<std::size_t, std::size_t> rankBands(int rank, int ranks, std::size_t bands) {
  return {bands * std::size_t(rank) / std::size_t(ranks),
          bands * std::size_t(rank + 1) / std::size_t(ranks)};
}

// The whole volume as the imager sees it, over this rank's piece.
template <class M> class DistributedMedium {
public:
  // owned[r]: rank r's owned box (an empty piece's has lo > hi); piece: this
  // rank's medium, over its owned box and ghosts. bound: the whole medium's
  // deflectionBound per axis. aborted: this rank's user abort, agreed on
  // between the ranks once per round.
  DistributedMedium(const M& piece, PieceExchange& exchange, const Box& global,
                    std::vector<Box> owned, double ambient, std::array<double, 3> bound,
                    double quietReach, std::function<bool()> aborted)
      : piece_(piece), exchange_(exchange), owned_(std::move(owned)), bound_(bound),
        ambient_(ambient), aborted_(std::move(aborted)) {
    region_.global = global;
    region_.owned = owned_[std::size_t(exchange.rank())];
    region_.quietReach = quietReach;
  }
  Box bounds() const { return region_.global; }
  double ambientIndex() const { return ambient_; }
  double deflectionBound(int axis) const { return bound_[std::size_t(axis)]; }
  // The whole medium's column bounds (from every rank's pieces), so that a
  // window launches the light one rank would; without them (none given, or
  // another axis), no layers: the whole volume's bound then serves.
  void setColumns(DeflectionColumns columns) { columns_ = std::move(columns); }
  DeflectionColumns deflectionColumns(int axis) const {
    return columns_.axis == axis ? columns_ : DeflectionColumns{};
  }

  const M& piece() const { return piece_; }
  PieceExchange& exchange() const { return exchange_; }
  const PieceRegion& region() const { return region_; }
  bool aborted() const { return aborted_ && aborted_(); }
  // Ownership by `cells` (kept by the caller) instead of the owned boxes,
  // which then only bound quiet runs.
  void setOwner(const PieceOwner* cells) {
    cells_ = cells;
    region_.cells = cells;
    region_.rank = exchange_.rank();
  }
  const PieceOwner* cellOwner() const { return cells_; }
  // The rank owning p (-1 for a non-finite point).
  int owner(const Vec3& p) const {
    if (cells_) {
      const int o = cells_->owner(p);
      return o == PieceOwnership::kHolderKeeps ? exchange_.rank() : o;
    }
    PieceRegion r = region_;
    for (std::size_t k = 0; k < owned_.size(); ++k) {
      r.owned = owned_[k];
      if (r.owns(p)) return int(k);
    }
    return -1;
  }
  PieceTraceStats& stats() const { return stats_; }

private:
  const M& piece_;
  PieceExchange& exchange_;
  std::vector<Box> owned_;
  PieceRegion region_;
  std::array<double, 3> bound_;
  DeflectionColumns columns_; // no layers: none given
  const PieceOwner* cells_ = nullptr;
  double ambient_;
  std::function<bool()> aborted_;
  mutable PieceTraceStats stats_;
};

// Each rank deposits the beams of its own share of the beam lattice's
// strips, an even, contiguous share in rank order; assembleFilm sums the
// ranks' films, budgets and counts exactly (fixed point and ExactSum), so
// that the image is the same on any number of ranks.
template <class M>
std::pair<std::size_t, std::size_t> beamStrips(const DistributedMedium<M>& m, std::size_t strips) {
  return rankBands(m.exchange().rank(), m.exchange().size(), strips);
}

// The strips around its own that a rank lays, traces and refines as well, so
// that its own beams come out as the whole mesh's: a beam's error needs its
// neighbours (1 strip), a round's closure reaches at most a beam's depth plus
// one (2 L + 2 strips, L the refinement levels), and beams that miss what lies
// beyond the halo can be wrong one error's reach and one closure's further in
// each round (2 L + 2 rounds). Without refinement, the map's cubic stencils
// need 3.
template <class M> std::size_t beamHalo(const DistributedMedium<M>&, bool adaptive, int levels) {
  const std::size_t l = std::size_t(std::max(levels, 0));
  return adaptive ? (2 * l + 2) * (2 * l + 3) + 2 : 3;
}

template <class M> void sumOverRanks(const DistributedMedium<M>& m, std::vector<double>& v) {
  v = m.exchange().allSum(v);
}
template <class M> void maxOverRanks(const DistributedMedium<M>& m, std::vector<double>& v) {
  v = m.exchange().allMax(v);
}
template <class M> PieceExchange* vertexSharing(const DistributedMedium<M>& m) {
  return m.exchange().size() > 1 ? &m.exchange() : nullptr;
}
template <class M> std::size_t chunkSharers(const DistributedMedium<M>& m) {
  return std::size_t(m.exchange().size());
}

namespace detail {
// Collective: each film, sum and count summed over the ranks, exactly, on
// every rank; false on every rank if any rank's `done` is.
bool assembleSums(PieceExchange& ex, bool done, const std::vector<FixedFilm*>& films,
                  const std::vector<ExactSum*>& sums, const std::vector<std::size_t*>& counts);
} // namespace detail

template <class M>
bool assembleFilm(const DistributedMedium<M>& m, bool done, const std::vector<FixedFilm*>& films,
                  const std::vector<ExactSum*>& sums, const std::vector<std::size_t*>& counts,
                  std::size_t ownedBeams, std::size_t heldVertices) {
  m.stats().depositedBeams += ownedBeams;
  m.stats().heldVertices = std::max(m.stats().heldVertices, heldVertices);
  return detail::assembleSums(m.exchange(), done, films, sums, counts);
}

namespace detail {

// Traces a round's rays through this rank's piece, in parallel blocks.
template <class M>
bool tracePieceRound(const DistributedMedium<M>& medium, const TraceSettings& ts,
                     const std::vector<PieceRay>& in, std::vector<PieceRay>& out,
                     const ExecutionSettings& ex, ProgressObserver* progress) {
  out.resize(in.size());
  auto range = [&](std::size_t b, std::size_t e) {
    if (ts.system == RaySystem::UnitDirection)
      LaneTracer<RaySystem::UnitDirection, M>(medium.piece(), ts, medium.region(),
                                              medium.ambientIndex(), in.data() + b, out.data() + b)
          .run(e - b);
    else
      LaneTracer<RaySystem::OpticalVector, M>(medium.piece(), ts, medium.region(),
                                              medium.ambientIndex(), in.data() + b, out.data() + b)
          .run(e - b);
  };
  return parallelFor({0, in.size(), std::max<std::size_t>(1, ex.blockSize)}, ex, range, progress);
}

// A ray's state as doubles on the wire, and back.
constexpr std::size_t kPieceRayDoubles = 10;
void packPieceRay(const PieceRay& p, std::vector<double>& out);
PieceRay unpackPieceRay(const double* v);

// Reports a fixed fraction (the rays done so far, over all ranks) while the
// round's trace polls it: the parent cancels, progress never runs backwards.
class HeldProgress : public ProgressObserver {
public:
  HeldProgress(ProgressObserver* parent, double fraction) : parent_(parent), f_(fraction) {}
  bool report(double) override { return parent_ ? parent_->report(f_) : true; }
  void stage(const char* what) override {
    if (parent_) parent_->stage(what);
  }

private:
  ProgressObserver* parent_;
  double f_;
};

// One round's hand-over: every rank's counts to every rank (with its abort and
// finished counts), then one scatter per sending rank. Returns the received
// rays; `cancelled`, `finishedAll` and `handedAll` (rays handed over by all
// ranks this round) are the same on every rank.
// `waiting`: this rank's fresh rays not yet traced (waitingAll: everyone's).
std::vector<PieceRay> exchangeRays(PieceExchange& ex, const std::vector<std::vector<PieceRay>>& out,
                                   bool abort, std::size_t finished, std::size_t waiting,
                                   bool& cancelled, std::size_t& finishedAll,
                                   std::size_t& handedAll, std::size_t& waitingAll,
                                   PieceTraceStats& stats);

// Each rank's rays to the ranks that own where they enter the box (they
// start there), and the finished ones back to the rank they came from,
// written into its batch: a ray's id is its index there times the rank count
// plus that rank.
std::vector<PieceRay> routeToEntries(PieceExchange& ex,
                                     const std::vector<std::vector<PieceRay>>& entering,
                                     std::size_t& total, PieceTraceStats& stats);
void returnRays(PieceExchange& ex, RaySystem system, const std::vector<PieceRay>& finished,
                RayBatch& rays, PieceTraceStats& stats);
// Under ownership by cells, which rank starts a ray needs every rank's view
// of it (PieceOwner::starting): every rank's batch, gathered, decides; this
// rank's fresh rays come with their ids as above. `total`: the rays gathered.
std::vector<PieceRay> startingByCells(const PieceOwner& cells, const Box& global, PieceExchange& ex,
                                      const RayBatch& rays, std::size_t& total);

} // namespace detail

// The distributed trace of each rank's own batch (see the top).
template <class M>
BatchStats traceBatch(const DistributedMedium<M>& medium, const TraceSettings& ts, RayBatch& rays,
                      const ExecutionSettings& ex, ProgressObserver* progress) {
  ts.validate();
  validateRays(rays);
  PieceExchange& comm = medium.exchange();
  PieceTraceStats& stats = medium.stats();
  stats.launchedRays += rays.size();
  const std::size_t ranks = std::size_t(comm.size()), me = std::size_t(comm.rank());
  // Rays that never meet the box leave as they came; the others start on the
  // rank owning their entry point.
  std::fill(rays.status.begin(), rays.status.end(), RayStatus::Exited);
  std::fill(rays.steps.begin(), rays.steps.end(), 0u);
  std::vector<std::vector<PieceRay>> entering(ranks);
  for (std::size_t i = 0; i < rays.size() && !medium.cellOwner(); ++i) {
    const Ray ray = rays.get(i);
    double t0, t1;
    if (!intersectBox(medium.bounds(), ray.r, ray.w, t0, t1) || t1 <= 0.0) continue;
    const int owner = medium.owner(t0 > 0.0 ? ray.r + t0 * ray.w : ray.r);
    if (owner < 0) continue;
    PieceRay p;
    p.y = {ray.r, ray.w, ray.opl};
    p.id = i * ranks + me;
    entering[std::size_t(owner)].push_back(p);
  }
  std::size_t total = 0; // every rank's rays that meet the box
  // Fresh rays go in slices, so that ranks downstream along the light trace
  // one slice while this rank traces the next (a pipeline, not N passes in turn).
  std::vector<PieceRay> fresh =
      medium.cellOwner()
          ? detail::startingByCells(*medium.cellOwner(), medium.bounds(), comm, rays, total)
          : detail::routeToEntries(comm, entering, total, stats);
  std::vector<PieceRay> mine, out, finished;
  const std::size_t slice = std::max<std::size_t>(4096, fresh.size() / 4 + 1);
  std::size_t next = 0;
  bool cancelled = false;
  std::size_t finishedAll = 0;
  for (;;) {
    const std::size_t take = std::min(slice, fresh.size() - next);
    mine.insert(mine.end(), fresh.begin() + std::ptrdiff_t(next),
                fresh.begin() + std::ptrdiff_t(next + take));
    next += take;
    detail::HeldProgress held(progress, total ? double(finishedAll) / double(total) : 0);
    const bool traced = detail::tracePieceRound(medium, ts, mine, out, ex, &held);
    std::vector<std::vector<PieceRay>> leaving(std::size_t(comm.size()));
    for (const PieceRay& p : out) {
      const int to = p.handoff ? medium.owner(p.y.r) : -1;
      if (to >= 0)
        leaving[std::size_t(to)].push_back(p);
      else
        finished.push_back(p);
    }
    ++stats.rounds;
    const bool abort = !traced || medium.aborted();
    std::size_t handedAll = 0, waitingAll = 0;
    mine = detail::exchangeRays(comm, leaving, abort, finished.size(), fresh.size() - next,
                                cancelled, finishedAll, handedAll, waitingAll, stats);
    // The same on every rank: the counts are everyone's.
    if (cancelled || (handedAll == 0 && waitingAll == 0)) break;
  }
  if (cancelled) {
    std::fill(rays.status.begin(), rays.status.end(), RayStatus::StepLimit);
    std::fill(rays.steps.begin(), rays.steps.end(), 0u);
    return summarize(rays, true);
  }
  detail::returnRays(comm, ts.system, finished, rays, stats);
  return summarize(rays, false);
}

} // namespace schlieren
