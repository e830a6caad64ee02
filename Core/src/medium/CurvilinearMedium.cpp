#include "schlieren/medium/CurvilinearMedium.h"

#include "schlieren/medium/BSpline.h"
#include "schlieren/medium/Lattice.h"
#include "schlieren/medium/PrefilterInPlace.h"
#include "schlieren/medium/QuietBricks.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Memory.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <sstream>
#include <type_traits>

namespace schlieren {

namespace {

constexpr int kMaxNewton = 30;
constexpr double kMaxStep = 4.0;      // logical units per Newton step: damps wild first steps
constexpr double kInsideSlack = 1e-9; // logical units: converged points this far out count in

std::string gridText(const std::array<int, 3>& d) {
  std::ostringstream s;
  s << d[0] << " x " << d[1] << " x " << d[2];
  return s.str();
}

double det3(const Vec3& a, const Vec3& b, const Vec3& c) {
  return dot(a, cross(b, c));
}

Vec3 pointOf(const double* points, std::size_t q) {
  return {points[3 * q], points[3 * q + 1], points[3 * q + 2]};
}

// Sizes, counts and the ambient index, before anything is allocated.
void checkInputs(const std::array<int, 3>& dims, const double* points, std::size_t pointValueCount,
                 const double* samples, std::size_t sampleCount, double ambientIndex) {
  for (int a = 0; a < 3; ++a)
    if (dims[a] < 4) {
      std::ostringstream s;
      s << "curvilinear grid needs at least 4 points along every axis for cubic splines; axis " << a
        << " has " << dims[a];
      throw InvalidInput(s.str());
    }
  const std::size_t count = Lattice(dims).count();
  // Seeds store logical indices as 32-bit values.
  if (count / std::size_t(dims[0]) / std::size_t(dims[1]) != std::size_t(dims[2]) ||
      count > std::size_t(std::numeric_limits<std::uint32_t>::max()))
    throw InvalidInput("curvilinear grid " + gridText(dims) + " has too many points");
  if (points == nullptr || pointValueCount != 3 * count) {
    std::ostringstream s;
    s << "point-coordinate array has " << (points ? pointValueCount : 0) << " values but the "
      << gridText(dims) << " grid needs 3 per point, " << 3 * count;
    throw InvalidInput(s.str());
  }
  if (samples == nullptr || sampleCount != count) {
    std::ostringstream s;
    s << "refractive-index array has " << (samples ? sampleCount : 0) << " values but the "
      << gridText(dims) << " grid needs " << count;
    throw InvalidInput(s.str());
  }
  if (!std::isfinite(ambientIndex) || !(ambientIndex > 0.0)) {
    std::ostringstream s;
    s << "ambient refractive index must be finite and positive, got " << ambientIndex;
    throw InvalidInput(s.str());
  }
}

// The first point (i, j, k), in lattice order, where det(i, j, k) is not
// positive (NaN included), searched one k-slab per task, so the answer does
// not depend on the thread count; false if there is none.
template <class Det>
bool firstNonPositive(const Lattice& g, const ExecutionSettings& ex, const Det& det,
                      std::array<std::size_t, 3>& at) {
  const std::size_t none = std::numeric_limits<std::size_t>::max(), slab = g.dims[0] * g.dims[1];
  std::vector<std::size_t> first(g.dims[2], none);
  parallelFor({0, g.dims[2]}, ex, [&](std::size_t k0, std::size_t k1) {
    for (std::size_t k = k0; k < k1; ++k)
      for (std::size_t q = 0; q < slab && first[k] == none; ++q)
        if (!(det(q % g.dims[0], q / g.dims[0], k) > 0.0)) first[k] = q;
  });
  for (std::size_t k = 0; k < g.dims[2]; ++k)
    if (first[k] != none) {
      at = {first[k] % g.dims[0], first[k] / g.dims[0], k};
      return true;
    }
  return false;
}

// Bricks (or bins) over a box of extent `ext` holding `count` points, about
// `perBrick` points each: cubes where the extents allow, 1 along a flat axis,
// at most `maxPerAxis` along any.
std::array<long, 3> bricksOver(const Vec3& ext, std::size_t count, double perBrick,
                               long maxPerAxis) {
  double vol = 1.0;
  int axes = 0;
  for (int a = 0; a < 3; ++a)
    if (ext[a] > 0) vol *= ext[a], ++axes;
  const double edge =
      std::pow(vol / std::max(1.0, double(count) / perBrick), 1.0 / std::max(axes, 1));
  std::array<long, 3> n;
  for (int a = 0; a < 3; ++a)
    n[std::size_t(a)] = ext[a] > 0 ? std::clamp(long(std::ceil(ext[a] / edge)), 1L, maxPerAxis) : 1;
  return n;
}

} // namespace

CurvilinearMedium::CurvilinearMedium(const std::array<int, 3>& dims, const double* points,
                                     std::size_t pointValueCount, const double* samples,
                                     std::size_t sampleCount, double ambientIndex,
                                     const ExecutionSettings& ex, double quietTolerance,
                                     const CurvilinearFrame& frame) try
    : dims_(dims), whole_(frame.isWhole() ? dims : frame.wholeDims), ambient_(ambientIndex) {
  checkInputs(dims, points, pointValueCount, samples, sampleCount, ambientIndex);
  for (int a = 0; a < 3; ++a) {
    off_[std::size_t(a)] = frame.isWhole() ? 0 : frame.offset[std::size_t(a)];
    if (off_[std::size_t(a)] < 0 ||
        off_[std::size_t(a)] + dims[std::size_t(a)] > whole_[std::size_t(a)])
      throw InvalidInput("curvilinear piece " + gridText(dims) +
                         " does not lie in its whole grid " + gridText(whole_));
  }
  grid_ = Lattice(dims);
  // Four double channels, unpadded while prefiltering and padded after, the
  // locator's bins (about 1 in 8 points, 108 bytes each) and the quiet map's
  // transient float boxes (28 bytes).
  checkMemory(double(grid_.count()) * (2 * kChannels * 8.0 + 14.0 + 28.0),
              "a curvilinear medium of " + gridText(dims) + " points");
  scanPoints(points, samples);
  placeFrame(frame);
  rejectClosedGrid(points);
  // Discrete cell check first: it sees coincident points, which the spline's
  // smooth Jacobian can hide.
  checkCells(points, ex);
  buildCoefficients(points, samples, ex);
  checkSplineMap(ex);
  buildLocator(points, ex);
  if (quietTolerance > 0.0) buildQuietMap(quietTolerance, ex);
} catch (const std::bad_alloc&) {
  throwOutOfMemory("a curvilinear medium of " + gridText(dims) + " points",
                   double(dims[0]) * double(dims[1]) * double(dims[2]) *
                       (2 * kChannels * 8.0 + 14.0 + 28.0));
}

void CurvilinearMedium::scanPoints(const double* points, const double* samples) {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  double maxAbs = 0.0;
  for (std::size_t q = 0; q < grid_.count(); ++q) {
    const Vec3 p = pointOf(points, q);
    if (p.hasNaN()) {
      const auto c = grid_.ijk(q);
      std::ostringstream s;
      s << "point coordinates at point " << q << " (i, j, k = " << c[0] << ", " << c[1] << ", "
        << c[2] << ") are (" << p.x << ", " << p.y << ", " << p.z << "); they must be finite";
      throw InvalidInput(s.str());
    }
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    maxAbs = std::max({maxAbs, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    const double v = samples[q];
    if (!std::isfinite(v) || !(v > 0.0)) {
      const auto c = grid_.ijk(q);
      std::ostringstream s;
      s << "refractive index at sample " << q << " (i, j, k = " << c[0] << ", " << c[1] << ", "
        << c[2] << ") is " << v << "; it must be finite and positive";
      throw InvalidInput(s.str());
    }
  }
  bounds_ = {lo, hi};
  (void)maxAbs;
}

void CurvilinearMedium::placeFrame(const CurvilinearFrame& frame) {
  frame_ = frame.isWhole() ? bounds_ : frame.wholeBounds;
  // Round-off in a 64-tap sum of coordinates ~|X| is ~1e-15 |X|: leave a margin.
  // (The largest |coordinate| of any point is that of the bounds' corners.)
  double maxAbs = 0.0;
  for (int a = 0; a < 3; ++a)
    maxAbs = std::max({maxAbs, std::fabs(frame_.lo[a]), std::fabs(frame_.hi[a])});
  tolerance_ = 1e-12 * (length(frame_.hi - frame_.lo) + maxAbs);
}

// A grid whose first and last layers along an axis coincide closes on itself
// (an O-grid): its seam would be treated as two mirrored faces.
void CurvilinearMedium::rejectClosedGrid(const double* points) const {
  const double tol = 1e-9 * length(frame_.hi - frame_.lo);
  for (int a = 0; a < 3; ++a) {
    if (dims_[std::size_t(a)] != whole_[std::size_t(a)]) continue; // a piece's cut is no seam
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const std::size_t na = grid_.dims[std::size_t(a)];
    bool closed = true;
    for (std::size_t v = 0; v < grid_.dims[std::size_t(c)] && closed; ++v)
      for (std::size_t u = 0; u < grid_.dims[std::size_t(b)] && closed; ++u) {
        const std::size_t first = u * grid_.stride(b) + v * grid_.stride(c);
        const std::size_t last = first + (na - 1) * grid_.stride(a);
        for (int e = 0; e < 3; ++e)
          closed = closed && std::fabs(points[3 * first + std::size_t(e)] -
                                       points[3 * last + std::size_t(e)]) <= tol;
      }
    if (closed) {
      static const char* const names[] = {"i", "j", "k"};
      throw InvalidInput(std::string("curvilinear grid ") + gridText(dims_) +
                         " closes on itself along " + names[a] +
                         " (its first and last layers coincide, as in an O-grid): periodic "
                         "grids are not supported; split it into two blocks or resample it");
    }
  }
}

void CurvilinearMedium::checkCells(const double* points, const ExecutionSettings& ex) const {
  // det of the edge vectors at a point: forward differences, backward on the
  // last layer.
  auto cellDet = [&](std::size_t i, std::size_t j, std::size_t k) {
    const std::size_t ii[3] = {i, j, k};
    Vec3 e[3];
    for (int a = 0; a < 3; ++a) {
      std::size_t f[3] = {i, j, k}, b[3] = {i, j, k};
      if (ii[a] + 1 < grid_.dims[std::size_t(a)])
        ++f[a];
      else
        --b[a];
      e[a] = pointOf(points, grid_.index(f[0], f[1], f[2])) -
             pointOf(points, grid_.index(b[0], b[1], b[2]));
    }
    return det3(e[0], e[1], e[2]);
  };
  std::array<std::size_t, 3> at;
  if (!firstNonPositive(grid_, ex, cellDet, at)) return;
  std::ostringstream s;
  // In the whole grid's indices (a piece's first point is off_).
  s << "curvilinear grid cell at point (i, j, k = " << long(at[0]) + off_[0] << ", "
    << long(at[1]) + off_[1] << ", " << long(at[2]) + off_[2]
    << ") is degenerate or left-handed: det of its edge vectors is " << cellDet(at[0], at[1], at[2])
    << "; it must be positive (reverse one axis if the grid is left-handed)";
  throw InvalidInput(s.str());
}

void CurvilinearMedium::buildCoefficients(const double* points, const double* samples,
                                          const ExecutionSettings& ex) {
  // Coefficients, channel by channel, in an unpadded x-fastest volume.
  const std::size_t count = grid_.count();
  std::vector<double> c[kChannels];
  for (int ch = 0; ch < 3; ++ch) {
    c[ch].resize(count);
    for (std::size_t q = 0; q < count; ++q)
      c[ch][q] = points[3 * q + std::size_t(ch)];
  }
  c[3].resize(count);
  for (std::size_t q = 0; q < count; ++q)
    c[3][q] = samples[q] - ambient_; // like SplineMedium: keeps n's small perturbation exact
  // The direct form: a piece's coefficients are the whole's (CurvilinearFrame).
  prefilterDirect(c[3].data(), dims_, Mirror::WholeSample, false, ex);
  for (int ch = 0; ch < 3; ++ch)
    prefilterDirect(c[ch].data(), dims_, Mirror::WholeSample, true, ex);
  storePadded(c, ex);
}

void CurvilinearMedium::storePadded(const std::vector<double> (&c)[kChannels],
                                    const ExecutionSettings& ex) {
  const std::size_t pad = std::size_t(kPad);
  padded_ = Lattice(grid_.dims[0] + 2 * pad, grid_.dims[1] + 2 * pad, grid_.dims[2] + 2 * pad);
  coeff_.assign(padded_.count() * kChannels, 0.0);
  auto at = [&](std::size_t ip, std::size_t jp, std::size_t kp, int ch) -> double& {
    return coeff_[padded_.index(ip, jp, kp) * kChannels + std::size_t(ch)];
  };
  parallelFor({0, grid_.dims[2]}, ex, [&](std::size_t k0, std::size_t k1) {
    for (std::size_t k = k0; k < k1; ++k)
      for (std::size_t j = 0; j < grid_.dims[1]; ++j)
        for (std::size_t i = 0; i < grid_.dims[0]; ++i)
          for (int ch = 0; ch < kChannels; ++ch)
            at(i + pad, j + pad, k + pad, ch) = c[ch][grid_.index(i, j, k)];
  });
  // Padding, axis after axis over the full padded extent of the others (entries
  // of later axes' padding are rewritten when their turn comes).
  for (int axis = 0; axis < 3; ++axis) {
    const long n = dims_[axis];
    const int ax = axis == 0 ? 1 : 0, bx = axis == 2 ? 1 : 2;
    parallelFor({0, padded_.dims[std::size_t(bx)]}, ex, [&](std::size_t b0, std::size_t b1) {
      std::size_t q[3];
      for (q[bx] = b0; q[bx] < b1; ++q[bx])
        for (q[ax] = 0; q[ax] < padded_.dims[std::size_t(ax)]; ++q[ax])
          for (int ch = 0; ch < kChannels; ++ch) {
            auto ref = [&](long logical) -> double& {
              std::size_t r[3] = {q[0], q[1], q[2]};
              r[axis] = std::size_t(logical + kPad);
              return at(r[0], r[1], r[2], ch);
            };
            const bool reflect = ch < 3; // coordinates: point reflection; n: mirror
            for (long m = 1; m <= kPad; ++m) {
              ref(-m) = reflect ? 2.0 * ref(0) - ref(m) : ref(m);
              ref(n - 1 + m) = reflect ? 2.0 * ref(n - 1) - ref(n - 1 - m) : ref(n - 1 - m);
            }
          }
    });
  }
}

// The spline map must also keep det J > 0 at the grid points.
void CurvilinearMedium::checkSplineMap(const ExecutionSettings& ex) const {
  auto splineDet = [&](std::size_t i, std::size_t j, std::size_t k) {
    Vec3 col[3];
    worldFromLogical({double(i + std::size_t(off_[0])), double(j + std::size_t(off_[1])),
                      double(k + std::size_t(off_[2]))},
                     col);
    return det3(col[0], col[1], col[2]);
  };
  std::array<std::size_t, 3> at;
  if (!firstNonPositive(grid_, ex, splineDet, at)) return;
  std::ostringstream s;
  s << "curvilinear grid is degenerate at point (i, j, k = " << at[0] << ", " << at[1] << ", "
    << at[2] << "): det(dX/dxi) of the spline map is " << splineDet(at[0], at[1], at[2])
    << "; it must be positive";
  throw InvalidInput(s.str());
}

void CurvilinearMedium::buildLocator(const double* points, const ExecutionSettings& ex) {
  // Bins: about 8 points per bin of the whole grid, over its bounds; a piece
  // keeps those over its own.
  const Vec3 ext = frame_.hi - frame_.lo;
  const std::array<long, 3> bins = bricksOver(ext, Lattice(whole_).count(), 8.0, 256);
  double inv[3];
  for (int a = 0; a < 3; ++a)
    inv[a] = ext[a] > 0 ? double(bins[std::size_t(a)]) / ext[a] : 0.0;
  binInv_ = {inv[0], inv[1], inv[2]};
  long hiBin[3];
  for (int a = 0; a < 3; ++a) {
    wholeBins_[a] = bins[std::size_t(a)];
    binLo_[a] = std::clamp(long(std::floor((bounds_.lo[a] - frame_.lo[a]) * inv[a])), 0L,
                           wholeBins_[a] - 1);
    hiBin[a] = std::clamp(long(std::floor((bounds_.hi[a] - frame_.lo[a]) * inv[a])), 0L,
                          wholeBins_[a] - 1);
  }
  bins_ = Lattice(std::size_t(hiBin[0] - binLo_[0] + 1), std::size_t(hiBin[1] - binLo_[1] + 1),
                  std::size_t(hiBin[2] - binLo_[2] + 1));
  std::vector<std::size_t> seed = nearestPoints(points);
  fillEmptyBins(seed, points);
  const std::size_t nb = bins_.count();
  seeds_.resize(3 * nb);
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const auto s = grid_.ijk(seed[bi]);
    for (int a = 0; a < 3; ++a)
      seeds_[3 * bi + std::size_t(a)] =
          std::uint32_t(long(s[std::size_t(a)]) + off_[std::size_t(a)]);
  }
  predictors_.resize(12 * nb);
  parallelFor({0, nb}, ex, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t bi = b0; bi < b1; ++bi) {
      Vec3 col[3];
      const Vec3 x = worldFromLogical(
          {double(seeds_[3 * bi]), double(seeds_[3 * bi + 1]), double(seeds_[3 * bi + 2])}, col);
      // J^-1 has rows (c1 x c2, c2 x c0, c0 x c1) / det; det > 0 was checked above.
      const double det = det3(col[0], col[1], col[2]);
      const Vec3 rows[3] = {cross(col[1], col[2]), cross(col[2], col[0]), cross(col[0], col[1])};
      double* q = &predictors_[12 * bi];
      q[0] = x.x, q[1] = x.y, q[2] = x.z;
      for (int a = 0; a < 3; ++a)
        for (int e = 0; e < 3; ++e)
          q[3 + 3 * a + e] = rows[a][e] / det;
    }
  });
}

Vec3 CurvilinearMedium::binCentre(std::size_t bi) const {
  const auto b = bins_.ijk(bi);
  const Vec3 ext = frame_.hi - frame_.lo;
  Vec3 r;
  r.x = frame_.lo.x +
        (double(static_cast<long>(b[0]) + binLo_[0]) + 0.5) * ext.x / double(wholeBins_[0]);
  r.y = frame_.lo.y +
        (double(static_cast<long>(b[1]) + binLo_[1]) + 0.5) * ext.y / double(wholeBins_[1]);
  r.z = frame_.lo.z +
        (double(static_cast<long>(b[2]) + binLo_[2]) + 0.5) * ext.z / double(wholeBins_[2]);
  return r;
}

// Per bin, the grid point nearest its centre among those inside it; none for
// empty bins. Serial, strict <: ties go to the lowest point index.
std::vector<std::size_t> CurvilinearMedium::nearestPoints(const double* points) const {
  const std::size_t nb = bins_.count(), none = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> seed(nb, none);
  std::vector<double> best(nb, INFINITY);
  for (std::size_t q = 0; q < grid_.count(); ++q) {
    long b[3];
    const std::size_t bi = binOf(pointOf(points, q), b);
    const Vec3 d = pointOf(points, q) - binCentre(bi);
    if (dot(d, d) < best[bi]) best[bi] = dot(d, d), seed[bi] = q;
  }
  return seed;
}

// Empty bins (outside a curved grid, or finer than its cells) take the seed of
// a face neighbour nearest their centre, ring by ring, from a snapshot so the
// result does not depend on the visiting order.
void CurvilinearMedium::fillEmptyBins(std::vector<std::size_t>& seed, const double* points) const {
  const std::size_t none = std::numeric_limits<std::size_t>::max();
  for (bool changed = true; changed;) {
    changed = false;
    const std::vector<std::size_t> prev = seed;
    for (std::size_t bi = 0; bi < seed.size(); ++bi) {
      if (prev[bi] != none) continue;
      const auto ijk = bins_.ijk(bi);
      const long b[3] = {long(ijk[0]), long(ijk[1]), long(ijk[2])};
      double bd = INFINITY;
      for (int a = 0; a < 3; ++a)
        for (int s = -1; s <= 1; s += 2) {
          long nbh[3] = {b[0], b[1], b[2]};
          nbh[a] += s;
          if (!bins_.contains(nbh[0], nbh[1], nbh[2])) continue;
          const std::size_t ni =
              bins_.index(std::size_t(nbh[0]), std::size_t(nbh[1]), std::size_t(nbh[2]));
          if (prev[ni] == none) continue;
          const Vec3 d = pointOf(points, prev[ni]) - binCentre(bi);
          if (dot(d, d) < bd) bd = dot(d, d), seed[bi] = prev[ni];
        }
      if (seed[bi] != none) changed = true;
    }
  }
}

namespace {

// Each value combined with the next 3 along every axis of `lattice` in turn
// (the 4^3 window a cell's spline lookups read, from its first tap).
template <class V, class Combine>
void slideWindows(const Lattice& lattice, V& values, const Combine& combine,
                  const ExecutionSettings& ex) {
  const std::size_t total = lattice.count();
  for (int a = 0; a < 3; ++a) {
    V out(total);
    const std::size_t stride = lattice.stride(a), extent = lattice.dims[std::size_t(a)];
    parallelFor({0, total, 4096}, ex, [&](std::size_t q0, std::size_t q1) {
      for (std::size_t q = q0; q < q1; ++q) {
        const std::size_t i = (q / stride) % extent;
        auto acc = values[q];
        for (std::size_t m = 1; m < 4 && i + m < extent; ++m)
          acc = combine(acc, values[q + m * stride]);
        out[q] = acc;
      }
    });
    values.swap(out);
  }
}

} // namespace

std::array<long, 3> CurvilinearMedium::layQuietBricks() {
  // Like the locator's bins but coarser: about 8^3 points each, over the whole.
  const Vec3 ext = frame_.hi - frame_.lo;
  const std::array<long, 3> bricks = bricksOver(ext, Lattice(whole_).count(), 512.0, 128);
  for (int a = 0; a < 3; ++a)
    (a == 0 ? qEdge_.x : a == 1 ? qEdge_.y : qEdge_.z) = ext[a] / double(bricks[std::size_t(a)]);
  qBricks_ = Lattice(std::size_t(bricks[0]), std::size_t(bricks[1]), std::size_t(bricks[2]));
  return bricks;
}

void CurvilinearMedium::supportBoxes(std::vector<float> (&lo)[3], std::vector<float> (&hi)[3],
                                     const ExecutionSettings& ex) const {
  // B-spline weights are non-negative and sum to 1, so a cell's image X(xi)
  // lies in the box of its coordinate coefficients, however curved the grid:
  // separable sliding windows over the padded lattice.
  const std::size_t total = padded_.count();
  for (int c = 0; c < 3; ++c) {
    lo[c].resize(total);
    hi[c].resize(total);
    for (std::size_t q = 0; q < total; ++q) {
      const double v = coeff_[q * kChannels + std::size_t(c)];
      const float f = float(v);
      lo[c][q] = double(f) <= v ? f : std::nextafter(f, -INFINITY);
      hi[c][q] = double(f) >= v ? f : std::nextafter(f, INFINITY);
    }
    slideWindows(
        padded_, lo[c], [](float x, float y) { return std::min(x, y); }, ex);
    slideWindows(
        padded_, hi[c], [](float x, float y) { return std::max(x, y); }, ex);
  }
}

std::vector<std::uint8_t> CurvilinearMedium::binsReachedOutside(const std::array<long, 3>& cellLo,
                                                                const std::array<long, 3>& cellHi,
                                                                const ExecutionSettings& ex) const {
  std::vector<float> lo[3], hi[3];
  supportBoxes(lo, hi, ex);
  std::vector<std::uint8_t> reached(bins_.count(), 0);
  // Every window evaluate() reads: local cells -1 .. dims - 1 (those past
  // the piece read its edge windows), cell (i, j, k)'s taps from padded
  // i + 1, j + 1, k + 1. Cells are as the owner reads them: past the whole's
  // faces, the face cell.
  const long n[3] = {long(grid_.dims[0]), long(grid_.dims[1]), long(grid_.dims[2])};
  for (long k = -1; k < n[2]; ++k)
    for (long j = -1; j < n[1]; ++j)
      for (long i = -1; i < n[0]; ++i) {
        const long ijk[3] = {i, j, k};
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          // Past the whole's faces, a point lies in the face cell (as
          // CurvilinearOwner reads xi).
          const long c = std::clamp(off_[std::size_t(a)] + ijk[a], 0L, long(whole_[a]) - 2);
          inside = inside && c >= cellLo[std::size_t(a)] && c < cellHi[std::size_t(a)];
        }
        if (inside) continue;
        const std::size_t q =
            padded_.index(std::size_t(i + 1), std::size_t(j + 1), std::size_t(k + 1));
        long b0[3], b1[3];
        for (int a = 0; a < 3; ++a) {
          b0[a] = binAlong(a, double(lo[a][q]) - 2.0 * tolerance_);
          b1[a] = binAlong(a, double(hi[a][q]) + 2.0 * tolerance_);
        }
        for (long bz = b0[2]; bz <= b1[2]; ++bz)
          for (long by = b0[1]; by <= b1[1]; ++by)
            for (long bx = b0[0]; bx <= b1[0]; ++bx)
              reached[bins_.index(std::size_t(bx), std::size_t(by), std::size_t(bz))] = 1;
      }
  return reached;
}

void CurvilinearMedium::buildQuietMap(double tolerance, const ExecutionSettings& ex) {
  // Per cell (i..i+1), over its 4^3 coefficient support: whether an n
  // coefficient is loud, and the box that holds its image (supportBoxes).
  const std::size_t total = padded_.count();
  std::vector<std::uint8_t> loud(total);
  for (std::size_t q = 0; q < total; ++q)
    loud[q] = std::fabs(coeff_[q * kChannels + 3]) > tolerance;
  slideWindows(
      padded_, loud, [](std::uint8_t x, std::uint8_t y) { return std::uint8_t(x | y); }, ex);
  std::vector<float> lo[3], hi[3];
  supportBoxes(lo, hi, ex);
  const Vec3 ext = frame_.hi - frame_.lo;
  const std::array<long, 3> bricks = layQuietBricks();
  quiet_.assign(qBricks_.count(), 1);
  // A piece's cells within the prefilter's reach of a cut (not a face of the
  // whole) have coefficients of their own: taken as loud, they fence the
  // piece's trusted flags off from the bricks beyond it, which other pieces'
  // cells may reach.
  const long band = kPrefilterReachDouble + 3;
  auto trusted = [&](std::size_t i, std::size_t j, std::size_t k) {
    const std::size_t ijk[3] = {i, j, k};
    for (int a = 0; a < 3; ++a) {
      const long c = long(ijk[a]), n = dims_[std::size_t(a)];
      if ((off_[std::size_t(a)] > 0 && c < band) ||
          (off_[std::size_t(a)] + n < whole_[std::size_t(a)] && c >= n - band))
        return false;
    }
    return true;
  };
  for (std::size_t k = 0; k < grid_.dims[2]; ++k)
    for (std::size_t j = 0; j < grid_.dims[1]; ++j)
      for (std::size_t i = 0; i < grid_.dims[0]; ++i) {
        // Cell (i, j, k) is what lookups with floor(xi) = (i, j, k) touch: taps
        // i-1 .. i+2, i.e. padded indices i+1 .. i+4, where the windows start.
        const std::size_t q = padded_.index(i + 1, j + 1, k + 1);
        if (!loud[q] && trusted(i, j, k)) continue;
        std::size_t b0[3], b1[3];
        for (int a = 0; a < 3; ++a) {
          const double inv = ext[a] > 0 ? double(bricks[a]) / ext[a] : 0.0;
          b0[a] = std::size_t(std::clamp(long(std::floor((double(lo[a][q]) - frame_.lo[a]) * inv)),
                                         0L, bricks[a] - 1));
          b1[a] = std::size_t(std::clamp(long(std::floor((double(hi[a][q]) - frame_.lo[a]) * inv)),
                                         0L, bricks[a] - 1));
        }
        for (std::size_t bz = b0[2]; bz <= b1[2]; ++bz)
          for (std::size_t by = b0[1]; by <= b1[1]; ++by)
            for (std::size_t bx = b0[0]; bx <= b1[0]; ++bx)
              quiet_[qBricks_.index(bx, by, bz)] = 0;
      }
  // Nothing to skip: drop the map, so the trace loop does not walk it per step.
  if (std::find(quiet_.begin(), quiet_.end(), 1) == quiet_.end()) quiet_.clear();
}

double CurvilinearMedium::quietFraction() const {
  if (quiet_.empty()) return 0.0;
  return double(std::count(quiet_.begin(), quiet_.end(), 1)) / double(quiet_.size());
}

double CurvilinearMedium::quietDistance(const Vec3& p, const Vec3& dir) const {
  if (quiet_.empty()) return 0.0;
  const double q[3] = {(p.x - frame_.lo.x) / qEdge_.x, (p.y - frame_.lo.y) / qEdge_.y,
                       (p.z - frame_.lo.z) / qEdge_.z};
  const double d[3] = {dir.x / qEdge_.x, dir.y / qEdge_.y, dir.z / qEdge_.z};
  return quietRun(q, d, qBricks_, quiet_.data());
}

long CurvilinearMedium::binAlong(int a, double x) const {
  return std::clamp(
      std::clamp(long(std::floor((x - frame_.lo[a]) * binInv_[a])), 0L, wholeBins_[a] - 1) -
          binLo_[a],
      0L, long(bins_.dims[std::size_t(a)]) - 1);
}

std::size_t CurvilinearMedium::binOf(const Vec3& p, long b[3]) const {
  for (int a = 0; a < 3; ++a)
    b[a] = binAlong(a, p[a]);
  return bins_.index(std::size_t(b[0]), std::size_t(b[1]), std::size_t(b[2]));
}

void CurvilinearMedium::evaluate(const Vec3& u, double value[4], double deriv[3][4]) const {
  // u (the whole's indices) lies in [-1, N) per axis, so the taps floor(u)-1 ..
  // floor(u)+2 stay in the padding; a piece's lookups past its own padding
  // (never those of its owned cells) read its edge cells.
  const long ix = long(std::floor(u.x)), iy = long(std::floor(u.y)), iz = long(std::floor(u.z));
  double wx[4], wy[4], wz[4], dx[4], dy[4], dz[4];
  bsplineWeights(u.x - double(ix), wx);
  bsplineWeights(u.y - double(iy), wy);
  bsplineWeights(u.z - double(iz), wz);
  bsplineDerivativeWeights(u.x - double(ix), dx);
  bsplineDerivativeWeights(u.y - double(iy), dy);
  bsplineDerivativeWeights(u.z - double(iz), dz);
  const long at[3] = {ix - off_[0], iy - off_[1], iz - off_[2]};
  std::size_t tap[3];
  for (int a = 0; a < 3; ++a)
    tap[a] = std::size_t(std::clamp(at[a], -1L, long(dims_[std::size_t(a)]) - 1) - 1 + kPad);
  const double* base = coeff_.data() + padded_.index(tap[0], tap[1], tap[2]) * kChannels;
  // The four channels of a coefficient are one 4-wide vector (GCC/Clang vector
  // extensions: AVX where present, scalar code elsewhere); the sums are
  // separable, rows first.
  typedef double V4 __attribute__((vector_size(4 * sizeof(double))));
  auto load = [](const double* q) {
    V4 c;
    std::memcpy(&c, q, sizeof c);
    return c;
  };
  V4 v = {}, gx = {}, gy = {}, gz = {};
  for (int kz = 0; kz < 4; ++kz) {
    V4 sv = {}, sdx = {}, sdy = {};
    for (int ky = 0; ky < 4; ++ky) {
      const double* row = base + padded_.index(0, std::size_t(ky), std::size_t(kz)) * kChannels;
      V4 rv = {}, rd = {};
      for (int kx = 0; kx < 4; ++kx) {
        const V4 c = load(row + kx * kChannels);
        rv += wx[kx] * c;
        rd += dx[kx] * c;
      }
      sv += wy[ky] * rv;
      sdx += wy[ky] * rd;
      sdy += dy[ky] * rv;
    }
    v += wz[kz] * sv;
    gx += wz[kz] * sdx;
    gy += wz[kz] * sdy;
    gz += dz[kz] * sv;
  }
  for (int ch = 0; ch < 4; ++ch) {
    value[ch] = v[ch];
    deriv[0][ch] = gx[ch];
    deriv[1][ch] = gy[ch];
    deriv[2][ch] = gz[ch];
  }
}

Vec3 CurvilinearMedium::worldFromLogical(const Vec3& xi, Vec3* col) const {
  Vec3 u;
  for (int a = 0; a < 3; ++a) // the padding reaches one cell beyond each face
    (a == 0 ? u.x : a == 1 ? u.y : u.z) = std::clamp(xi[a], -1.0, double(whole_[a]) - 1e-6);
  double v[4], d[3][4];
  evaluate(u, v, d);
  if (col)
    for (int a = 0; a < 3; ++a)
      col[a] = {d[a][0], d[a][1], d[a][2]};
  return {v[0], v[1], v[2]};
}

CurvilinearMedium::Newton CurvilinearMedium::newton(const Vec3& p, Vec3& xi, int& iterations,
                                                    double v[4], double d[3][4]) const {
  int clamped = 0;
  for (int it = 0; it < kMaxNewton; ++it) {
    evaluate(xi, v, d);
    const Vec3 r{v[0] - p.x, v[1] - p.y, v[2] - p.z};
    if (std::max({std::fabs(r.x), std::fabs(r.y), std::fabs(r.z)}) <= tolerance_)
      return Newton::Converged;
    const Vec3 c0{d[0][0], d[0][1], d[0][2]}, c1{d[1][0], d[1][1], d[1][2]},
        c2{d[2][0], d[2][1], d[2][2]};
    const double det = det3(c0, c1, c2);
    if (!(det > 0.0) || !std::isfinite(det)) return Newton::Failed;
    // J^-1 has rows (c1 x c2, c2 x c0, c0 x c1) / det.
    double s[3] = {-dot(r, cross(c1, c2)) / det, -dot(r, cross(c2, c0)) / det,
                   -dot(r, cross(c0, c1)) / det};
    const double big = std::max({std::fabs(s[0]), std::fabs(s[1]), std::fabs(s[2])});
    if (big > kMaxStep)
      for (double& x : s)
        x *= kMaxStep / big;
    ++iterations;
    bool hit = false;
    double u[3] = {xi.x + s[0], xi.y + s[1], xi.z + s[2]};
    for (int a = 0; a < 3; ++a) {
      const double lo = -1.0, hi = double(whole_[a]) - 1e-6;
      if (u[a] < lo || u[a] > hi) hit = true, u[a] = std::clamp(u[a], lo, hi);
    }
    xi = {u[0], u[1], u[2]};
    // Pushed against the edge of the reflected layer again and again: p lies more
    // than about a cell outside the grid.
    clamped = hit ? clamped + 1 : 0;
    if (clamped >= 3) return Newton::Outside;
  }
  return Newton::Failed;
}

bool CurvilinearMedium::locate(const Vec3& p, Vec3& xi) const {
  LocateInfo info;
  return locate(p, xi, info);
}

Vec3 CurvilinearMedium::predictedSeed(std::size_t home, const Vec3& p) const {
  // Within the layer Newton may search.
  const double* q = &predictors_[12 * home];
  const Vec3 r0{p.x - q[0], p.y - q[1], p.z - q[2]};
  double u[3];
  for (int a = 0; a < 3; ++a)
    u[a] = std::clamp(double(seeds_[3 * home + std::size_t(a)]) + q[3 + 3 * a] * r0.x +
                          q[4 + 3 * a] * r0.y + q[5 + 3 * a] * r0.z,
                      -1.0, double(whole_[a]) - 1e-6);
  return {u[0], u[1], u[2]};
}

bool CurvilinearMedium::locate(const Vec3& p, Vec3& xi, LocateInfo& info) const {
  double v[4], d[3][4];
  return locate(p, xi, info, v, d);
}

bool CurvilinearMedium::locate(const Vec3& p, Vec3& xi, LocateInfo& info, double v[4],
                               double d[3][4]) const {
  info = {};
  if (!bounds_.contains(p)) return false;
  long b[3];
  const std::size_t home = binOf(p, b);
  auto inside = [&](Vec3& x) {
    double u[3] = {x.x, x.y, x.z};
    for (int a = 0; a < 3; ++a) {
      const double hi = double(whole_[a] - 1);
      if (u[a] < -kInsideSlack || u[a] > hi + kInsideSlack) return false;
      u[a] = std::clamp(u[a], 0.0, hi);
    }
    x = {u[0], u[1], u[2]};
    return true;
  };
  auto trySeed = [&](std::size_t bi, Newton& result) {
    xi = {double(seeds_[3 * bi]), double(seeds_[3 * bi + 1]), double(seeds_[3 * bi + 2])};
    ++info.seedsTried;
    result = newton(p, xi, info.iterations, v, d);
  };
  // The home seed moved by its bin's affine predictor; if that fails, the
  // plain seeds below.
  Newton r;
  xi = predictedSeed(home, p);
  ++info.seedsTried;
  r = newton(p, xi, info.iterations, v, d);
  if (r == Newton::Converged) return inside(xi);
  trySeed(home, r);
  if (r == Newton::Converged) return inside(xi);
  if (r == Newton::Outside) return false;
  // Newton failed (singular or slow): the seeds of the 26 neighbouring bins, in a
  // fixed order, skipping repeats of seeds already tried.
  std::size_t tried[27] = {home}, triedCount = 1;
  for (long dz = -1; dz <= 1; ++dz)
    for (long dy = -1; dy <= 1; ++dy)
      for (long dx = -1; dx <= 1; ++dx) {
        const long n[3] = {b[0] + dx, b[1] + dy, b[2] + dz};
        if (!bins_.contains(n[0], n[1], n[2])) continue;
        const std::size_t bi = bins_.index(std::size_t(n[0]), std::size_t(n[1]), std::size_t(n[2]));
        bool repeat = false;
        for (std::size_t ti = 0; ti < triedCount; ++ti) {
          const std::size_t t = tried[ti];
          repeat = repeat ||
                   (seeds_[3 * t] == seeds_[3 * bi] && seeds_[3 * t + 1] == seeds_[3 * bi + 1] &&
                    seeds_[3 * t + 2] == seeds_[3 * bi + 2]);
        }
        if (repeat) continue;
        tried[triedCount++] = bi;
        trySeed(bi, r);
        if (r == Newton::Converged) return inside(xi);
      }
  return false;
}

MediumSample CurvilinearMedium::sample(const Vec3& p) const {
  Vec3 xi;
  LocateInfo info;
  // Newton's last evaluation gives n and dn/dxi too (at xi before clamping onto a
  // face, at most 1e-9 cells away).
  double v[4], d[3][4];
  if (!locate(p, xi, info, v, d)) return {ambient_, {}};
  const Vec3 c0{d[0][0], d[0][1], d[0][2]}, c1{d[1][0], d[1][1], d[1][2]},
      c2{d[2][0], d[2][1], d[2][2]};
  const double det = det3(c0, c1, c2);
  if (!(det > 0.0)) return {ambient_, {}};
  // grad n = J^-T dn/dxi = sum_a dn/dxi_a (row a of J^-1).
  const Vec3 g =
      (d[0][3] * cross(c1, c2) + d[1][3] * cross(c2, c0) + d[2][3] * cross(c0, c1)) * (1.0 / det);
  return {ambient_ + v[3], g};
}

} // namespace schlieren
