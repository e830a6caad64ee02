#pragma once
// A refractive-index field sampled on a uniform grid and reconstructed with
// cardinal cubic B-splines: n and grad n anywhere inside the grid's bounds.
#include "schlieren/medium/BSpline.h"
#include "schlieren/medium/DeflectionColumns.h"
#include "schlieren/medium/GradientSettings.h"
#include "schlieren/medium/Grid.h"
#include "schlieren/medium/Lattice.h"
#include "schlieren/medium/Medium.h"
#include "schlieren/medium/QuietBricks.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <vector>

namespace schlieren {

// Scalar is the coefficient storage type (float or double).
//
// Storage: coefficients of (n - ambient) so that single precision keeps ~7
// significant digits of the small gas perturbation rather than of n ~ 1. The
// array is padded by 2 mirrored coefficients on every side, so a lookup never
// branches on the boundary. Channels are interleaved per point (n, dn/dx,
// dn/dy, dn/dz) in GridGradient mode: the 4 x-taps of one (y, z) row are then
// 16 contiguous values, one cache line in float, and the tap loop is a
// 16-wide multiply-add that the compiler vectorises. SplineDerivative stores n
// alone (4 contiguous values per row) and applies value and derivative weights
// to the same taps: a quarter of the memory for slightly more arithmetic.
template <class Scalar> class SplineMedium {
public:
  // samples: grid.sampleCount() values of n, x fastest. Throws InvalidInput for
  // an invalid grid, a wrong sample count, or a non-finite or non-positive n
  // (message names the index and value). The input is not modified. Building
  // runs on as many threads as ex allows.
  SplineMedium(const UniformGrid& grid, const double* samples, std::size_t sampleCount,
               double ambientIndex, GradientMethod method = GradientMethod::SplineDerivative,
               const ExecutionSettings& ex = {});

  // n slab by slab: fill(k, slab, rim) writes slab k's dims[0] x dims[1]
  // values of n (x fastest), called for k in order; it may throw. rim: only
  // the samples on the grid's boundary are read (the others may be left).
  using SlabSource = std::function<void(int k, double* slab, bool rim)>;
  // The spline derivative with no copy of the volume: each slab goes straight
  // into the coefficients as n - ambient, which are then prefiltered in place.
  // ambientIndex NaN: the mean of n over the grid's boundary samples, exactly
  // as boundaryMeanIndex (Ambient.h) adds them, from a first pass over the
  // slabs' rims. Checks as the constructor above.
  SplineMedium(const UniformGrid& grid, const SlabSource& slabs, double ambientIndex,
               const ExecutionSettings& ex = {});

  MediumSample sample(const Vec3& worldPoint) const {
    // Index coordinates by multiplication: no division in the hot path.
    const Vec3 u{(worldPoint.x - uOrigin_.x) * invh_.x, (worldPoint.y - uOrigin_.y) * invh_.y,
                 (worldPoint.z - uOrigin_.z) * invh_.z};
    if (!(u.x >= uLo_[0] && u.x <= uHi_[0] && u.y >= uLo_[1] && u.y <= uHi_[1] && u.z >= uLo_[2] &&
          u.z <= uHi_[2]))
      return {ambient_, {}};
    return method_ == GradientMethod::SplineDerivative ? sampleSpline(u) : sampleGridGradient(u);
  }
  // sample() of count points at once (the tracer's lanes, one RK4 stage). The
  // spline derivative then lays four rays across one vector
  // (SplineMediumBatch.h); it agrees with sample() to float round-off, and a
  // point's result does not depend on the others. GridGradient samples one by one.
  inline void sampleMany(const PointBatch& p, int count, SampleBatch& s) const;
  // Off: sampleMany is sample() point by point, the portable reference that
  // the batched path is tested against. On by default.
  void setBatchedSampling(bool on) { batched_ = on; }
  bool batchedSampling() const { return batched_; }
  Box bounds() const { return grid_.bounds(); }
  double ambientIndex() const { return ambient_; }
  // Where the spline's pieces meet: planes spaced knotSpacing() apart, with
  // bounds().lo at knot coordinate boundsKnot() (0, or -1/2 for cell data).
  // Adaptive steps end on them (Trace.h).
  Vec3 knotSpacing() const { return grid_.spacing; }
  double boundsKnot() const { return lo_; }
  // An upper bound, from the coefficients, of the integral of |grad n| / n
  // along any path that crosses the grid once along world axis `axis` (rad):
  // what the imager's launch margin follows from. INFINITY if n may reach 0.
  double deflectionBound(int axis) const;
  // deflectionBound in parts, for a medium over a piece of the volume: the
  // maxima of coefficient planes along `along` (planeMax[a] indexed by plane)
  // and the lowest coefficient, over padded-lattice indices [lo, hi) only, so
  // that each piece adds what it owns; then the bound from the whole's maxima.
  void deflectionPlanes(int along, const std::array<std::size_t, 3>& lo,
                        const std::array<std::size_t, 3>& hi, std::vector<double> planeMax[3],
                        double& lowest) const;
  static double deflectionFromPlanes(const std::vector<double> planeMax[3], double lowest,
                                     double ambient, double spacing);
  // The same bound tile by tile across `axis` and layer by layer along it
  // (SplineColumns.cpp): what a ray launched in one place can meet.
  DeflectionColumns deflectionColumns(int axis) const;
  // deflectionColumns in parts, as deflectionPlanes, for a medium placed in
  // `whole` (placeInWhole): the maxima over this medium's padded coefficients
  // [lo, hi) per whole coefficient plane along `axis` and tile (kColumnFields
  // each: |grad n| across and along the axis, then rise and fall along u and v),
  // and the lowest coefficient; then the columns from the whole's maxima.
  std::vector<float> columnPlanes(const UniformGrid& whole, int axis,
                                  const std::array<std::size_t, 3>& lo,
                                  const std::array<std::size_t, 3>& hi, double& lowest) const;
  static DeflectionColumns columnsFromPlanes(const UniformGrid& whole, int axis,
                                             const std::vector<float>& planes, double lowest,
                                             double ambient);
  static constexpr int padding() { return kPad; }
  static constexpr std::size_t kColumnFields = 6;
  // A medium over a piece of `whole` (same spacing and centering) whose first
  // sample is the whole's sample `offset`, a multiple of the quiet bricks'
  // edge along each axis: lookups then take their index coordinates, tap
  // fractions and brick coordinates in the whole's frame, so that with the
  // whole's coefficients they round as the whole medium's do.
  void placeInWhole(const UniformGrid& whole, const std::array<int, 3>& offset);
  const UniformGrid& grid() const { return grid_; }
  std::size_t storageBytes() const {
    return coeff_.size() * sizeof(Scalar) + quiet_.size() + stepBound_.size() * sizeof(float);
  }
  // Bytes held at the peak of building from `samples` values of n (besides
  // the caller's): the spline derivative prefilters its coefficients in place
  // (sizeof(Scalar), with the pad and the quiet map about 1.1 of it); the
  // 4-channel methods hold three double volumes and the stored channels.
  static double estimatedBuildBytes(double samples, GradientMethod method) {
    if (method == GradientMethod::SplineDerivative) return samples * 1.1 * sizeof(Scalar);
    return samples * (3 * 8.0 + 4.0 * (sizeof(Scalar) + 8.0));
  }

  // Marks bricks of brickCells^3 cells where every spline coefficient that a
  // lookup inside them touches is within `tolerance` of zero (n = ambient to
  // that tolerance, grad n ~ 0): rays then cross runs of such bricks as straight
  // lines. tolerance is in units of n; 0 disables skipping. The constructor
  // builds the default map (8-cell bricks, 1e-10: far below any gas's
  // refractivity, 2.3e-4 for air at 1 kg/m^3). It also bounds each brick's
  // steps (boundedStep; the spline derivative only).
  void buildQuietMap(int brickCells = 8, double tolerance = 1e-10);
  double quietFraction() const; // share of bricks marked quiet

  // Straight-line distance from p along unit dir through quiet bricks only:
  // 0 if p's brick is not quiet, INFINITY if the run reaches the grid's edge.
  double quietDistance(const Vec3& worldPoint, const Vec3& dir) const {
    if (quiet_.empty()) return 0.0;
    const double p[3] = {((worldPoint.x - uOrigin_.x) * invh_.x - lo_) / brick_,
                         ((worldPoint.y - uOrigin_.y) * invh_.y - lo_) / brick_,
                         ((worldPoint.z - uOrigin_.z) * invh_.z - lo_) / brick_};
    const double d[3] = {dir.x * invh_.x / brick_, dir.y * invh_.y / brick_,
                         dir.z * invh_.z / brick_};
    return quietRun(p, d, bricks_, quiet_.data(), brickShift_);
  }

  // Per brick and axis, what the trace's steps may span: a cubic spline's
  // third derivative jumps at every knot, which the step error estimate does
  // not see. Where the field is smooth the jumps change slowly and their errors
  // cancel within a step (Simpson's rule, which RK4 is on a straight path, is
  // exact on cubics); what is left grows with the jumps' change from knot to
  // knot, the fifth difference of the coefficients. stepScale(b, a) is
  // log2(q^(-1/3)), q the largest |fifth difference| / n along axis a that a
  // lookup in brick b, or a step a few cells past it, meets (64 where q = 0).
  bool hasStepBounds() const { return !stepBound_.empty(); }
  // The largest stepScale over the bricks that are not quiet: a trace whose
  // level leaves it below 1 gains nothing from the walk (Trace.h skips it).
  double largestStepScale() const { return largestScale_; }
  float stepScale(std::size_t brick, int axis) const { return stepBound_[3 * brick + axis]; }
  const Lattice& brickLattice() const { return bricks_; }
  // The longest step, up to h metres, from worldPoint along unit dir that
  // passes into no brick allowing less: brick b allows 2^floor(stepScale(b,
  // a) + level) cells, at least one, along axis a (QuietBricks.h). h where the
  // medium has no bounds.
  double boundedStep(const Vec3& worldPoint, const Vec3& dir, double h, double level) const {
    if (stepBound_.empty()) return h;
    const double p[3] = {((worldPoint.x - uOrigin_.x) * invh_.x - lo_) / brick_,
                         ((worldPoint.y - uOrigin_.y) * invh_.y - lo_) / brick_,
                         ((worldPoint.z - uOrigin_.z) * invh_.z - lo_) / brick_};
    const double d[3] = {dir.x * invh_.x / brick_, dir.y * invh_.y / brick_,
                         dir.z * invh_.z / brick_};
    return schlieren::boundedStep(p, d, bricks_, stepBound_.data(), brick_, level, h, brickShift_);
  }

private:
  static constexpr int kPad = 2;

  void buildStepBounds(); // stepBound_ over bricks_, from the coefficients

  void initGeometry(); // index mapping and the padded lattice, from grid_
  // The spline derivative's coefficients from slabs of n (see SlabSource).
  void buildFromSlabs(const SlabSource& slabs, bool boundaryAmbient, const ExecutionSettings& ex);
  // Prefiltered coefficients `c` into channel `channel` of the 4-channel
  // padded lattice, the padding mirrored (odd along a derivative's own axis).
  void storeChannel(const std::vector<double>& c, int channel, const ExecutionSettings& ex);

  // Locates the 4x4x4 tap block and the fractional weights for index point u.
  const Scalar* taps(const Vec3& u, int channels, Scalar t[3]) const {
    // u lies in [-1/2, N - 1/2], so the taps floor(u)-1 .. floor(u)+2 stay within
    // the 2-wide padding on both sides.
    const long ix = long(std::floor(u.x)), iy = long(std::floor(u.y)), iz = long(std::floor(u.z));
    t[0] = Scalar(u.x - double(ix));
    t[1] = Scalar(u.y - double(iy));
    t[2] = Scalar(u.z - double(iz));
    const std::size_t i = std::size_t(ix - shift_[0] - 1 + kPad),
                      j = std::size_t(iy - shift_[1] - 1 + kPad),
                      k = std::size_t(iz - shift_[2] - 1 + kPad);
    return coeff_.data() + padded_.index(i, j, k) * std::size_t(channels);
  }

  // Four lanes of Scalar: one x-row of taps (SplineDerivative) or one tap's four
  // channels (GridGradient). GCC/Clang vector extensions lower this to SSE/AVX
  // where present and to scalar code elsewhere.
  typedef Scalar Lanes __attribute__((vector_size(4 * sizeof(Scalar))));
  typedef Scalar Half __attribute__((vector_size(8 * sizeof(Scalar))));
  typedef Scalar Quad __attribute__((vector_size(16 * sizeof(Scalar)))); // 4 rays x 4 lanes
  static Lanes load(const Scalar* p) {
    Lanes v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  }

  // The weights of all three axes at once, lane a = axis a: W[q][a] is tap q's
  // value weight on axis a, D[q][a] its derivative weight.
  static void weights3(const Scalar t[3], Lanes W[4], Lanes D[4]) {
    const Lanes T = {t[0], t[1], t[2], 0}, S = Scalar(1) - T, T2 = T * T, S2 = S * S;
    W[0] = S2 * S * Scalar(1.0 / 6.0);
    W[1] = Scalar(2.0 / 3.0) - T2 + Scalar(0.5) * T2 * T;
    W[2] = Scalar(2.0 / 3.0) - S2 + Scalar(0.5) * S2 * S;
    W[3] = T2 * T * Scalar(1.0 / 6.0);
    D[0] = Scalar(-0.5) * S2;
    D[1] = T * (Scalar(1.5) * T - Scalar(2));
    D[2] = S * (Scalar(2) - Scalar(1.5) * S);
    D[3] = Scalar(0.5) * T2;
  }
  // The four taps' weights on one axis, from weights3's W or D.
  static Lanes onAxis(const Lanes L[4], int axis) {
    const Lanes v = {L[0][axis], L[1][axis], L[2][axis], L[3][axis]};
    return v;
  }

  MediumSample sampleSpline(const Vec3& u) const {
    Scalar t[3];
    const Scalar* base = taps(u, 1, t);
    Lanes W[4], D[4];
    weights3(t, W, D);
    const Lanes wx = onAxis(W, 0), dx = onAxis(D, 0), wy = onAxis(W, 1), dy = onAxis(D, 1),
                wz = onAxis(W, 2), dz = onAxis(D, 2);
    // Separably: each z-slab's x-rows summed over y with wy and dy, then the
    // slabs over z, giving x-rows weighted by (wy wz), (dy wz) and (wy dz).
    Lanes a = {}, b = {}, c = {};
    for (int kz = 0; kz < 4; ++kz) {
      const Scalar* slab = base + std::size_t(kz) * padded_.stride(2);
      Lanes v = {}, d = {};
      for (int ky = 0; ky < 4; ++ky) {
        const Lanes row = load(slab + std::size_t(ky) * padded_.stride(1));
        v += wy[ky] * row;
        d += dy[ky] * row;
      }
      a += wz[kz] * v;
      b += wz[kz] * d;
      c += dz[kz] * v;
    }
    const Lanes pn = wx * a, px = dx * a, py = wx * b, pz = wx * c;
    const Scalar n = (pn[0] + pn[1]) + (pn[2] + pn[3]), gx = (px[0] + px[1]) + (px[2] + px[3]),
                 gy = (py[0] + py[1]) + (py[2] + py[3]), gz = (pz[0] + pz[1]) + (pz[2] + pz[3]);
    return {ambient_ + double(n),
            {double(gx) * invh_.x, double(gy) * invh_.y, double(gz) * invh_.z}};
  }

  // The spline derivative of points g .. g + 3 of a batch (SplineMediumBatch.h).
  inline void sampleSpline4(const PointBatch& p, int g, int count, SampleBatch& out) const;

  MediumSample sampleGridGradient(const Vec3& u) const {
    Scalar t[3];
    const Scalar* base = taps(u, 4, t);
    Lanes W[4], D[4];
    weights3(t, W, D);
    const Lanes wx = onAxis(W, 0), wy = onAxis(W, 1), wz = onAxis(W, 2);
    // One (y, z) row is 4 x-taps x 4 channels = 16 contiguous values, taken as
    // two 8-wide halves (x-taps 0-1 and 2-3); summed over y, then over z.
    Half acc0 = {}, acc1 = {};
    for (int kz = 0; kz < 4; ++kz) {
      const Scalar* slab = base + std::size_t(kz) * padded_.stride(2) * 4;
      Half v0 = {}, v1 = {};
      for (int ky = 0; ky < 4; ++ky) {
        const Scalar* row = slab + std::size_t(ky) * padded_.stride(1) * 4;
        Half h0, h1;
        std::memcpy(&h0, row, sizeof(h0));
        std::memcpy(&h1, row + 8, sizeof(h1));
        v0 += wy[ky] * h0;
        v1 += wy[ky] * h1;
      }
      acc0 += wz[kz] * v0;
      acc1 += wz[kz] * v1;
    }
    Scalar out[4];
    for (int ch = 0; ch < 4; ++ch)
      out[ch] = wx[0] * acc0[ch] + wx[1] * acc0[4 + ch] + wx[2] * acc1[ch] + wx[3] * acc1[4 + ch];
    return {ambient_ + double(out[0]), {double(out[1]), double(out[2]), double(out[3])}};
  }

  UniformGrid grid_;
  double ambient_;
  GradientMethod method_;
  Vec3 invh_;
  Vec3 uOrigin_; // world point at index coordinate 0
  double lo_;    // lowest valid index coordinate (0 or -1/2)
  double hi_[3]; // highest valid index coordinate per axis
  // The same in the frame lookups use (a whole's, see placeInWhole), where
  // this grid's first sample is at shift_ and its first brick at brickShift_.
  double uLo_[3], uHi_[3];
  long shift_[3] = {0, 0, 0}, brickShift_[3] = {0, 0, 0};
  Lattice padded_; // the coefficients: the grid and kPad more on every side
  std::vector<Scalar> coeff_;
  std::vector<std::uint8_t> quiet_; // per brick, x fastest; empty: no skipping
  std::vector<float> stepBound_;    // per brick, 3 axes (stepScale); empty: no bounds
  double largestScale_ = 64;
  Lattice bricks_;
  double brick_ = 8.0; // cells per brick edge
  bool batched_ = true;
};

} // namespace schlieren

#include "schlieren/medium/SplineMediumBatch.h"

namespace schlieren {

extern template class SplineMedium<float>;
extern template class SplineMedium<double>;

} // namespace schlieren
