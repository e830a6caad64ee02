#include "schlieren/medium/BSpline.h"

#include <vector>

namespace schlieren {

namespace {
constexpr double z1 = kBSplinePole;

// Causal initial value c+[0] = sum_k z^k f[-k] over the mirror-extended signal,
// summed exactly over one period (cost O(n), like the filter itself).
double causalInit(const double* c, std::size_t n, std::ptrdiff_t s, Mirror mirror) {
  const long N = long(n);
  if (mirror == Mirror::WholeSample) {
    // Period 2N-2: c+0 = [c0 + z^(N-1) c(N-1) + sum_{k=1}^{N-2} (z^k + z^(2N-2-k)) c_k]
    //                    / (1 - z^(2N-2)).
    const double zn = std::pow(z1, double(N - 1));
    double sum = c[0] + zn * c[(N - 1) * s];
    double zk = z1, z2n = zn * zn / z1; // z^k and z^(2N-2-k) for k = 1
    for (long k = 1; k <= N - 2; ++k) {
      sum += (zk + z2n) * c[k * s];
      zk *= z1;
      z2n /= z1;
    }
    return sum / (1.0 - zn * zn);
  }
  // Half-sample, period 2N: backwards from 0 the signal reads
  // c0, c0, c1, ..., c(N-1), c(N-1), c(N-2), ..., c1.
  double sum = c[0];
  double zj = z1;
  for (long j = 1; j <= N; ++j, zj *= z1)
    sum += zj * c[(j - 1) * s];
  for (long j = N + 1; j <= 2 * N - 1; ++j, zj *= z1)
    sum += zj * c[(2 * N - j) * s];
  return sum / (1.0 - zj); // zj = z^(2N)
}
} // namespace

namespace {
// Odd data: filter one period of the signed periodic extension (period P), whose
// coefficients are periodic too, so both initial values are exact period sums.
void prefilterOddLine(double* c, std::size_t n, std::ptrdiff_t s, Mirror mirror) {
  const long N = long(n);
  const long P = mirror == Mirror::WholeSample ? 2 * N - 2 : 2 * N;
  std::vector<double> e(static_cast<std::size_t>(P));
  for (long k = 0; k < P; ++k)
    e[std::size_t(k)] =
        6.0 * mirrorSign(k, N, mirror, Parity::Odd) * c[mirrorIndex(k, N, mirror) * s];
  const double zP = std::pow(z1, double(P));
  double sum = 0.0, zj = 1.0;
  for (long j = 0; j < P; ++j, zj *= z1)
    sum += zj * e[std::size_t((P - j) % P)];
  e[0] = sum / (1.0 - zP);
  for (long k = 1; k < P; ++k)
    e[std::size_t(k)] += z1 * e[std::size_t(k - 1)];
  // Anticausal: c[k] = -z sum_j z^j c+[k + j], periodic in k.
  sum = 0.0;
  zj = 1.0;
  for (long j = 0; j < P; ++j, zj *= z1)
    sum += zj * e[std::size_t((P - 1 + j) % P)];
  std::vector<double> out(static_cast<std::size_t>(P));
  out[std::size_t(P - 1)] = -z1 * sum / (1.0 - zP);
  for (long k = P - 2; k >= 0; --k)
    out[std::size_t(k)] = z1 * (out[std::size_t(k + 1)] - e[std::size_t(k)]);
  for (long k = 0; k < N; ++k)
    c[k * s] = out[std::size_t(k)];
}
} // namespace

void prefilterLine(double* c, std::size_t n, std::ptrdiff_t s, Mirror mirror, Parity parity) {
  if (n < 2) return;
  if (parity == Parity::Odd) return prefilterOddLine(c, n, s, mirror);
  const long N = long(n);
  for (long k = 0; k < N; ++k)
    c[k * s] *= 6.0; // gain (1 - z)(1 - 1/z)
  c[0] = causalInit(c, n, s, mirror);
  for (long k = 1; k < N; ++k)
    c[k * s] += z1 * c[(k - 1) * s];
  if (mirror == Mirror::WholeSample)
    c[(N - 1) * s] = z1 / (z1 * z1 - 1.0) * (c[(N - 1) * s] + z1 * c[(N - 2) * s]);
  else
    c[(N - 1) * s] = z1 / (z1 - 1.0) * c[(N - 1) * s];
  for (long k = N - 2; k >= 0; --k)
    c[k * s] = z1 * (c[(k + 1) * s] - c[k * s]);
}

void prefilterVolume(double* data, const std::array<int, 3>& dims, Mirror mirror,
                     const ExecutionSettings& ex, int oddAxis) {
  const Lattice lattice(dims);
  const std::ptrdiff_t stride[3] = {1, std::ptrdiff_t(lattice.stride(1)),
                                    std::ptrdiff_t(lattice.stride(2))};
  for (int axis = 0; axis < 3; ++axis) {
    const std::ptrdiff_t len = dims[axis];
    const Parity parity = axis == oddAxis ? Parity::Odd : Parity::Even;
    // Lines along `axis` are indexed by the other two coordinates (a fastest, then b).
    const int ax = axis == 0 ? 1 : 0, bx = axis == 2 ? 1 : 2;
    const std::ptrdiff_t na = dims[ax], nb = dims[bx];
    auto filterLines = [&](std::size_t b0, std::size_t b1) {
      // Strided lines are gathered so the recursion runs on contiguous memory.
      std::vector<double> line(axis == 0 ? 0 : std::size_t(len));
      for (std::ptrdiff_t b = std::ptrdiff_t(b0); b < std::ptrdiff_t(b1); ++b)
        for (std::ptrdiff_t a = 0; a < na; ++a) {
          double* p = data + a * stride[ax] + b * stride[bx];
          if (axis == 0) {
            prefilterLine(p, std::size_t(len), 1, mirror, parity);
            continue;
          }
          for (std::ptrdiff_t k = 0; k < len; ++k)
            line[k] = p[k * stride[axis]];
          prefilterLine(line.data(), std::size_t(len), 1, mirror, parity);
          for (std::ptrdiff_t k = 0; k < len; ++k)
            p[k * stride[axis]] = line[k];
        }
    };
    parallelFor({0, std::size_t(nb)}, ex, filterLines);
  }
}

void evaluateLine(const double* c, long n, Mirror mirror, double u, double& value,
                  double& derivative, Parity parity) {
  const double fl = std::floor(u);
  const long i = long(fl);
  double w[4], d[4];
  bsplineWeights(u - fl, w);
  bsplineDerivativeWeights(u - fl, d);
  value = derivative = 0.0;
  for (int a = 0; a < 4; ++a) {
    const double ck =
        mirrorSign(i - 1 + a, n, mirror, parity) * c[mirrorIndex(i - 1 + a, n, mirror)];
    value += w[a] * ck;
    derivative += d[a] * ck;
  }
}

} // namespace schlieren
