#include "schlieren/medium/PrefilterInPlace.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace schlieren {

namespace {
constexpr std::size_t B = kPrefilterLines;
constexpr std::size_t KMax = std::size_t(kPrefilterReachDouble);

// e: B interleaved lines of n samples and K mirrored ones on either side
// (e[(k + K) * B + b] is sample k of line b); out(k, c) takes the B
// coefficients of sample k. Each sum adds its symmetric pairs from the
// outermost in (the small terms first), then the centre: the same
// operations for every sample, wherever it lies in its line. This file is
// built without floating-point contraction, so no code path fuses them
// differently from another.
template <class Out> void directBlock(const double* e, std::size_t n, std::size_t K, Out&& out) {
  const std::array<double, KMax + 1>& h = prefilterTaps();
  double acc[B];
  for (std::size_t k = 0; k < n; ++k) {
    const double* c = e + (k + K) * B;
    for (std::size_t b = 0; b < B; ++b)
      acc[b] = h[K] * ((c - K * B)[b] + (c + K * B)[b]);
    for (std::size_t m = K - 1; m >= 1; --m) {
      const double *lo = c - m * B, *hi = c + m * B;
      for (std::size_t b = 0; b < B; ++b)
        acc[b] += h[m] * (lo[b] + hi[b]);
    }
    for (std::size_t b = 0; b < B; ++b)
      acc[b] += h[0] * c[b];
    out(k, acc);
  }
}

template <class Scalar> Scalar flushed(double v) {
  return std::fabs(v) < 1e-30 ? Scalar(0) : Scalar(v);
}

// Filters the interior lines along `axis`: blocks of B lines adjacent along
// the fastest other axis, gathered into the buffer and scattered back.
// Sample g of a line of n (step `stride`) extended past both faces by point
// reflection, X(-k) = 2 X(0) - X(k), as often as g needs.
template <class Scalar>
double pointReflected(const Scalar* line, std::size_t stride, long g, long n) {
  double add = 0, sign = 1;
  while (g < 0 || g > n - 1) {
    add += sign * 2.0 * double(line[g < 0 ? 0 : std::size_t(n - 1) * stride]);
    g = g < 0 ? -g : 2 * (n - 1) - g;
    sign = -sign;
  }
  return add + sign * double(line[std::size_t(g) * stride]);
}

template <class Scalar>
void filterAxis(Scalar* data, const std::array<int, 3>& dims, const std::size_t stride[3],
                std::size_t origin, int axis, Mirror mirror, const ExecutionSettings& ex,
                bool pointReflect = false) {
  const std::size_t K = std::size_t(prefilterReach<Scalar>());
  const int ax = axis == 0 ? 1 : 0, bx = axis == 2 ? 1 : 2;
  const std::size_t n = std::size_t(dims[axis]), na = std::size_t(dims[ax]);
  if (n < 2) return; // one sample is its own coefficient
  const std::size_t blocks = (na + B - 1) / B;
  auto run = [&](std::size_t t0, std::size_t t1) {
    std::vector<double> buf((n + 2 * K) * B);
    for (std::size_t t = t0; t < t1; ++t) {
      const std::size_t b = t / blocks, a0 = (t % blocks) * B, m = std::min(B, na - a0);
      Scalar* base = data + origin + b * stride[bx] + a0 * stride[ax];
      // Short blocks repeat their last line: the lanes stay busy, nothing is
      // written. Along y and z the B lines of a sample are contiguous.
      for (std::size_t q = 0; q < n + 2 * K; ++q) {
        if (pointReflect && (q < K || q >= n + K)) {
          for (std::size_t l = 0; l < B; ++l)
            buf[q * B + l] = pointReflected(base + std::min(l, m - 1) * stride[ax], stride[axis],
                                            long(q) - long(K), long(n));
          continue;
        }
        const std::size_t k = q >= K && q < n + K
                                  ? q - K
                                  : std::size_t(mirrorIndex(long(q) - long(K), long(n), mirror));
        const Scalar* p = base + k * stride[axis];
        for (std::size_t l = 0; l < B; ++l)
          buf[q * B + l] = double(p[std::min(l, m - 1) * stride[ax]]);
      }
      directBlock(buf.data(), n, K, [&](std::size_t k, const double* c) {
        Scalar* p = base + k * stride[axis];
        for (std::size_t l = 0; l < m; ++l)
          p[l * stride[ax]] = flushed<Scalar>(c[l]);
      });
    }
  };
  parallelFor({0, blocks * std::size_t(dims[bx])}, ex, run);
}

// The pad as the mirror image of the interior: rows first, then whole rows
// of the y pad, then whole slabs of the z pad.
template <class Scalar>
void mirrorPad(Scalar* data, const std::array<int, 3>& dims, int pad, Mirror mirror) {
  const std::size_t px = std::size_t(dims[0] + 2 * pad), py = std::size_t(dims[1] + 2 * pad),
                    pz = std::size_t(dims[2] + 2 * pad);
  auto src = [&](std::size_t p, int axis) {
    return std::size_t(mirrorIndex(long(p) - pad, dims[axis], mirror) + pad);
  };
  for (std::size_t k = std::size_t(pad); k < std::size_t(pad + dims[2]); ++k)
    for (std::size_t j = std::size_t(pad); j < std::size_t(pad + dims[1]); ++j) {
      Scalar* row = data + (k * py + j) * px;
      for (std::size_t i = 0; i < px; ++i)
        if (i < std::size_t(pad) || i >= std::size_t(pad + dims[0])) row[i] = row[src(i, 0)];
    }
  for (std::size_t k = std::size_t(pad); k < std::size_t(pad + dims[2]); ++k)
    for (std::size_t j = 0; j < py; ++j)
      if (j < std::size_t(pad) || j >= std::size_t(pad + dims[1]))
        std::memcpy(data + (k * py + j) * px, data + (k * py + src(j, 1)) * px,
                    px * sizeof(Scalar));
  for (std::size_t k = 0; k < pz; ++k)
    if (k < std::size_t(pad) || k >= std::size_t(pad + dims[2]))
      std::memcpy(data + k * py * px, data + src(k, 2) * py * px, px * py * sizeof(Scalar));
}

} // namespace

const std::array<double, KMax + 1>& prefilterTaps() {
  static const std::array<double, KMax + 1> taps = [] {
    std::array<double, KMax + 1> h{};
    double zk = 1.0;
    for (std::size_t k = 0; k <= KMax; ++k, zk *= kBSplinePole)
      h[k] = 1.7320508075688772 * zk; // sqrt(3) = -6 z / (1 - z^2)
    return h;
  }();
  return taps;
}

void prefilterLines(double* c, std::size_t n, std::size_t lines, Mirror mirror, int reach) {
  if (n < 2) return;
  const std::size_t K = std::size_t(std::clamp(reach, 1, kPrefilterReachDouble));
  std::vector<double> buf((n + 2 * K) * B);
  for (std::size_t l0 = 0; l0 < lines; l0 += B) {
    const std::size_t m = std::min(B, lines - l0);
    for (std::size_t q = 0; q < n + 2 * K; ++q) {
      const std::size_t k = std::size_t(mirrorIndex(long(q) - long(K), long(n), mirror));
      for (std::size_t l = 0; l < B; ++l)
        buf[q * B + l] = c[k * lines + l0 + std::min(l, m - 1)];
    }
    directBlock(buf.data(), n, K, [&](std::size_t k, const double* v) {
      for (std::size_t l = 0; l < m; ++l)
        c[k * lines + l0 + l] = v[l];
    });
  }
}

template <class Scalar>
void prefilterPadded(Scalar* data, const std::array<int, 3>& dims, int pad, Mirror mirror,
                     const ExecutionSettings& ex) {
  const std::size_t px = std::size_t(dims[0] + 2 * pad), py = std::size_t(dims[1] + 2 * pad);
  const std::size_t stride[3] = {1, px, px * py};
  const std::size_t origin = std::size_t(pad) * (stride[0] + stride[1] + stride[2]);
  for (int axis = 0; axis < 3; ++axis)
    filterAxis(data, dims, stride, origin, axis, mirror, ex);
  mirrorPad(data, dims, pad, mirror);
}

void prefilterDirect(double* data, const std::array<int, 3>& dims, Mirror mirror, bool pointReflect,
                     const ExecutionSettings& ex) {
  const std::size_t px = std::size_t(dims[0]), py = std::size_t(dims[1]);
  const std::size_t stride[3] = {1, px, px * py};
  for (int axis = 0; axis < 3; ++axis)
    filterAxis(data, dims, stride, 0, axis, mirror, ex, pointReflect);
}

template void prefilterPadded<float>(float*, const std::array<int, 3>&, int, Mirror,
                                     const ExecutionSettings&);
template void prefilterPadded<double>(double*, const std::array<int, 3>&, int, Mirror,
                                      const ExecutionSettings&);

} // namespace schlieren
