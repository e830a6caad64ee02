#pragma once
// The classical alternative to the cubic B-spline: n and grad n stored at the
// grid points (grad n by second-order central differences, one-sided on the
// faces) and each interpolated trilinearly. The gradient is then continuous
// but has kinks on every cell face, which a shadowgraph (the derivative of the
// deflection) shows as the grid's imprint. Satisfies the medium concept of
// schlieren/Medium.h.
#include "schlieren/medium/Grid.h"
#include "schlieren/medium/Medium.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace bench {

class TrilinearMedium {
public:
  // samples: grid.sampleCount() values of n, x fastest, point-centred.
  TrilinearMedium(const schlieren::UniformGrid& grid, const double* samples, double ambientIndex)
      : grid_(grid), ambient_(ambientIndex), data_(4 * grid.sampleCount()) {
    grid_.validate();
    if (grid_.centering != schlieren::Centering::Point)
      throw schlieren::InvalidInput("TrilinearMedium: point-centred grids only");
    const auto& d = grid_.dims;
    const double h[3] = {grid_.spacing.x, grid_.spacing.y, grid_.spacing.z};
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) {
          const std::size_t p = grid_.linearIndex(i, j, k);
          float* out = &data_[4 * p];
          out[0] = float(samples[p] - ambient_);
          const int idx[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) {
            int lo[3] = {i, j, k}, hi[3] = {i, j, k};
            lo[a] = idx[a] > 0 ? idx[a] - 1 : idx[a];
            hi[a] = idx[a] + 1 < d[a] ? idx[a] + 1 : idx[a];
            const double dn = samples[grid_.linearIndex(hi[0], hi[1], hi[2])] -
                              samples[grid_.linearIndex(lo[0], lo[1], lo[2])];
            out[1 + a] = float(dn / ((hi[a] - lo[a]) * h[a]));
          }
        }
    invh_ = {1.0 / h[0], 1.0 / h[1], 1.0 / h[2]};
  }

  schlieren::MediumSample sample(const schlieren::Vec3& p) const {
    const double u[3] = {(p.x - grid_.origin.x) * invh_.x, (p.y - grid_.origin.y) * invh_.y,
                         (p.z - grid_.origin.z) * invh_.z};
    const auto& d = grid_.dims;
    int c[3];
    double t[3];
    for (int a = 0; a < 3; ++a) {
      if (!(u[a] >= 0.0 && u[a] <= d[a] - 1)) return {ambient_, {}};
      // The last cell also serves its upper face.
      c[a] = std::min(int(u[a]), d[a] - 2);
      t[a] = u[a] - c[a];
    }
    const std::size_t sx = 4, sy = 4 * std::size_t(d[0]), sz = sy * std::size_t(d[1]);
    const float* base = &data_[4 * grid_.linearIndex(c[0], c[1], c[2])];
    double acc[4] = {0, 0, 0, 0};
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const double w = (dx ? t[0] : 1 - t[0]) * (dy ? t[1] : 1 - t[1]) * (dz ? t[2] : 1 - t[2]);
          const float* q =
              base + std::size_t(dx) * sx + std::size_t(dy) * sy + std::size_t(dz) * sz;
          for (int ch = 0; ch < 4; ++ch)
            acc[ch] += w * double(q[ch]);
        }
    return {ambient_ + acc[0], {acc[1], acc[2], acc[3]}};
  }
  schlieren::Box bounds() const { return grid_.bounds(); }
  double ambientIndex() const { return ambient_; }
  std::size_t storageBytes() const { return data_.size() * sizeof(float); }

private:
  schlieren::UniformGrid grid_;
  double ambient_;
  schlieren::Vec3 invh_;
  std::vector<float> data_; // (n - ambient, dn/dx, dn/dy, dn/dz) per point
};

} // namespace bench
