#include "schlieren/medium/SplineMedium.h"

#include "schlieren/medium/Spectral.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Memory.h"

#include <algorithm>
#include <new>
#include <sstream>

namespace schlieren {

namespace {

template <class F> void forEachSlice(int count, const ExecutionSettings& ex, F&& f) {
  parallelFor({0, std::size_t(count)}, ex, [&](std::size_t k0, std::size_t k1) {
    for (std::size_t k = k0; k < k1; ++k)
      f(int(k));
  });
}

// 4th-order central difference along `axis` of the mirror-extended samples, per
// world unit. The mirror makes it consistent with the spline's boundary model.
void centralDifference(const UniformGrid& g, const std::vector<double>& f, int axis,
                       std::vector<double>& out, const ExecutionSettings& ex) {
  const Mirror m = mirrorFor(g.centering);
  const long n = g.dims[axis];
  const double inv12h = 1.0 / (12.0 * g.spacing[axis]);
  forEachSlice(g.dims[2], ex, [&](int k) {
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const int ijk[3] = {i, j, k};
        auto at = [&](long off) {
          int q[3] = {i, j, k};
          q[axis] = int(mirrorIndex(ijk[axis] + off, n, m));
          return f[g.linearIndex(q[0], q[1], q[2])];
        };
        out[g.linearIndex(i, j, k)] = (at(-2) - 8.0 * at(-1) + 8.0 * at(1) - at(2)) * inv12h;
      }
  });
}

// n - ambient at every sample, after checking the sizes, the ambient index,
// the memory the build needs (bytesPerSample) and each sample.
std::vector<double> perturbations(const UniformGrid& g, const double* samples,
                                  std::size_t sampleCount, double ambientIndex,
                                  double bytesPerSample) {
  const std::size_t count = g.sampleCount();
  if (samples == nullptr || sampleCount != count) {
    std::ostringstream s;
    s << "refractive-index array has " << (samples ? sampleCount : 0) << " values but the "
      << g.dims[0] << " x " << g.dims[1] << " x " << g.dims[2] << " grid needs " << count;
    throw InvalidInput(s.str());
  }
  if (!std::isfinite(ambientIndex) || !(ambientIndex > 0.0)) {
    std::ostringstream s;
    s << "ambient refractive index must be finite and positive, got " << ambientIndex;
    throw InvalidInput(s.str());
  }
  {
    std::ostringstream s;
    s << "a spline medium of " << g.dims[0] << " x " << g.dims[1] << " x " << g.dims[2]
      << " samples";
    checkMemory(double(count) * bytesPerSample, s.str());
  }
  std::vector<double> buf(count);
  for (std::size_t q = 0; q < count; ++q) {
    const double v = samples[q];
    if (!std::isfinite(v) || !(v > 0.0)) {
      const auto c = Lattice(g.dims).ijk(q);
      std::ostringstream s;
      s << "refractive index at sample " << q << " (i, j, k = " << c[0] << ", " << c[1] << ", "
        << c[2] << ") is " << v << "; it must be finite and positive";
      throw InvalidInput(s.str());
    }
    buf[q] = v - ambientIndex;
  }
  return buf;
}

} // namespace

template <class Scalar>
void SplineMedium<Scalar>::storeChannel(const std::vector<double>& c, int channel,
                                        const ExecutionSettings& ex) {
  const int channels = 4;
  const Mirror mirror = mirrorFor(grid_.centering);
  // Coefficients of mirror-symmetric data are mirror-symmetric: the padding is
  // the mirror image of the interior coefficients.
  // A derivative channel is odd along its own axis, and so is its padding.
  const int oddAxis = channel - 1;
  auto sign = [&](long q, int axis) {
    return mirrorSign(q, grid_.dims[axis], mirror, axis == oddAxis ? Parity::Odd : Parity::Even);
  };
  forEachSlice(int(padded_.dims[2]), ex, [&](int kp) {
    const long k = mirrorIndex(kp - kPad, grid_.dims[2], mirror);
    const double sk = sign(kp - kPad, 2);
    for (std::size_t jp = 0; jp < padded_.dims[1]; ++jp) {
      const long j = mirrorIndex(long(jp) - kPad, grid_.dims[1], mirror);
      const double sjk = sk * sign(long(jp) - kPad, 1);
      for (std::size_t ip = 0; ip < padded_.dims[0]; ++ip) {
        const long i = mirrorIndex(long(ip) - kPad, grid_.dims[0], mirror);
        const double v =
            sjk * sign(long(ip) - kPad, 0) * c[grid_.linearIndex(int(i), int(j), int(k))];
        // The prefilter's exponential tails reach far into uniform regions;
        // below 1e-30 they would become denormal floats, which the CPU handles
        // a hundred times slower, for no visible effect on n.
        coeff_[padded_.index(ip, jp, std::size_t(kp)) * std::size_t(channels) +
               std::size_t(channel)] = std::fabs(v) < 1e-30 ? Scalar(0) : Scalar(v);
      }
    }
  });
}

template <class Scalar>
SplineMedium<Scalar>::SplineMedium(const UniformGrid& grid, const double* samples,
                                   std::size_t sampleCount, double ambientIndex,
                                   GradientMethod method, const ExecutionSettings& ex) try
    : grid_(grid), ambient_(ambientIndex), method_(method) {
  grid_.validate();
  if (method == GradientMethod::SplineDerivative) {
    if (samples == nullptr || sampleCount != grid_.sampleCount()) {
      std::ostringstream s;
      s << "refractive-index array has " << (samples ? sampleCount : 0) << " values but the "
        << grid_.dims[0] << " x " << grid_.dims[1] << " x " << grid_.dims[2] << " grid needs "
        << grid_.sampleCount();
      throw InvalidInput(s.str());
    }
    const std::size_t slab = std::size_t(grid_.dims[0]) * std::size_t(grid_.dims[1]);
    buildFromSlabs(
        [&](int k, double* out, bool) { std::copy_n(samples + std::size_t(k) * slab, slab, out); },
        false, ex);
    return;
  }
  const int channels = 4;
  // Building holds a double copy, the coefficients and (for the 4-channel
  // methods) three double derivative volumes at once.
  std::vector<double> buf = perturbations(grid_, samples, sampleCount, ambientIndex,
                                          8.0 + double(channels) * (sizeof(Scalar) + 8.0));
  const std::size_t count = buf.size();

  initGeometry();
  coeff_.assign(padded_.count() * std::size_t(channels), Scalar(0));

  const Mirror mirror = mirrorFor(grid_.centering);
  if (method != GradientMethod::SplineDerivative) {
    std::vector<double> d(count);
    for (int axis = 0; axis < 3; ++axis) {
      if (method == GradientMethod::Spectral)
        d = spectralDerivative(grid_, buf, axis, ex);
      else
        centralDifference(grid_, buf, axis, d, ex);
      prefilterVolume(d.data(), grid_.dims, mirror, ex, axis);
      storeChannel(d, axis + 1, ex);
    }
  }
  prefilterVolume(buf.data(), grid_.dims, mirror, ex);
  storeChannel(buf, 0, ex);
  buildQuietMap();
} catch (const std::bad_alloc&) {
  std::ostringstream s;
  s << "a spline medium of " << grid.dims[0] << " x " << grid.dims[1] << " x " << grid.dims[2]
    << " samples";
  throwOutOfMemory(s.str(), double(grid.sampleCount()) *
                                (8.0 + (method == GradientMethod::SplineDerivative ? 1 : 4) *
                                           (sizeof(Scalar) + 8.0)));
}

template <class Scalar> void SplineMedium<Scalar>::initGeometry() {
  invh_ = {1.0 / grid_.spacing.x, 1.0 / grid_.spacing.y, 1.0 / grid_.spacing.z};
  uOrigin_ = grid_.worldFromIndex({0, 0, 0});
  lo_ = grid_.centering == Centering::Cell ? -0.5 : 0.0;
  for (int a = 0; a < 3; ++a) {
    hi_[a] = grid_.dims[a] - 1 - lo_;
    uLo_[a] = lo_;
    uHi_[a] = hi_[a];
  }
  padded_ = Lattice(std::size_t(grid_.dims[0] + 2 * kPad), std::size_t(grid_.dims[1] + 2 * kPad),
                    std::size_t(grid_.dims[2] + 2 * kPad));
}

template <class Scalar>
void SplineMedium<Scalar>::placeInWhole(const UniformGrid& whole,
                                        const std::array<int, 3>& offset) {
  const long brick = long(brick_);
  for (int a = 0; a < 3; ++a) {
    if (offset[a] < 0 || offset[a] % brick != 0 || whole.spacing[a] != grid_.spacing[a] ||
        whole.centering != grid_.centering) {
      std::ostringstream s;
      s << "a piece of the volume must start at a multiple of " << brick
        << " samples of a grid of the same spacing and centering (offset " << offset[0] << ", "
        << offset[1] << ", " << offset[2] << ")";
      throw InvalidInput(s.str());
    }
    shift_[a] = offset[a];
    brickShift_[a] = offset[a] / brick;
    uLo_[a] = lo_ + double(offset[a]);
    uHi_[a] = hi_[a] + double(offset[a]);
  }
  uOrigin_ = whole.worldFromIndex({0, 0, 0});
}

template <class Scalar> void SplineMedium<Scalar>::buildQuietMap(int brickCells, double tolerance) {
  quiet_.clear();
  stepBound_.clear();
  if (brickCells < 1) throw InvalidInput("quiet-map brick size must be at least 1 cell");
  for (int a = 0; a < 3; ++a)
    if (shift_[a] % brickCells != 0)
      throw InvalidInput("quiet-map bricks must tile the whole volume this piece is placed in");
  brick_ = double(brickCells);
  for (int a = 0; a < 3; ++a)
    brickShift_[a] = shift_[a] / brickCells;
  long bricks[3];
  for (int a = 0; a < 3; ++a)
    bricks[a] = long(std::ceil((hi_[a] - lo_) / brick_));
  bricks_ = Lattice(bricks);
  buildStepBounds();
  if (!(tolerance > 0.0)) return;
  const int channels = method_ == GradientMethod::SplineDerivative ? 1 : 4;
  quiet_.assign(bricks_.count(), 0);
  // Gradient channels are in 1/m: compare them per index step, like n.
  const double scale[4] = {1.0, grid_.spacing.x, grid_.spacing.y, grid_.spacing.z};
  for (long bz = 0; bz < bricks[2]; ++bz)
    for (long by = 0; by < bricks[1]; ++by)
      for (long bx = 0; bx < bricks[0]; ++bx) {
        // Padded coefficient range any lookup with u in the brick touches.
        long lo[3], hi[3];
        const long bb[3] = {bx, by, bz};
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::max(0L, long(std::floor(lo_ + double(bb[a]) * brick_)) - 1 + kPad);
          hi[a] = std::min(long(padded_.dims[std::size_t(a)]) - 1,
                           long(std::floor(lo_ + double(bb[a] + 1) * brick_)) + 2 + kPad);
        }
        bool calm = true;
        for (long k = lo[2]; k <= hi[2] && calm; ++k)
          for (long j = lo[1]; j <= hi[1] && calm; ++j)
            for (long i = lo[0]; i <= hi[0] && calm; ++i)
              for (int ch = 0; ch < channels; ++ch) {
                const double c =
                    double(coeff_[padded_.index(std::size_t(i), std::size_t(j), std::size_t(k)) *
                                      std::size_t(channels) +
                                  std::size_t(ch)]) *
                    scale[ch];
                if (std::fabs(c) > tolerance) {
                  calm = false;
                  break;
                }
              }
        quiet_[bricks_.index(std::size_t(bx), std::size_t(by), std::size_t(bz))] = calm;
      }
  // Nothing to skip: drop the map, so the trace loop does not look it up per step.
  if (std::find(quiet_.begin(), quiet_.end(), 1) == quiet_.end()) quiet_.clear();
  if (stepBound_.empty()) return;
  largestScale_ = -64;
  for (std::size_t b = 0; b < bricks_.count(); ++b)
    if (quiet_.empty() || !quiet_[b])
      for (int a = 0; a < 3; ++a)
        largestScale_ = std::max(largestScale_, double(stepBound_[3 * b + std::size_t(a)]));
}

template <class Scalar> void SplineMedium<Scalar>::buildStepBounds() {
  if (method_ != GradientMethod::SplineDerivative || bricks_.count() == 0) return;
  // A brick's lookups read padded coefficients [c0, c0 + brick + 3] along
  // each axis (c0 its first knot - 1 + kPad); a fifth difference is taken
  // from six coefficients, and any that overlaps that range counts (windows
  // from c0 - 5 on), as do up to g - 1 more beyond: the differences are first
  // reduced to blocks of g^3 (g = 4 where the brick edge allows it), and a
  // brick takes the blocks its windows fall in.
  const long brick = long(brick_), g = brick % 4 == 0 ? 4 : 1;
  const long origin = long(std::floor(lo_)) - 1 + kPad - 5; // first window of brick 0
  long blocks[3], dims[3];
  for (int a = 0; a < 3; ++a) {
    dims[a] = long(padded_.dims[std::size_t(a)]);
    blocks[a] = (long(bricks_.dims[std::size_t(a)]) * brick + 8) / g + 1;
  }
  const Lattice blockLattice(blocks);
  std::vector<float> blockMax(3 * blockLattice.count(), 0.0f);
  const long stride[3] = {1, dims[0], dims[0] * dims[1]};
  const double inv = 1.0 / ambient_;
  for (long k = 0; k < dims[2]; ++k)
    for (long j = 0; j < dims[1]; ++j)
      for (long i = 0; i < dims[0]; ++i) {
        const long q[3] = {i, j, k};
        long bq[3];
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          const long off = q[a] - origin;
          bq[a] = off / g;
          inside = inside && off >= 0 && bq[a] < blocks[a];
        }
        if (!inside) continue;
        const Scalar* c = coeff_.data() + (k * dims[1] + j) * dims[0] + i;
        float* m = blockMax.data() + 3 * blockLattice.index(std::size_t(bq[0]), std::size_t(bq[1]),
                                                            std::size_t(bq[2]));
        for (int a = 0; a < 3; ++a) {
          if (q[a] + 5 >= dims[a]) continue;
          const long s = stride[a];
          const double d5 = double(c[5 * s]) - 5.0 * double(c[4 * s]) + 10.0 * double(c[3 * s]) -
                            10.0 * double(c[2 * s]) + 5.0 * double(c[s]) - double(c[0]);
          m[a] = std::max(m[a], float(std::fabs(d5) * inv));
        }
      }
  stepBound_.assign(3 * bricks_.count(), 0.0f);
  for (std::size_t bz = 0; bz < bricks_.dims[2]; ++bz)
    for (std::size_t by = 0; by < bricks_.dims[1]; ++by)
      for (std::size_t bx = 0; bx < bricks_.dims[0]; ++bx) {
        const std::size_t b[3] = {bx, by, bz};
        long lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
          lo[a] = long(b[a]) * brick / g;
          hi[a] = std::min(blocks[a] - 1, (long(b[a]) * brick + brick + 8) / g);
        }
        float q[3] = {0, 0, 0};
        for (long z = lo[2]; z <= hi[2]; ++z)
          for (long y = lo[1]; y <= hi[1]; ++y)
            for (long x = lo[0]; x <= hi[0]; ++x) {
              const float* m =
                  blockMax.data() +
                  3 * blockLattice.index(std::size_t(x), std::size_t(y), std::size_t(z));
              for (int a = 0; a < 3; ++a)
                q[a] = std::max(q[a], m[a]);
            }
        float* e = stepBound_.data() + 3 * bricks_.index(bx, by, bz);
        for (int a = 0; a < 3; ++a)
          e[a] = q[a] > 0 ? float(-std::log2(double(q[a])) / 3.0) : 64.0f;
      }
  largestScale_ = *std::max_element(stepBound_.begin(), stepBound_.end());
}

template <class Scalar> double SplineMedium<Scalar>::quietFraction() const {
  if (quiet_.empty()) return 0.0;
  std::size_t n = 0;
  for (std::uint8_t q : quiet_)
    n += q;
  return double(n) / double(quiet_.size());
}

template <class Scalar> double SplineMedium<Scalar>::deflectionBound(int axis) const {
  // A cubic B-spline is a convex combination of its 4 x 4 x 4 taps, and its
  // derivative along an axis one of the taps' differences along it (times
  // 1 / spacing): the coefficients bound n from below and, slab by slab
  // across `axis`, |grad n| from above. A path crosses each slab once.
  const int along = std::min(std::max(axis, 0), 2);
  const std::array<std::size_t, 3> lo{0, 0, 0},
      hi{std::size_t(grid_.dims[0] + 2 * kPad), std::size_t(grid_.dims[1] + 2 * kPad),
         std::size_t(grid_.dims[2] + 2 * kPad)};
  std::vector<double> planeMax[3];
  for (auto& m : planeMax)
    m.assign(hi[std::size_t(along)], 0.0);
  double lowest = 0.0;
  deflectionPlanes(along, lo, hi, planeMax, lowest);
  return deflectionFromPlanes(planeMax, lowest, ambient_, grid_.spacing[along]);
}

template <class Scalar>
void SplineMedium<Scalar>::deflectionPlanes(int along, const std::array<std::size_t, 3>& lo,
                                            const std::array<std::size_t, 3>& hi,
                                            std::vector<double> planeMax[3], double& lowest) const {
  const std::size_t channels = method_ == GradientMethod::SplineDerivative ? 1 : 4;
  const std::size_t dims[3] = {std::size_t(grid_.dims[0] + 2 * kPad),
                               std::size_t(grid_.dims[1] + 2 * kPad),
                               std::size_t(grid_.dims[2] + 2 * kPad)};
  const std::size_t stride[3] = {channels, dims[0] * channels, dims[0] * dims[1] * channels};
  // planeMax[a][p]: the largest |dn / dx_a| that coefficient plane p takes part in.
  for (std::size_t k = lo[2]; k < std::min(hi[2], dims[2]); ++k)
    for (std::size_t j = lo[1]; j < std::min(hi[1], dims[1]); ++j)
      for (std::size_t i = lo[0]; i < std::min(hi[0], dims[0]); ++i) {
        const std::size_t q = ((k * dims[1] + j) * dims[0] + i) * channels, index[3] = {i, j, k};
        const std::size_t p = index[along];
        lowest = std::min(lowest, double(coeff_[q]));
        for (int a = 0; a < 3; ++a) {
          double g = 0.0;
          if (channels == 4)
            g = std::fabs(double(coeff_[q + 1 + std::size_t(a)]));
          else if (index[a] > 0)
            g = std::fabs(double(coeff_[q]) - double(coeff_[q - stride[a]])) * invh_[a];
          planeMax[a][p] = std::max(planeMax[a][p], g);
        }
      }
}

template <class Scalar>
double SplineMedium<Scalar>::deflectionFromPlanes(const std::vector<double> planeMax[3],
                                                  double lowest, double ambient, double spacing) {
  const double nMin = ambient + lowest;
  if (!(nMin > 0)) return INFINITY;
  // The slab between planes t + 1 and t + 2 looks up planes t .. t + 3.
  double integral = 0.0;
  for (std::size_t t = 0; t + 3 < planeMax[0].size(); ++t) {
    double g2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      double m = 0.0;
      for (std::size_t p = t; p < t + 4; ++p)
        m = std::max(m, planeMax[a][p]);
      g2 += m * m;
    }
    integral += std::sqrt(g2) * spacing;
  }
  // 1e-5: the float arithmetic of a lookup may exceed the exact bound a little.
  return (1.0 + 1e-5) * integral / nMin;
}

template class SplineMedium<float>;
template class SplineMedium<double>;

} // namespace schlieren
