#pragma once
// SplineMedium's batched lookup: the spline derivative for four rays at once,
// laid across one 16-lane vector as 4 rays x 4 x-taps. Each ray's x-row of taps
// is 4 contiguous coefficients, so a register is four 4-wide row loads (with
// AVX-512: two loads, two inserts from memory, one 256-bit insert); the y and
// z weights are broadcast within each ray's 4-lane group. Lanes of
// different rays never mix: a ray's sample does not depend on its batch mates.
// GCC/Clang vector extensions: AVX-512 holds a vector in one register, AVX2 in
// two, and builds without -march=native lower it to SSE2 or scalar code.
// Included by SplineMedium.h; not for direct use.

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace schlieren {

// Lane 4r + c of the result takes lane 4r + k of v: within every ray's group,
// broadcast element k.
#define SCHLIEREN_SPLAT4(v, k)                                                                     \
  __builtin_shufflevector(v, v, k, k, k, k, 4 + k, 4 + k, 4 + k, 4 + k, 8 + k, 8 + k, 8 + k,       \
                          8 + k, 12 + k, 12 + k, 12 + k, 12 + k)
// Interleaves within groups: (a0 b0 a2 b2) and (a1 b1 a3 b3) per group.
#define SCHLIEREN_EVEN4(a, b)                                                                      \
  __builtin_shufflevector(a, b, 0, 16, 2, 18, 4, 20, 6, 22, 8, 24, 10, 26, 12, 28, 14, 30)
#define SCHLIEREN_ODD4(a, b)                                                                       \
  __builtin_shufflevector(a, b, 1, 17, 3, 19, 5, 21, 7, 23, 9, 25, 11, 27, 13, 29, 15, 31)
// Pairs within groups: (a0 a1 b0 b1) and (a2 a3 b2 b3) per group.
#define SCHLIEREN_LOW4(a, b)                                                                       \
  __builtin_shufflevector(a, b, 0, 1, 16, 17, 4, 5, 20, 21, 8, 9, 24, 25, 12, 13, 28, 29)
#define SCHLIEREN_HIGH4(a, b)                                                                      \
  __builtin_shufflevector(a, b, 2, 3, 18, 19, 6, 7, 22, 23, 10, 11, 26, 27, 14, 15, 30, 31)

template <class Scalar>
void SplineMedium<Scalar>::sampleSpline4(const PointBatch& p, int g, int count,
                                         SampleBatch& out) const {
  typedef Scalar Pair __attribute__((vector_size(8 * sizeof(Scalar))));
  typedef double D4 __attribute__((vector_size(32)));
  typedef long long L4 __attribute__((vector_size(32)));
  // Index coordinates, the tap blocks and the fractions of rays g .. g + 3,
  // four lanes at a time. Lanes past count repeat point 0; a point outside the
  // grid is looked up at the lowest corner and its sample replaced by the
  // ambient one.
  D4 wx4, wy4, wz4;
  if (g + 4 <= count) {
    std::memcpy(&wx4, p.x + g, sizeof(D4));
    std::memcpy(&wy4, p.y + g, sizeof(D4));
    std::memcpy(&wz4, p.z + g, sizeof(D4));
  } else {
    for (int r = 0; r < 4; ++r) {
      const int i = g + r < count ? g + r : 0;
      wx4[r] = p.x[i], wy4[r] = p.y[i], wz4[r] = p.z[i];
    }
  }
  const D4 ux = (wx4 - uOrigin_.x) * invh_.x, uy = (wy4 - uOrigin_.y) * invh_.y,
           uz = (wz4 - uOrigin_.z) * invh_.z;
  const L4 inside = (ux >= uLo_[0]) & (ux <= uHi_[0]) & (uy >= uLo_[1]) & (uy <= uHi_[1]) &
                    (uz >= uLo_[2]) & (uz <= uHi_[2]);
  const D4 ua[3] = {inside ? ux : D4{} + uLo_[0], inside ? uy : D4{} + uLo_[1],
                    inside ? uz : D4{} + uLo_[2]};
  // floor as a truncation corrected below zero: exact for |u| < 2^52.
  L4 cell[3];
  D4 fl[3];
  for (int a = 0; a < 3; ++a) {
    const L4 c = __builtin_convertvector(ua[a], L4);
    const D4 f = __builtin_convertvector(c, D4);
    const L4 above = f > ua[a];
    cell[a] = c + above; // true is -1
    fl[a] = above ? f - 1.0 : f;
  }
  const L4 cx = cell[0], cy = cell[1], cz = cell[2];
  const long long sy = (long long)padded_.stride(1), sz = (long long)padded_.stride(2);
  const L4 off = (cx - (shift_[0] + 1 - kPad)) + (cy - (shift_[1] + 1 - kPad)) * sy +
                 (cz - (shift_[2] + 1 - kPad)) * sz;
  const Scalar* base[4];
  for (int r = 0; r < 4; ++r)
    base[r] = coeff_.data() + off[r];
  const D4 t[3] = {ua[0] - fl[0], ua[1] - fl[1], ua[2] - fl[2]};
  // Lane 4r + a: ray r, axis a (lane 3 of each group unused), as weights3.
  typedef Scalar S4 __attribute__((vector_size(4 * sizeof(Scalar))));
  const Pair t01 =
                 __builtin_shufflevector(__builtin_convertvector(t[0], S4),
                                         __builtin_convertvector(t[1], S4), 0, 1, 2, 3, 4, 5, 6, 7),
             t2z = __builtin_shufflevector(__builtin_convertvector(t[2], S4), S4{}, 0, 1, 2, 3, 4,
                                           5, 6, 7);
  const Quad tAxis =
      __builtin_shufflevector(t01, t2z, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const Quad T =
      __builtin_shufflevector(tAxis, tAxis, 0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15);
  const Quad S = Scalar(1) - T, T2 = T * T, S2 = S * S;
  const Quad W[4] = {S2 * S * Scalar(1.0 / 6.0), Scalar(2.0 / 3.0) - T2 + Scalar(0.5) * T2 * T,
                     Scalar(2.0 / 3.0) - S2 + Scalar(0.5) * S2 * S, T2 * T * Scalar(1.0 / 6.0)};
  const Quad D[4] = {Scalar(-0.5) * S2, T * (Scalar(1.5) * T - Scalar(2)),
                     S * (Scalar(2) - Scalar(1.5) * S), Scalar(0.5) * T2};
  // One 4-tap x-row of each ray: the four rays' rows side by side.
  auto row = [&](long long at) {
#if defined(__AVX512F__)
    if constexpr (sizeof(Scalar) == 4) {
      // Two-step inserts from memory: no cross-lane shuffle of a whole register.
      const __m256 r01 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(base[0] + at)),
                                              _mm_loadu_ps(base[1] + at), 1);
      const __m256 r23 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(base[2] + at)),
                                              _mm_loadu_ps(base[3] + at), 1);
      return Quad(__builtin_shufflevector(Pair(r01), Pair(r23), 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10,
                                          11, 12, 13, 14, 15));
    }
#endif
    const Lanes r0 = load(base[0] + at), r1 = load(base[1] + at), r2 = load(base[2] + at),
                r3 = load(base[3] + at);
    const Pair p01 = __builtin_shufflevector(r0, r1, 0, 1, 2, 3, 4, 5, 6, 7);
    const Pair p23 = __builtin_shufflevector(r2, r3, 0, 1, 2, 3, 4, 5, 6, 7);
    return Quad(
        __builtin_shufflevector(p01, p23, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
  };
  // As sampleSpline: x-rows summed over y with wy and dy, then over z.
  Quad a = {}, b = {}, c = {};
  for (int kz = 0; kz < 4; ++kz) {
    const Quad wz = SCHLIEREN_SPLAT4(W[kz], 2), dz = SCHLIEREN_SPLAT4(D[kz], 2);
    Quad v = {}, d = {};
    for (int ky = 0; ky < 4; ++ky) {
      const Quad rw = row(kz * sz + ky * sy);
      v += SCHLIEREN_SPLAT4(W[ky], 1) * rw;
      d += SCHLIEREN_SPLAT4(D[ky], 1) * rw;
    }
    a += wz * v;
    b += wz * d;
    c += dz * v;
  }
  // The x weights transposed into each group: lane 4r + q = tap q's weight.
  const Quad w01 = SCHLIEREN_EVEN4(W[0], W[1]), w23 = SCHLIEREN_EVEN4(W[2], W[3]);
  const Quad d01 = SCHLIEREN_EVEN4(D[0], D[1]), d23 = SCHLIEREN_EVEN4(D[2], D[3]);
  const Quad wx = SCHLIEREN_LOW4(w01, w23), dx = SCHLIEREN_LOW4(d01, d23);
  const Quad pn = wx * a, px = dx * a, py = wx * b, pz = wx * c;
  // Per group (pn0 + pn1) + (pn2 + pn3) and likewise for px, py, pz, as the
  // one-ray path sums them: lane 4r + ch = channel ch of ray r.
  const Quad s01 = SCHLIEREN_EVEN4(pn, px) + SCHLIEREN_ODD4(pn, px);
  const Quad s23 = SCHLIEREN_EVEN4(py, pz) + SCHLIEREN_ODD4(py, pz);
  const Quad sum = SCHLIEREN_LOW4(s01, s23) + SCHLIEREN_HIGH4(s01, s23);
  // Channel-major (lane 4 ch + r), as the batch holds them.
  const Quad soa =
      __builtin_shufflevector(sum, sum, 0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15);
#define SCHLIEREN_CHANNEL(ch)                                                                      \
  __builtin_convertvector(                                                                         \
      S4(__builtin_shufflevector(soa, soa, 4 * ch, 4 * ch + 1, 4 * ch + 2, 4 * ch + 3)), D4)
  const D4 zero = {}, n = inside ? ambient_ + SCHLIEREN_CHANNEL(0) : zero + ambient_,
           gx = inside ? SCHLIEREN_CHANNEL(1) * invh_.x : zero,
           gy = inside ? SCHLIEREN_CHANNEL(2) * invh_.y : zero,
           gz = inside ? SCHLIEREN_CHANNEL(3) * invh_.z : zero;
#undef SCHLIEREN_CHANNEL
  std::memcpy(out.n + g, &n, sizeof(D4));
  std::memcpy(out.gx + g, &gx, sizeof(D4));
  std::memcpy(out.gy + g, &gy, sizeof(D4));
  std::memcpy(out.gz + g, &gz, sizeof(D4));
}

#undef SCHLIEREN_SPLAT4
#undef SCHLIEREN_EVEN4
#undef SCHLIEREN_ODD4
#undef SCHLIEREN_LOW4
#undef SCHLIEREN_HIGH4

template <class Scalar>
void SplineMedium<Scalar>::sampleMany(const PointBatch& p, int count, SampleBatch& s) const {
  if (batched_ && method_ == GradientMethod::SplineDerivative) {
    for (int g = 0; g < count; g += 4)
      sampleSpline4(p, g, count, s);
    return;
  }
  for (int i = 0; i < count; ++i) {
    const MediumSample m = sample({p.x[i], p.y[i], p.z[i]});
    s.n[i] = m.n, s.gx[i] = m.grad.x, s.gy[i] = m.grad.y, s.gz[i] = m.grad.z;
  }
}

} // namespace schlieren
