#pragma once
// The cubic B-spline prefilter (BSpline.h) in place on a padded coefficient
// volume of float or double, in its direct form: along each axis
//   c_i = sum over |k| <= K of h_k f_{i+k},  h_k = sqrt(3) z^|k|,
// the exact inverse of the [1 4 1] / 6 kernel (z = kBSplinePole) truncated at
// K = prefilterReach<Scalar>(), where the tail is below the coefficients'
// round-off, over the
// samples mirrored at the volume's faces. A coefficient depends on the 2K + 1
// samples around it only, added in one fixed order: a piece of the volume
// with K ghost layers or more gives the whole volume's coefficients bit for
// bit (the recursive form's rounding depends on where its lines start).
// No whole-volume double copy: lines are filtered kPrefilterLines at a time
// in a small double buffer, interleaved so that the sums run across lines in
// SIMD lanes.
#include "schlieren/medium/BSpline.h"
#include "schlieren/support/Parallel.h"

#include <array>
#include <cstddef>

namespace schlieren {

// Lines filtered together: 8 doubles fill an AVX-512 register, two AVX2 ones.
inline constexpr std::size_t kPrefilterLines = 8;

// K for float coefficients: |z|^14 = 1e-8, so the dropped tail,
// 2 sqrt(3) |z|^14 / (1 - |z|), is 2.7e-8 of the signal (4.7e-8 at the
// Nyquist frequency), below half a float ulp (6e-8). A piece's coefficients
// are the whole's from K samples inside its edge: with 16 ghost layers, 3
// samples past its owned ones. Double coefficients reach 28 samples (a tail
// of 1e-16).
inline constexpr int kPrefilterReach = 13, kPrefilterReachDouble = 28;
template <class Scalar> constexpr int prefilterReach() {
  return sizeof(Scalar) < sizeof(double) ? kPrefilterReach : kPrefilterReachDouble;
}

// The taps h_0 .. h_kPrefilterReachDouble.
const std::array<double, kPrefilterReachDouble + 1>& prefilterTaps();

// In place along one axis, on `lines` interleaved lines of n values each:
// c[k * lines + b] is sample k of line b (even data), with taps to `reach`.
void prefilterLines(double* c, std::size_t n, std::size_t lines, Mirror mirror, int reach);

// data: the (dims + 2 pad)^3 volume, x fastest, whose interior holds samples;
// on return the interior holds the coefficients (values below 1e-30 flushed
// to zero: as floats they would be denormal and slow) and the pad their
// mirror image. Runs on as many threads as ex allows; the result does not
// depend on the thread count.
template <class Scalar>
void prefilterPadded(Scalar* data, const std::array<int, 3>& dims, int pad, Mirror mirror,
                     const ExecutionSettings& ex = {});

// The same in doubles to kPrefilterReachDouble on an unpadded x-fastest
// volume: n mirrored (`mirror`), or, with pointReflect, coordinates extended
// by point reflection at the faces (X(-k) = 2 X(0) - X(k), which keeps affine
// maps exact). A piece whose ghosts reach that far past its owned samples
// gets the whole volume's coefficients there bit for bit.
void prefilterDirect(double* data, const std::array<int, 3>& dims, Mirror mirror, bool pointReflect,
                     const ExecutionSettings& ex = {});

} // namespace schlieren
