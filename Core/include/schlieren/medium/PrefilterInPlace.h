#pragma once
// The cubic B-spline prefilter (BSpline.h) in place on a padded coefficient
// volume of float or double: no whole-volume double copy. Lines are filtered
// kLines at a time in a small double buffer, interleaved so that the
// recursions run across lines in SIMD lanes; the x lines of a block of rows
// are transposed into the buffer in one cache-resident pass.
#include "schlieren/medium/BSpline.h"
#include "schlieren/support/Parallel.h"

#include <array>
#include <cstddef>

namespace schlieren {

// Lines filtered together: 8 doubles fill an AVX-512 register, two AVX2 ones.
inline constexpr std::size_t kPrefilterLines = 8;

// In place along one axis, on `lines` interleaved lines of n values each:
// c[k * lines + b] is sample k of line b (even data).
void prefilterLines(double* c, std::size_t n, std::size_t lines, Mirror mirror);

// data: the (dims + 2 pad)^3 volume, x fastest, whose interior holds samples;
// on return the interior holds the coefficients (values below 1e-30 flushed
// to zero: as floats they would be denormal and slow) and the pad their
// mirror image. Runs on as many threads as ex allows; the result does not
// depend on the thread count.
template <class Scalar>
void prefilterPadded(Scalar* data, const std::array<int, 3>& dims, int pad, Mirror mirror,
                     const ExecutionSettings& ex = {});

} // namespace schlieren
