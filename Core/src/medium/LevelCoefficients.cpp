// Each level's spline coefficients in a form of limited reach: the direct
// (FIR) prefilter over half-sample mirrored samples (PrefilterInPlace.h, in
// double to kPrefilterReachDouble samples), then each end's row as a
// correction along the line's decaying homogeneous solutions, z^d from the
// end, dropped past the same reach. A coefficient then depends on the
// samples within kLevelCoefficientReach of it (and on a line end within that
// reach), added in one fixed order: a piece of a level with that many ghost
// cells gives the whole's coefficients bit for bit.
#include "schlieren/medium/LevelMedium.h"

#include "schlieren/medium/BSpline.h"
#include "schlieren/medium/PrefilterInPlace.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace schlieren {

namespace {

constexpr long K = kLevelCoefficientReach;

// z^e for e <= K; 0 past it (below the double coefficients' round-off).
double zpow(long e) {
  static const std::array<double, K + 1> table = [] {
    std::array<double, K + 1> t{};
    double v = 1.0;
    for (long i = 0; i <= K; ++i, v *= kBSplinePole)
      t[std::size_t(i)] = v;
    return t;
  }();
  return e >= 0 && e <= K ? table[std::size_t(e)] : 0.0;
}

// One line's ends, in place on its coefficients k[-2 .. n + 1] (stride s),
// whose interior holds the mirrored direct form p on entry; f0..f2 and
// g0..g2 its first and last three samples. A Dirichlet end fixes k[d]: 1 in
// at an exact-cubic end (a cubic's p - p''/6 from its samples alone), 0 at a
// linear one (f[0]); a mirrored end is the direct form's own. Between them
//   k = p + A L + B R,  L = z^(i - dlo) (+ its mirror image about a mirrored
// far end), R likewise from the high end, A and B such that the Dirichlet
// values hold.
void closeLine(double* c, long s, long n, LineEnd lo, LineEnd hi, const double f[3],
               const double g[3]) {
  const auto k = [&](long i) -> double& { return c[(i + 2) * s]; };
  const bool dLo = lo != LineEnd::MirrorHalfSample, dHi = hi != LineEnd::MirrorHalfSample;
  const long lo0 = lo == LineEnd::ExactCubic ? 1 : 0,
             hi0 = hi == LineEnd::ExactCubic ? n - 2 : n - 1;
  const double a = lo == LineEnd::ExactCubic ? (8 * f[1] - f[0] - f[2]) / 6 : f[0];
  const double b = hi == LineEnd::ExactCubic ? (8 * g[1] - g[0] - g[2]) / 6 : g[2];
  const auto L = [&](long i) {
    return dLo ? zpow(i - lo0) + (dHi ? 0.0 : zpow(2 * n - 1 - i - lo0)) : 0.0;
  };
  const auto R = [&](long i) {
    return dHi ? zpow(hi0 - i) + (dLo ? 0.0 : zpow(hi0 + 1 + i)) : 0.0;
  };
  double A = 0, B = 0;
  if (dLo && dHi) {
    const double r = zpow(hi0 - lo0), ea = a - k(lo0), eb = b - k(hi0), det = 1 - r * r;
    A = (ea - r * eb) / det;
    B = (eb - r * ea) / det;
  } else if (dLo) {
    A = (a - k(lo0)) / L(lo0);
  } else if (dHi) {
    B = (b - k(hi0)) / R(hi0);
  }
  // Only within the reach of an end: farther, the sum is p + 0 + 0, as a
  // piece whose line is cut there computes it.
  const long first = dLo ? lo0 + 1 : 0, last = dHi ? hi0 - 1 : n - 1;
  for (long i = first; i <= last; ++i)
    if (i - lo0 <= K || hi0 - i <= K) k(i) = k(i) + A * L(i) + B * R(i);
  if (dLo) k(lo0) = a;
  if (dHi) k(hi0) = b;
  // The rows at 1 and n - 2 first: at n = 4 each end's pads need the other's.
  if (lo == LineEnd::ExactCubic) k(0) = 6 * f[1] - 4 * k(1) - k(2);
  if (hi == LineEnd::ExactCubic) k(n - 1) = 6 * g[1] - 4 * k(n - 2) - k(n - 3);
  switch (lo) {
  case LineEnd::MirrorHalfSample:
    k(-1) = k(0);
    k(-2) = k(1);
    break;
  case LineEnd::Linear:
    k(-1) = 2 * k(0) - k(1);
    k(-2) = 2 * k(-1) - k(0);
    break;
  case LineEnd::ExactCubic:
    k(-1) = 4 * k(0) - 6 * k(1) + 4 * k(2) - k(3);
    k(-2) = 4 * k(-1) - 6 * k(0) + 4 * k(1) - k(2);
    break;
  }
  switch (hi) {
  case LineEnd::MirrorHalfSample:
    k(n) = k(n - 1);
    k(n + 1) = k(n - 2);
    break;
  case LineEnd::Linear:
    k(n) = 2 * k(n - 1) - k(n - 2);
    k(n + 1) = 2 * k(n) - k(n - 1);
    break;
  case LineEnd::ExactCubic:
    k(n) = 4 * k(n - 1) - 6 * k(n - 2) + 4 * k(n - 3) - k(n - 4);
    k(n + 1) = 4 * k(n) - 6 * k(n - 1) + 4 * k(n - 2) - k(n - 3);
    break;
  }
}

} // namespace

void exactCubicLines(double* c, long n, long lines, LineEnd lo, LineEnd hi) {
  std::vector<double> ends(std::size_t(6 * lines));
  for (long b = 0; b < lines; ++b)
    for (long i = 0; i < 3; ++i) {
      ends[std::size_t(6 * b + i)] = c[(i + 2) * lines + b];
      ends[std::size_t(6 * b + 3 + i)] = c[(n - 3 + i + 2) * lines + b];
    }
  prefilterLines(c + 2 * lines, std::size_t(n), std::size_t(lines), Mirror::HalfSample, int(K));
  for (long b = 0; b < lines; ++b)
    closeLine(c + b, lines, n, lo, hi, &ends[std::size_t(6 * b)], &ends[std::size_t(6 * b + 3)]);
}

void exactCubicCoefficients(const double* f, long n, double* c, LineEnd lo, LineEnd hi) {
  std::copy(f, f + n, c + 2);
  exactCubicLines(c, n, 1, lo, hi);
}

std::vector<double> exactCubicVolume(const std::vector<double>& f, const std::array<long, 3>& n,
                                     const std::array<LineEnd, 3>& lo,
                                     const std::array<LineEnd, 3>& hi) {
  // Axis by axis, kPrefilterLines lines at a time, interleaved (each line's
  // sums are its own: the grouping changes nothing).
  constexpr long kGroup = long(kPrefilterLines);
  std::vector<double> cur = f;
  std::array<long, 3> d = n;
  std::vector<double> buf;
  for (int axis = 0; axis < 3; ++axis) {
    std::array<long, 3> e = d;
    e[std::size_t(axis)] += 4;
    std::vector<double> next(std::size_t(e[0] * e[1] * e[2]));
    const long len = d[std::size_t(axis)];
    const long sIn = axis == 0 ? 1 : axis == 1 ? d[0] : d[0] * d[1];
    const long sOut = axis == 0 ? 1 : axis == 1 ? e[0] : e[0] * e[1];
    // The other two axes, in either layout.
    const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2;
    const long across = d[std::size_t(a1)] * d[std::size_t(a2)];
    buf.resize(std::size_t((len + 4) * kGroup));
    const auto base = [&](long line, const std::array<long, 3>& dims) {
      std::array<long, 3> at{0, 0, 0};
      at[std::size_t(a1)] = line % d[std::size_t(a1)];
      at[std::size_t(a2)] = line / d[std::size_t(a1)];
      return (at[2] * dims[1] + at[1]) * dims[0] + at[0];
    };
    for (long l0 = 0; l0 < across; l0 += kGroup) {
      const long m = std::min(kGroup, across - l0);
      for (long b = 0; b < m; ++b) {
        const long in0 = base(l0 + b, d);
        for (long i = 0; i < len; ++i)
          buf[std::size_t((i + 2) * m + b)] = cur[std::size_t(in0 + i * sIn)];
      }
      exactCubicLines(buf.data(), len, m, lo[std::size_t(axis)], hi[std::size_t(axis)]);
      for (long b = 0; b < m; ++b) {
        const long out0 = base(l0 + b, e);
        for (long i = 0; i < len + 4; ++i)
          next[std::size_t(out0 + i * sOut)] = buf[std::size_t(i * m + b)];
      }
    }
    cur.swap(next);
    d = e;
  }
  return cur;
}

} // namespace schlieren
