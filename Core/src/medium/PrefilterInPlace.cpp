#include "schlieren/medium/PrefilterInPlace.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace schlieren {

namespace {
constexpr double z1 = kBSplinePole;
constexpr std::size_t B = kPrefilterLines;

// The causal initial values of B lines (see causalInit in BSpline.cpp).
void causalInitLines(const double* c, std::size_t n, Mirror mirror, double* out) {
  const long N = long(n);
  double sum[B];
  for (std::size_t b = 0; b < B; ++b)
    sum[b] = c[b];
  if (mirror == Mirror::WholeSample) {
    const double zn = std::pow(z1, double(N - 1));
    for (std::size_t b = 0; b < B; ++b)
      sum[b] += zn * c[std::size_t(N - 1) * B + b];
    double zk = z1, z2n = zn * zn / z1;
    for (long k = 1; k <= N - 2; ++k) {
      const double w = zk + z2n;
      for (std::size_t b = 0; b < B; ++b)
        sum[b] += w * c[std::size_t(k) * B + b];
      zk *= z1;
      z2n /= z1;
    }
    for (std::size_t b = 0; b < B; ++b)
      out[b] = sum[b] / (1.0 - zn * zn);
    return;
  }
  double zj = z1;
  for (long j = 1; j <= N; ++j, zj *= z1)
    for (std::size_t b = 0; b < B; ++b)
      sum[b] += zj * c[std::size_t(j - 1) * B + b];
  for (long j = N + 1; j <= 2 * N - 1; ++j, zj *= z1)
    for (std::size_t b = 0; b < B; ++b)
      sum[b] += zj * c[std::size_t(2 * N - j) * B + b];
  for (std::size_t b = 0; b < B; ++b)
    out[b] = sum[b] / (1.0 - zj);
}

// prefilterLine's recursions on B interleaved lines.
void prefilterBlock(double* c, std::size_t n, Mirror mirror) {
  const std::size_t N = n;
  for (std::size_t q = 0; q < N * B; ++q)
    c[q] *= 6.0;
  double init[B];
  causalInitLines(c, n, mirror, init);
  std::memcpy(c, init, sizeof(init));
  for (std::size_t k = 1; k < N; ++k)
    for (std::size_t b = 0; b < B; ++b)
      c[k * B + b] += z1 * c[(k - 1) * B + b];
  double* last = c + (N - 1) * B;
  if (mirror == Mirror::WholeSample)
    for (std::size_t b = 0; b < B; ++b)
      last[b] = z1 / (z1 * z1 - 1.0) * (last[b] + z1 * last[b - B]);
  else
    for (std::size_t b = 0; b < B; ++b)
      last[b] = z1 / (z1 - 1.0) * last[b];
  for (std::size_t k = N - 1; k-- > 0;)
    for (std::size_t b = 0; b < B; ++b)
      c[k * B + b] = z1 * (c[(k + 1) * B + b] - c[k * B + b]);
}

template <class Scalar> Scalar flushed(double v) {
  return std::fabs(v) < 1e-30 ? Scalar(0) : Scalar(v);
}

// Filters the interior lines along `axis`: blocks of B lines adjacent along
// the fastest other axis, gathered into the buffer and scattered back.
template <class Scalar>
void filterAxis(Scalar* data, const std::array<int, 3>& dims, const std::size_t stride[3],
                std::size_t origin, int axis, Mirror mirror, const ExecutionSettings& ex) {
  const int ax = axis == 0 ? 1 : 0, bx = axis == 2 ? 1 : 2;
  const std::size_t n = std::size_t(dims[axis]), na = std::size_t(dims[ax]);
  const std::size_t blocks = (na + B - 1) / B;
  auto run = [&](std::size_t t0, std::size_t t1) {
    std::vector<double> buf(n * B);
    for (std::size_t t = t0; t < t1; ++t) {
      const std::size_t b = t / blocks, a0 = (t % blocks) * B, m = std::min(B, na - a0);
      Scalar* base = data + origin + b * stride[bx] + a0 * stride[ax];
      // Short blocks repeat their last line: the lanes stay busy, nothing is
      // written. Along y and z the B lines of a sample are contiguous.
      for (std::size_t k = 0; k < n; ++k) {
        const Scalar* p = base + k * stride[axis];
        for (std::size_t l = 0; l < B; ++l)
          buf[k * B + l] = double(p[std::min(l, m - 1) * stride[ax]]);
      }
      prefilterBlock(buf.data(), n, mirror);
      for (std::size_t k = 0; k < n; ++k) {
        Scalar* p = base + k * stride[axis];
        for (std::size_t l = 0; l < m; ++l)
          p[l * stride[ax]] = flushed<Scalar>(buf[k * B + l]);
      }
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

void prefilterLines(double* c, std::size_t n, std::size_t lines, Mirror mirror) {
  std::vector<double> buf(n * B);
  for (std::size_t l0 = 0; l0 < lines; l0 += B) {
    const std::size_t m = std::min(B, lines - l0);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t l = 0; l < B; ++l)
        buf[k * B + l] = c[k * lines + l0 + std::min(l, m - 1)];
    prefilterBlock(buf.data(), n, mirror);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t l = 0; l < m; ++l)
        c[k * lines + l0 + l] = buf[k * B + l];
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

template void prefilterPadded<float>(float*, const std::array<int, 3>&, int, Mirror,
                                     const ExecutionSettings&);
template void prefilterPadded<double>(double*, const std::array<int, 3>&, int, Mirror,
                                      const ExecutionSettings&);

} // namespace schlieren
