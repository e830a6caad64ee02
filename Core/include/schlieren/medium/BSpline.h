#pragma once
// Cardinal cubic B-spline interpolation (Unser, Aldroubi & Eden, IEEE TSP 41,
// 1993; Thevenaz, Blu & Unser, IEEE TMI 19, 2000): a recursive IIR prefilter
// turns samples into coefficients once, then each lookup is a 4-tap FIR per axis.
#include "schlieren/medium/Grid.h"
#include "schlieren/medium/Lattice.h"
#include "schlieren/support/Parallel.h"

#include <array>
#include <cmath>
#include <cstddef>

namespace schlieren {

// The single pole of the cubic B-spline prefilter, sqrt(3) - 2.
inline constexpr double kBSplinePole = -0.26794919243112270;

// Mirror boundaries: whole-sample (f[-k] = f[k], point data) or half-sample
// (f[-1] = f[0], cell data: the symmetry DCT-II assumes).
enum class Mirror { WholeSample, HalfSample };
inline constexpr Mirror mirrorFor(Centering c) {
  return c == Centering::Cell ? Mirror::HalfSample : Mirror::WholeSample;
}

// Even data mirror as f[-k] = f[k]; odd data (a derivative along the line's own
// axis of even data) mirror with a sign change, f[-k] = -f[k].
enum class Parity { Even, Odd };

// In place: samples -> coefficients along one strided line of n >= 2 values.
void prefilterLine(double* data, std::size_t n, std::ptrdiff_t stride, Mirror mirror,
                   Parity parity = Parity::Even);

// In place, separably along x, y and z of an x-fastest volume; lines run in
// parallel as ex allows. Results do not depend on the thread count.
// oddAxis (0..2) marks the axis along which the data are odd, -1 for none.
void prefilterVolume(double* data, const std::array<int, 3>& dims, Mirror mirror,
                     const ExecutionSettings& ex = {}, int oddAxis = -1);

// Index of sample k after mirror extension into [0, n).
inline long mirrorIndex(long k, long n, Mirror mirror) {
  if (mirror == Mirror::WholeSample) {
    const long period = 2 * n - 2;
    k %= period;
    if (k < 0) k += period;
    return k < n ? k : period - k;
  }
  const long period = 2 * n;
  k %= period;
  if (k < 0) k += period;
  return k < n ? k : period - 1 - k;
}

// Weights of the 4 taps at floor(u)-1 .. floor(u)+2 for the fraction t = u - floor(u).
template <class T> inline void bsplineWeights(T t, T w[4]) {
  const T s = T(1) - t;
  w[0] = s * s * s * T(1.0 / 6.0);
  w[1] = T(2.0 / 3.0) - t * t + T(0.5) * t * t * t;
  w[2] = T(2.0 / 3.0) - s * s + T(0.5) * s * s * s;
  w[3] = t * t * t * T(1.0 / 6.0);
}
// Their derivatives with respect to u.
template <class T> inline void bsplineDerivativeWeights(T t, T d[4]) {
  const T s = T(1) - t;
  d[0] = T(-0.5) * s * s;
  d[1] = t * (T(1.5) * t - T(2));
  d[2] = s * (T(2) - T(1.5) * s);
  d[3] = T(0.5) * t * t;
}

// Sign of the mirror image of index k (odd data flip sign at each reflection).
inline double mirrorSign(long k, long n, Mirror mirror, Parity parity) {
  if (parity == Parity::Even) return 1.0;
  const long period = mirror == Mirror::WholeSample ? 2 * n - 2 : 2 * n;
  long q = k % period;
  if (q < 0) q += period;
  return q < n ? 1.0 : -1.0;
}

// Reference evaluation of a 1D spline with mirror-extended coefficients: value and
// derivative (index units) at index coordinate u. Slow; the media use their own.
void evaluateLine(const double* coefficients, long n, Mirror mirror, double u, double& value,
                  double& derivative, Parity parity = Parity::Even);

} // namespace schlieren
