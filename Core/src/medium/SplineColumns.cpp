#include "schlieren/medium/SplineMedium.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace schlieren {

namespace {

// At most this many tiles a side (tiles of a cell or more): the bounds stay
// small beside the volume.
constexpr double kMostTiles = 96;

} // namespace

template <class Scalar> DeflectionColumns SplineMedium<Scalar>::deflectionColumns(int axis) const {
  // As deflectionBound: a lookup is a convex combination of its 4 x 4 x 4
  // taps, its derivative along an axis one of the taps' differences along it
  // (or of the stored gradient's taps), so the largest of each over the taps
  // a tile's layer can touch bounds |grad n| there, component by component.
  DeflectionColumns d;
  d.axis = std::min(std::max(axis, 0), 2);
  d.uv = {(d.axis + 1) % 3, (d.axis + 2) % 3};
  const int along = d.axis;
  const Vec3 first = grid_.worldFromIndex({0, 0, 0});
  const long pd[3] = {long(padded_.dims[0]), long(padded_.dims[1]), long(padded_.dims[2])};
  // The padded coefficients any lookup with index coordinate in
  // [lo_ + t e, lo_ + (t + 1) e] along axis a gives weight: floor(u) - 1 ..
  // floor(u) + 2, where on a knot the last one's weight, and its difference's,
  // is 0 (the cubic's t^3 / 6, the quadratic's t^2 / 2 at t = 0).
  const auto foot = [&](int a, double e, long t, long& lo, long& hi) {
    lo = std::max(0L, long(std::floor(lo_ + double(t) * e)) - 1 + kPad);
    hi = std::min(pd[a] - 1, long(std::ceil(lo_ + double(t + 1) * e)) + 1 + kPad);
  };
  double edge[2];
  std::vector<long> tileLo[2], tileHi[2]; // per lateral coefficient index: the tiles holding it
  for (int s = 0; s < 2; ++s) {
    const int a = d.uv[std::size_t(s)];
    const double cells = hi_[a] - lo_;
    edge[s] = std::max(1.0, std::ceil(cells / kMostTiles));
    d.tiles[std::size_t(s)] = std::max(1, int(std::ceil(cells / edge[s])));
    d.origin[std::size_t(s)] = first[a] + lo_ * grid_.spacing[a];
    d.tileSize[std::size_t(s)] = edge[s] * grid_.spacing[a];
    tileLo[s].assign(std::size_t(pd[a]), std::numeric_limits<long>::max());
    tileHi[s].assign(std::size_t(pd[a]), -1);
    for (long t = 0; t < d.tiles[std::size_t(s)]; ++t) {
      long lo, hi;
      foot(a, edge[s], t, lo, hi);
      for (long c = lo; c <= hi; ++c) {
        tileLo[s][std::size_t(c)] = std::min(tileLo[s][std::size_t(c)], t);
        tileHi[s][std::size_t(c)] = std::max(tileHi[s][std::size_t(c)], t);
      }
    }
  }
  d.layers = std::max(1, int(std::ceil(hi_[along] - lo_)));
  d.layerOrigin = first[along] + lo_ * grid_.spacing[along];
  d.layerSize = grid_.spacing[along];

  // planeMax[(p * tiles + tile) * 3 + a]: the largest |dn / dx_a| of coefficient
  // plane p (along `along`) within the tile's footprint.
  const std::size_t tiles = std::size_t(d.tiles[0]) * std::size_t(d.tiles[1]);
  std::vector<float> planeMax(std::size_t(pd[along]) * tiles * 3, 0.0f);
  const std::size_t channels = method_ == GradientMethod::SplineDerivative ? 1 : 4;
  const std::size_t stride[3] = {padded_.stride(0), padded_.stride(1), padded_.stride(2)};
  double lowest = 0.0;
  for (long k = 0; k < pd[2]; ++k)
    for (long j = 0; j < pd[1]; ++j)
      for (long i = 0; i < pd[0]; ++i) {
        const std::size_t q = padded_.index(std::size_t(i), std::size_t(j), std::size_t(k));
        const long index[3] = {i, j, k};
        const double c = double(coeff_[q * channels]);
        lowest = std::min(lowest, c);
        double g[3];
        for (int a = 0; a < 3; ++a) {
          if (channels == 4)
            g[a] = std::fabs(double(coeff_[q * channels + 1 + std::size_t(a)]));
          else
            g[a] = index[a] > 0
                       ? std::fabs(c - double(coeff_[(q - stride[a]) * channels])) * invh_[a]
                       : 0.0;
        }
        if (g[0] == 0.0 && g[1] == 0.0 && g[2] == 0.0) continue;
        const std::size_t iu = std::size_t(index[d.uv[0]]), iv = std::size_t(index[d.uv[1]]);
        const std::size_t p = std::size_t(index[along]);
        for (long tv = tileLo[1][iv]; tv <= tileHi[1][iv]; ++tv)
          for (long tu = tileLo[0][iu]; tu <= tileHi[0][iu]; ++tu) {
            float* m = &planeMax[(p * tiles + std::size_t(tv) * std::size_t(d.tiles[0]) +
                                  std::size_t(tu)) *
                                 3];
            for (int a = 0; a < 3; ++a)
              m[a] = std::max(m[a], std::nextafter(float(g[a]), INFINITY));
          }
      }
  d.lowestIndex = ambient_ + lowest;

  // A layer of cells looks up the planes of its footprint along `along`.
  d.across.assign(std::size_t(d.layers) * tiles, 0.0f);
  d.along.assign(std::size_t(d.layers) * tiles, 0.0f);
  const std::size_t u = std::size_t(d.uv[0]), v = std::size_t(d.uv[1]), z = std::size_t(along);
  for (long l = 0; l < d.layers; ++l) {
    long lo, hi;
    foot(along, 1.0, l, lo, hi);
    for (std::size_t t = 0; t < tiles; ++t) {
      double m[3] = {0, 0, 0};
      for (long p = lo; p <= hi; ++p)
        for (std::size_t a = 0; a < 3; ++a)
          m[a] = std::max(m[a], double(planeMax[(std::size_t(p) * tiles + t) * 3 + a]));
      d.across[std::size_t(l) * tiles + t] =
          std::nextafter(float(std::hypot(m[u], m[v])), INFINITY);
      d.along[std::size_t(l) * tiles + t] = std::nextafter(float(m[z]), INFINITY);
    }
  }
  return d;
}

template DeflectionColumns SplineMedium<float>::deflectionColumns(int) const;
template DeflectionColumns SplineMedium<double>::deflectionColumns(int) const;

} // namespace schlieren
