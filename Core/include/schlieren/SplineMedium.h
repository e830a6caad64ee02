#pragma once
// A refractive-index field sampled on a uniform grid and reconstructed with
// cardinal cubic B-splines: n and grad n anywhere inside the grid's bounds.
#include "schlieren/BSpline.h"
#include "schlieren/Grid.h"
#include "schlieren/Medium.h"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <vector>

namespace schlieren {

enum class GradientMethod {
  SplineDerivative, // analytic derivative of the spline of n: 1 channel stored
  GridGradient,     // 4th-order central differences on the grid, splined like n: 4 channels
};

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
  // (message names the index and value). The input is not modified.
  SplineMedium(const UniformGrid& grid, const double* samples, std::size_t sampleCount,
               double ambientIndex, GradientMethod method = GradientMethod::SplineDerivative,
               bool serial = false);

  MediumSample sample(const Vec3& worldPoint) const {
    // Index coordinates by multiplication: no division in the hot path.
    const Vec3 u{(worldPoint.x - uOrigin_.x) * invh_.x, (worldPoint.y - uOrigin_.y) * invh_.y,
                 (worldPoint.z - uOrigin_.z) * invh_.z};
    if (!(u.x >= lo_ && u.x <= hi_[0] && u.y >= lo_ && u.y <= hi_[1] && u.z >= lo_ &&
          u.z <= hi_[2]))
      return {ambient_, {}};
    return method_ == GradientMethod::GridGradient ? sampleGridGradient(u) : sampleSpline(u);
  }
  Box bounds() const { return grid_.bounds(); }
  double ambientIndex() const { return ambient_; }
  const UniformGrid& grid() const { return grid_; }
  GradientMethod gradientMethod() const { return method_; }
  std::size_t storageBytes() const { return coeff_.size() * sizeof(Scalar); }

private:
  static constexpr int kPad = 2;

  // Locates the 4x4x4 tap block and the fractional weights for index point u.
  const Scalar* taps(const Vec3& u, int channels, Scalar t[3]) const {
    // u lies in [-1/2, N - 1/2], so the taps floor(u)-1 .. floor(u)+2 stay within
    // the 2-wide padding on both sides.
    const long ix = long(std::floor(u.x)), iy = long(std::floor(u.y)), iz = long(std::floor(u.z));
    t[0] = Scalar(u.x - double(ix));
    t[1] = Scalar(u.y - double(iy));
    t[2] = Scalar(u.z - double(iz));
    const std::size_t i = std::size_t(ix - 1 + kPad), j = std::size_t(iy - 1 + kPad),
                      k = std::size_t(iz - 1 + kPad);
    return coeff_.data() + ((k * py_ + j) * px_ + i) * std::size_t(channels);
  }

  // Four lanes of Scalar: one x-row of taps (SplineDerivative) or one tap's four
  // channels (GridGradient). GCC/Clang vector extensions lower this to SSE/AVX
  // where present and to scalar code elsewhere.
  typedef Scalar Lanes __attribute__((vector_size(4 * sizeof(Scalar))));
  static Lanes load(const Scalar* p) {
    Lanes v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  }

  MediumSample sampleSpline(const Vec3& u) const {
    Scalar t[3], wx[4], wy[4], wz[4], dx[4], dy[4], dz[4];
    const Scalar* base = taps(u, 1, t);
    bsplineWeights(t[0], wx), bsplineWeights(t[1], wy), bsplineWeights(t[2], wz);
    bsplineDerivativeWeights(t[0], dx), bsplineDerivativeWeights(t[1], dy),
        bsplineDerivativeWeights(t[2], dz);
    // x-rows weighted by (wy wz), (dy wz) and (wy dz): value, d/dy and d/dz partials.
    Lanes a = {}, b = {}, c = {};
    for (int kz = 0; kz < 4; ++kz)
      for (int ky = 0; ky < 4; ++ky) {
        const Lanes row = load(base + (std::size_t(kz) * py_ + std::size_t(ky)) * px_);
        a += (wy[ky] * wz[kz]) * row;
        b += (dy[ky] * wz[kz]) * row;
        c += (wy[ky] * dz[kz]) * row;
      }
    Scalar n = 0, gx = 0, gy = 0, gz = 0;
    for (int kx = 0; kx < 4; ++kx) {
      n += wx[kx] * a[kx];
      gx += dx[kx] * a[kx];
      gy += wx[kx] * b[kx];
      gz += wx[kx] * c[kx];
    }
    return {ambient_ + double(n),
            {double(gx) * invh_.x, double(gy) * invh_.y, double(gz) * invh_.z}};
  }

  MediumSample sampleGridGradient(const Vec3& u) const {
    Scalar t[3], wx[4], wy[4], wz[4];
    const Scalar* base = taps(u, 4, t);
    bsplineWeights(t[0], wx), bsplineWeights(t[1], wy), bsplineWeights(t[2], wz);
    Lanes acc[4] = {}; // per x-tap, the 4 channels
    for (int kz = 0; kz < 4; ++kz)
      for (int ky = 0; ky < 4; ++ky) {
        const Scalar* row = base + (std::size_t(kz) * py_ + std::size_t(ky)) * px_ * 4;
        const Scalar s = wy[ky] * wz[kz];
        for (int kx = 0; kx < 4; ++kx) acc[kx] += s * load(row + 4 * kx);
      }
    const Lanes out = wx[0] * acc[0] + wx[1] * acc[1] + wx[2] * acc[2] + wx[3] * acc[3];
    return {ambient_ + double(out[0]), {double(out[1]), double(out[2]), double(out[3])}};
  }

  UniformGrid grid_;
  double ambient_;
  GradientMethod method_;
  Vec3 invh_;
  Vec3 uOrigin_; // world point at index coordinate 0
  double lo_;            // lowest valid index coordinate (0 or -1/2)
  double hi_[3];         // highest valid index coordinate per axis
  std::size_t px_, py_;  // padded dimensions
  std::vector<Scalar> coeff_;
};

extern template class SplineMedium<float>;
extern template class SplineMedium<double>;

} // namespace schlieren
