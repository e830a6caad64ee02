#pragma once
// The trace loop: straight lines outside the medium's box (exact slab
// intersection), fixed steps inside, one status per ray. traceBatch runs many
// rays over structure-of-arrays state, in parallel (parallelFor) or serially, with
// bitwise identical results for any thread count (each ray is independent and
// nothing is reduced in floating point).
#include "schlieren/rays/Integrators.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace schlieren {

enum class RayStatus : std::uint8_t {
  Exited,    // left the medium's box (or never met it)
  StepLimit, // still inside after maxSteps steps
  NonFinite, // NaN or Inf appeared in the state
  Reversed,  // direction turned by more than 90 degrees in one step
  Blocked,   // stopped inside a solid body
};

// A ray as the caller sees it: position, unit direction, optical path so far.
struct Ray {
  Vec3 r, w;
  double opl = 0;
};

struct TraceResult {
  Ray ray;
  RayStatus status = RayStatus::Exited;
  std::uint32_t steps = 0; // steps inside the medium
};

// A ray between the ranks of a distributed trace (PieceTrace.h): the
// integrator's own state, so that the next rank takes the same steps.
struct PieceRay {
  OdeState y;   // d as the ray system holds it (w, or n w)
  double h = 0; // next step; 0: not yet entered the medium (d is then w)
  std::uint32_t steps = 0;
  RayStatus status = RayStatus::Exited;
  bool handoff = false; // left the owned region: its owner continues it
  std::uint64_t id = 0; // which ray of the whole batch
};

// Ownership by something other than boxes (a curvilinear piece's logical
// cells, CurvilinearOwner.h): the rank owning p, kHolderKeeps where p lies in
// no rank's cells (outside a curved grid: the rank holding the ray goes on),
// -1 for a non-finite p.
class PieceOwnership {
public:
  static constexpr int kHolderKeeps = -2;
  virtual ~PieceOwnership() = default;
  virtual int owner(const Vec3& p) const = 0;
  // Whether rank `rank`, holding a ray at p, goes on with it: owner(p) is
  // `rank` or kHolderKeeps (an ownership may answer that without owner()).
  virtual bool keeps(const Vec3& p, int rank) const {
    const int o = owner(p);
    return o == rank || o == kHolderKeeps;
  }
};

// Where a piece's tracer may step: rays land on and leave the global box; a
// ray whose position leaves the owned box is handed off. Owned boxes tile the
// global box: [lo, hi) per axis, closed where hi is the global face. With
// `cells`, ownership is theirs and `owned` only bounds quiet runs.
struct PieceRegion {
  Box global, owned;
  double quietReach = 0; // how far past the owned box a quiet run may carry a ray
  const PieceOwnership* cells = nullptr;
  int rank = 0; // this piece's, where `cells` decide
  bool owns(const Vec3& p) const {
    if (cells) return cells->keeps(p, rank);
    for (int a = 0; a < 3; ++a) {
      const bool top = owned.hi[a] == global.hi[a];
      if (!(p[a] >= owned.lo[a] && (p[a] < owned.hi[a] || (top && p[a] <= owned.hi[a]))))
        return false;
    }
    return true;
  }
  // A point past the whole box (by a step's round-off) is no rank's: the rank
  // holding the ray lands it on the exit face, as one rank would.
  bool keeps(const Vec3& p) const { return owns(p) || !global.contains(p); }
};

namespace detail {

// A medium may declare surfaces where grad n jumps (an analytic lens's rim):
//   double distanceToInterface(const Vec3& r, const Vec3& dir) const;
// (straight-line distance t >= 0 to the nearest one ahead, INFINITY if none).
// Steps are then cut to land on them, which keeps RK4 at its own order instead
// of the first order a step straddling a kink would give.
template <class M, class = void> struct HasInterfaces : std::false_type {};
template <class M>
struct HasInterfaces<
    M, std::void_t<decltype(std::declval<const M&>().distanceToInterface(Vec3{}, Vec3{}))>>
    : std::true_type {};

// A gridded medium may say where its interpolant's pieces meet:
//   Vec3 knotSpacing() const;  // metres between knot planes, per axis
//   double boundsKnot() const; // knot coordinate of bounds().lo
// Adaptive steps then end on knot planes (LaneTracer::alignedStep).
template <class M, class = void> struct HasKnots : std::false_type {};
template <class M>
struct HasKnots<M, std::void_t<decltype(std::declval<const M&>().knotSpacing()),
                               decltype(std::declval<const M&>().boundsKnot())>> : std::true_type {
};

// A medium of nested levels (LevelMedium.h) may say which level's knots n
// follows near a ray:
//   int levelCount() const;
//   Vec3 knotSpacing(int level) const; // bounds().lo at boundsKnot() on each
//   int stepLevel(const Vec3& r, const Vec3& dir, double reach) const;
// (the finest level whose data shape n on r .. r + reach dir). Adaptive steps
// then grow to stepSize times that level's spacing over the finest's and end
// on its knots: a coarse level's steps where only it contributes.
template <class M, class = void> struct HasLevelKnots : std::false_type {};
template <class M>
struct HasLevelKnots<M,
                     std::void_t<decltype(std::declval<const M&>().stepLevel(Vec3{}, Vec3{}, 0.0)),
                                 decltype(std::declval<const M&>().knotSpacing(0)),
                                 decltype(std::declval<const M&>().levelCount())>>
    : std::true_type {};

struct LaneState {
  OdeState y;
  std::uint32_t steps = 0;
  std::size_t index = 0; // which ray
  double h = 0;          // next step (adaptive), else the fixed step
  MediumSample at;       // the medium at y.r, if `have` (LaneSamples)
  bool have = false;
};

// A gridded medium may bound its steps by the features of each brick:
//   double boundedStep(const Vec3& r, const Vec3& dir, double h, double level) const;
//   bool hasStepBounds() const;
//   double largestStepScale() const;
// (the longest step up to h from r along dir; see SplineMedium.h). Adaptive
// steps may then grow to TraceSettings::longestStep where the bricks allow.
template <class M, class = void> struct HasStepBounds : std::false_type {};
template <class M>
struct HasStepBounds<
    M, std::void_t<decltype(std::declval<const M&>().boundedStep(Vec3{}, Vec3{}, 0.0, 0.0)),
                   decltype(std::declval<const M&>().hasStepBounds())>> : std::true_type {};

// The bricks' bounds at a tolerance: a brick whose largest fifth difference
// of the coefficients (per n) is q allows steps of 2^floor(log2((C tol /
// q)^(1/3))) cells along an axis, C = kStepBoundScale (the level passed to
// boundedStep is log2(C tol) / 3). Measured on the Gaussian bump and on a
// one-cell shell at 8 sub-cell offsets (StepBoundsTest): on the bump at 61^3
// points (a cell sigma / 7.5) Draft keeps its errors against bent rays at
// C = 1 and loses 3 to 20 times in optical path at C = 3 to 30; the shell is
// stepped over from C = 1e6.
inline constexpr double kStepBoundScale = 1.0;

// A medium may hold solid bodies:
//   bool blocks(const Vec3& r) const;  // r lies inside one
// A ray is then stopped (Blocked) after the step that takes it in.
template <class M, class = void> struct HasSolids : std::false_type {};
template <class M>
struct HasSolids<M, std::void_t<decltype(std::declval<const M&>().blocks(Vec3{}))>>
    : std::true_type {};

template <RaySystem S> inline Vec3 directionOf(const OdeState& y) {
  if constexpr (S == RaySystem::OpticalVector) return normalize(y.d);
  return y.d;
}

// A medium may also mark regions where n is uniform (ambient):
//   double quietDistance(const Vec3& r, const Vec3& dir) const;
// (how far the ray may run straight from r; INFINITY if straight out of the
// medium). The trace then crosses them as straight lines: no steps at all.
template <class M, class = void> struct HasQuietRegions : std::false_type {};
template <class M>
struct HasQuietRegions<
    M, std::void_t<decltype(std::declval<const M&>().quietDistance(Vec3{}, Vec3{}))>>
    : std::true_type {};

// Traces rays in[0..n) into out[0..n), kLanes at a time in lockstep (see Lanes
// in Integrators.h): each round prepares every active lane (ends it, crosses a
// quiet region, or lands it on the exit face), takes one lockstep step for the
// others, accepts or rejects it, then refills the lanes that finished.
template <RaySystem S, class M> class LaneTracer {
public:
  LaneTracer(const M& medium, const TraceSettings& ts, const Ray* in, TraceResult* out)
      : medium_(medium), ts_(ts), in_(in), out_(out), box_(medium.bounds()),
        nAmb_(medium.ambientIndex()), h_(ts.stepSize), adaptive_(ts.tolerance > 0),
        hMin_(1e-4 * h_), errPerLength_(ts.tolerance / length(box_.hi - box_.lo)) {
    initKnots();
    initBounds();
  }
  // A piece of a distributed trace: medium holds the owned box and ghosts.
  LaneTracer(const M& medium, const TraceSettings& ts, const PieceRegion& region,
             const double ambient, const PieceRay* in, PieceRay* out)
      : medium_(medium), ts_(ts), in_(nullptr), out_(nullptr), region_(&region), pin_(in),
        pout_(out), box_(region.global), nAmb_(ambient), h_(ts.stepSize),
        adaptive_(ts.tolerance > 0), hMin_(1e-4 * h_),
        errPerLength_(ts.tolerance / length(box_.hi - box_.lo)) {
    initKnots();
    initBounds();
  }

  void run(std::size_t n) {
    LaneState lanes[kLanes];
    int active = 0;
    std::size_t nextRay = 0;
    auto refill = [&] {
      while (active < kLanes && nextRay < n) {
        const std::size_t i = nextRay++;
        if (enter(i, lanes[active])) ++active;
      }
    };
    refill();
    while (active > 0) {
      Round round;
      for (int a = 0; a < active; ++a)
        round.done[a] = prepare(lanes[a], a, round);
      advance(lanes, round);
      int kept = 0;
      for (int a = 0; a < active; ++a)
        if (!round.done[a]) {
          if (kept != a) lanes[kept] = lanes[a]; // most rounds finish no lane: no copies
          ++kept;
        }
      active = kept;
      refill();
    }
  }

private:
  using L = Lanes<S, M>;

  // Knot planes in the box's frame; a piece's box is the whole medium's, so
  // every rank aligns its steps to the same planes.
  void initKnots() {
    if constexpr (HasKnots<M>::value) {
      const Vec3 h = medium_.knotSpacing();
      knotInv_ = {1 / h.x, 1 / h.y, 1 / h.z};
      knotLow_ = medium_.boundsKnot();
    }
    if constexpr (HasLevelKnots<M>::value)
      if (adaptive_) {
        const int levels = medium_.levelCount();
        const Vec3 finest = medium_.knotSpacing(levels - 1);
        for (int l = 0; l < levels; ++l) {
          const Vec3 h = medium_.knotSpacing(l);
          levelKnotInv_.push_back({1 / h.x, 1 / h.y, 1 / h.z});
          levelCap_.push_back(h_ * h.x / finest.x);
        }
        hCap_ = levelCap_[0];
      }
  }

  // Steps longer than stepSize where the medium bounds its bricks.
  void initBounds() {
    if constexpr (HasStepBounds<M>::value)
      if (adaptive_ && ts_.longestStep > h_ && medium_.hasStepBounds()) {
        level_ = std::log2(kStepBoundScale * ts_.tolerance) / 3.0;
        // No brick allows 2 cells: the walk would only cost time.
        bounded_ = std::floor(medium_.largestStepScale() + level_) >= 1.0;
        if (bounded_) hCap_ = ts_.longestStep;
      }
  }

  // The lanes that step together this round: states, step lengths, lane slots.
  struct Round {
    OdeState ys[kLanes];
    double hs[kLanes];
    bool aligned[kLanes]; // shortened to end on a knot plane
    double scale[kLanes]; // TraceSettings::stepScale of the lane's direction
    LaneSamples samples;
    int slot[kLanes], count = 0;
    bool done[kLanes] = {};
  };

  void finish(const LaneState& l, RayStatus status, bool handoff = false) const {
    if (region_) {
      PieceRay& p = pout_[l.index];
      p.y = l.y, p.h = l.h, p.steps = l.steps, p.status = status, p.handoff = handoff;
      return;
    }
    TraceResult& r = out_[l.index];
    r.ray.r = l.y.r;
    r.ray.w = directionOf<S>(l.y);
    r.ray.opl = l.y.opl;
    r.status = status;
    r.steps = l.steps;
  }

  // Straight to the entry face through the ambient medium; false if the ray
  // never meets the box (it is then finished as it came).
  bool enter(std::size_t i, LaneState& l) const {
    if (region_) return enterPiece(i, l);
    const Ray& ray = in_[i];
    out_[i] = TraceResult{ray, RayStatus::Exited, 0};
    return enterBox(ray, i, l);
  }

  // A fresh ray carried straight to where it meets the box; false if it
  // never does.
  bool enterBox(const Ray& ray, std::size_t i, LaneState& l) const {
    double t0, t1;
    if (!intersectBox(box_, ray.r, ray.w, t0, t1) || t1 <= 0.0) return false;
    l = LaneState{{ray.r, ray.w, ray.opl}, 0, i, h_ * ts_.stepScale(ray.w), {}, false};
    if (t0 > 0.0) {
      l.y.r += t0 * ray.w;
      l.y.opl += nAmb_ * t0;
    }
    if constexpr (S == RaySystem::OpticalVector) l.y.d = medium_.sample(l.y.r).n * ray.w;
    return true;
  }

  // A piece's ray: resumed as it was handed over, or entered afresh; handed
  // straight on if it is not this piece's.
  bool enterPiece(std::size_t i, LaneState& l) const {
    const PieceRay& p = pin_[i];
    pout_[i] = p;
    pout_[i].status = RayStatus::Exited;
    pout_[i].handoff = false;
    if (p.h == 0) {
      if (!enterBox(Ray{p.y.r, p.y.d, p.y.opl}, i, l)) return false;
    } else {
      l = LaneState{p.y, p.steps, i, p.h, {}, false};
    }
    if (region_->keeps(l.y.r)) return true;
    finish(l, RayStatus::StepLimit, true);
    return false;
  }

  // Accepts a step; returns the status that ends the ray, or StepLimit to go on.
  RayStatus accept(LaneState& l, const OdeState& next, bool landed) const {
    ++l.steps;
    if (next.r.hasNaN() || next.d.hasNaN() || !std::isfinite(next.opl)) {
      l.y = next;
      return RayStatus::NonFinite;
    }
    const bool reversed = dot(next.d, l.y.d) < 0.0;
    l.y = next;
    if constexpr (HasSolids<M>::value)
      if (medium_.blocks(next.r)) return RayStatus::Blocked;
    if (reversed && ts_.stopOnReversal) return RayStatus::Reversed;
    return landed ? RayStatus::Exited : RayStatus::StepLimit;
  }

  // After a step that goes on: true (and the ray finished as handed off) if it
  // left this piece's owned box.
  bool handOff(const LaneState& l) const {
    if (!region_ || region_->keeps(l.y.r)) return false;
    finish(l, RayStatus::StepLimit, true);
    return true;
  }

  // The step would leave the box: land on the exit face instead. A step of the
  // straight-line distance to the face, then up to two corrections of the
  // remaining signed distance (negative steps are fine: the ODE is reversible),
  // so the exit state carries the scheme's own error, not the landing's.
  RayStatus land(LaneState& l, double hs) const {
    const Vec3 dir = directionOf<S>(l.y);
    int axis;
    double plane = 0.0, toExit = 0.0;
    if (!exitFace(box_, l.y.r, dir, axis, plane, toExit) || toExit > hs) toExit = hs, axis = -1;
    OdeState next;
    L::step(medium_, ts_.scheme, ts_.bfec, &l.y, &toExit, &next, 1);
    for (int c = 0; c < 2 && axis >= 0; ++c) {
      const Vec3 nd = directionOf<S>(next);
      if (std::fabs(nd[axis]) < 1e-3) break; // grazing: a correction would not converge
      double delta = (plane - next.r[axis]) / nd[axis];
      if (!(std::fabs(delta) > 1e-15 * (std::fabs(plane) + h_))) break;
      OdeState corrected;
      L::step(medium_, ts_.scheme, ts_.bfec, &next, &delta, &corrected, 1);
      next = corrected;
    }
    l.have = false;
    return accept(l, next, axis >= 0);
  }

  // Crosses the quiet region ahead of the lane as a straight line; true if that
  // took the ray out of the medium (it is then finished).
  bool crossQuiet(LaneState& l, const Vec3& dir) const {
    double q = medium_.quietDistance(l.y.r, dir);
    if (!(q > h_)) return false;
    if (region_) q = pieceQuiet(l, dir, q);
    if (std::isinf(q)) { // straight out: land exactly on the exit face
      int axis;
      double plane, t;
      if (exitFace(box_, l.y.r, dir, axis, plane, t)) {
        l.y.r += t * dir;
        l.y.opl += nAmb_ * t;
      }
      finish(l, RayStatus::Exited);
      return true;
    }
    l.y.r += q * dir;
    l.y.opl += nAmb_ * q;
    l.have = false;
    return false;
  }

  // A quiet run in a piece ends a little past the owned box (the ghosts'
  // flags are trusted that far), unless it goes straight out of the global box
  // within that reach. A ray outside the piece's bounds (held outside a
  // curved grid) runs the reach.
  double pieceQuiet(const LaneState& l, const Vec3& dir, double q) const {
    double t0, tOwned, tPiece, tGlobal;
    if (!intersectBox(region_->owned, l.y.r, dir, t0, tOwned)) tOwned = 0;
    const double reach = std::max(0.0, tOwned) + region_->quietReach;
    if (!std::isinf(q)) return std::min(q, reach);
    if (!intersectBox(medium_.bounds(), l.y.r, dir, t0, tPiece) || tPiece < 0.0 ||
        !intersectBox(box_, l.y.r, dir, t0, tGlobal))
      return reach;
    const double out = tGlobal * (1 - 1e-12);
    return reach >= out && tPiece >= out ? q : std::min(reach, tPiece);
  }

  // An adaptive step of at most about h cut to end on the next knot plane of
  // the direction's main axis, or on the next multiple of the largest power
  // of two of knot spacings within h. Below one spacing a step then never
  // crosses a knot: it integrates one spline piece, on which RK4 keeps its
  // order; a step across a knot straddles a jump of the spline's third
  // derivative. Above one spacing steps run from multiple to multiple, as
  // fixed steps from the box's face do. On a thin shell (the beam-adaptive
  // benchmark) fixed steps of 0.45 cell land 300 times farther off than
  // steps of 0.5, and an adaptive step that shrank once at a front would
  // otherwise stay off the knots for the rest of the ray.
  double alignedStep(const Vec3& r, const Vec3& dir, double h, const Vec3& knotInv) const {
    int a = 0;
    for (int k = 1; k < 3; ++k)
      if (ts_.anisotropic() ? std::fabs(dir[k]) * knotInv[k] > std::fabs(dir[a]) * knotInv[a]
                            : std::fabs(dir[k]) > std::fabs(dir[a]))
        a = k;                                          // the axis whose knots it crosses fastest
    const double rate = std::fabs(dir[a]) * knotInv[a]; // knots per metre along the ray
    const double reach = h * rate * (1 + 1e-3);         // a slightly tilted ray keeps whole grains
    double grain = powerOfTwoBelow(h * knotInv[a] * (1 + 1e-9)); // the largest within h
    // q / grain as q times its reciprocal: the same bits for a power of two.
    double perGrain = reciprocalOfPowerOfTwo(grain);
    const double q = (dir[a] > 0 ? 1 : -1) * ((r[a] - box_.lo[a]) * knotInv[a] + knotLow_);
    for (int halvings = 0; halvings < 8; ++halvings, grain *= 0.5, perGrain *= 2.0) {
      const double ahead = (std::floor(q * perGrain + 1e-6) + 1) * grain - q;
      if (ahead <= reach) return ahead / rate;
    }
    return h;
  }

  // 2^floor(log2 x) for a positive normal x, from its exponent bits (no libm call).
  static double powerOfTwoBelow(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    bits &= 0x7ff0000000000000ull;
    std::memcpy(&x, &bits, sizeof bits);
    return x;
  }

  // 1 / x for x a power of two, from its exponent bits where both are normal
  // numbers well inside the range (no division).
  static double reciprocalOfPowerOfTwo(double x) {
    if (!(x >= 0x1p-1000 && x <= 0x1p1000)) return 1.0 / x;
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    bits = 0x7fe0000000000000ull - bits;
    std::memcpy(&x, &bits, sizeof bits);
    return x;
  }

  // Readies lane a for this round's step, or ends it; true if the ray is done.
  bool prepare(LaneState& l, int a, Round& round) const {
    if (l.steps >= ts_.maxSteps) {
      finish(l, RayStatus::StepLimit);
      return true;
    }
    const Vec3 dir = directionOf<S>(l.y);
    if constexpr (HasQuietRegions<M>::value)
      if (crossQuiet(l, dir) || handOff(l)) return true;
    double hl = l.h;
    const double scale = ts_.stepScale(dir); // stepSize in cells along dir
    if constexpr (HasStepBounds<M>::value)
      if (bounded_) // never below what the cap of stepSize would give
        hl = std::max(medium_.boundedStep(l.y.r, dir, hl, level_), std::min(hl, h_ * scale));
    bool aligned = hl < l.h;
    if constexpr (HasLevelKnots<M>::value) {
      if (adaptive_) { // the level's cap and knots; cut by either, l.h may grow
        const int level = medium_.stepLevel(l.y.r, dir, hl);
        hl = alignedStep(l.y.r, dir, std::min(hl, levelCap_[std::size_t(level)] * scale),
                         levelKnotInv_[std::size_t(level)]);
        aligned = hl < l.h;
      }
    } else if constexpr (HasKnots<M>::value) {
      if (adaptive_) {
        hl = alignedStep(l.y.r, dir, hl, knotInv_);
        aligned = hl < l.h;
      }
    }
    if constexpr (HasInterfaces<M>::value) {
      // Stop just short of the surface, then cross it in a step of 2 eps: every
      // RK4 stage then samples one side only, the side its step lies on.
      const double t = medium_.distanceToInterface(l.y.r, dir), eps = 1e-9 * h_;
      if (t < hl) hl = t > 2.0 * eps ? t - eps : t + eps;
    }
    if (box_.contains(l.y.r + hl * dir)) {
      round.ys[round.count] = l.y;
      round.hs[round.count] = hl;
      round.aligned[round.count] = aligned;
      round.scale[round.count] = scale;
      round.samples.start[round.count] = l.at;
      round.samples.have[round.count] = l.have;
      round.slot[round.count++] = a;
      return false;
    }
    const RayStatus st = land(l, hl);
    if (st == RayStatus::StepLimit) return handOff(l);
    finish(l, st);
    return true;
  }

  // The lockstep step of the round's lanes; adaptive steps are accepted or
  // retried shorter.
  void advance(LaneState* lanes, Round& round) const {
    OdeState next[kLanes];
    double err[kLanes] = {};
    L::step(medium_, ts_.scheme, ts_.bfec, round.ys, round.hs, next, round.count,
            adaptive_ ? err : nullptr, adaptive_ ? &round.samples : nullptr);
    for (int c = 0; c < round.count; ++c) {
      LaneState& l = lanes[round.slot[c]];
      const double hs = round.hs[c];
      if (adaptive_) {
        // Local error per unit length against the budget per unit length; the
        // embedded estimate is O(h^4), the budget O(h): scale by the cube root.
        // Past a ratio of 11 the factor exceeds 2, the most a step grows:
        // no cube root is needed (most steps of a smooth field).
        const double allowed = errPerLength_ * hs, e = err[c];
        const double factor = e > 0 && allowed < 11.0 * e ? 0.9 * std::cbrt(allowed / e) : 2.0;
        if (e > allowed && hs > hMin_) { // reject: retry shorter (the work still counts)
          l.h = std::max(hMin_, hs * std::max(0.2, factor));
          l.at = round.samples.start[c], l.have = true;
          ++l.steps;
          continue;
        }
        const double cap = hCap_ * round.scale[c];
        if (hs >= l.h)
          l.h = std::min(cap, hs * std::min(2.0, std::max(1.0, factor)));
        else if (round.aligned[c]) // cut by a knot plane or a bound: may grow, never shrink
          l.h = std::min(cap, std::max(l.h, hs * std::min(2.0, factor)));
      }
      const RayStatus st = accept(l, next[c], false);
      l.at = round.samples.end[c], l.have = adaptive_;
      if (st != RayStatus::StepLimit) {
        finish(l, st);
        round.done[round.slot[c]] = true;
      } else if (handOff(l)) {
        round.done[round.slot[c]] = true;
      }
    }
  }

  const M& medium_;
  const TraceSettings& ts_;
  const Ray* in_;
  TraceResult* out_;
  const PieceRegion* region_ = nullptr;
  const PieceRay* pin_ = nullptr;
  PieceRay* pout_ = nullptr;
  const Box box_;
  const double nAmb_, h_;
  const bool adaptive_;
  const double hMin_, errPerLength_;
  Vec3 knotInv_{};
  double knotLow_ = 0;
  std::vector<Vec3> levelKnotInv_; // per level of a HasLevelKnots medium
  std::vector<double> levelCap_;   // its longest step
  bool bounded_ = false;           // steps bounded per brick, up to hCap_
  double hCap_ = h_, level_ = 0;
};

template <class M>
void traceRays(const M& medium, const TraceSettings& ts, const Ray* in, TraceResult* out,
               std::size_t n) {
  if (ts.system == RaySystem::UnitDirection)
    LaneTracer<RaySystem::UnitDirection, M>(medium, ts, in, out).run(n);
  else
    LaneTracer<RaySystem::OpticalVector, M>(medium, ts, in, out).run(n);
}

} // namespace detail

// Traces one ray through the medium. The returned ray sits where it left the
// medium's box (or where it stopped); the caller continues it straight.
template <class M> TraceResult traceRay(const M& medium, const TraceSettings& ts, const Ray& ray) {
  TraceResult r;
  detail::traceRays(medium, ts, &ray, &r, 1);
  return r;
}

} // namespace schlieren
