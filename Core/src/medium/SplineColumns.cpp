#include "schlieren/medium/SplineMedium.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace schlieren {

namespace {

// At most this many tiles a side (tiles of a cell or more): the bounds stay
// small beside the volume.
constexpr double kMostTiles = 96;

// The whole volume's tiles and layers (arrays left empty), and per lateral
// padded coefficient index the tiles whose lookups give it weight.
struct ColumnFrame {
  DeflectionColumns d;
  long pd[3]; // the whole's padded coefficients per axis
  std::vector<long> tileLo[2], tileHi[2];
  std::size_t tiles() const { return std::size_t(d.tiles[0]) * std::size_t(d.tiles[1]); }
};

ColumnFrame columnFrame(const UniformGrid& whole, int axis, int pad) {
  ColumnFrame f;
  DeflectionColumns& d = f.d;
  d.axis = std::min(std::max(axis, 0), 2);
  d.uv = {(d.axis + 1) % 3, (d.axis + 2) % 3};
  const int along = d.axis;
  const double lo = whole.centering == Centering::Cell ? -0.5 : 0.0;
  const Vec3 first = whole.worldFromIndex({0, 0, 0});
  for (int a = 0; a < 3; ++a)
    f.pd[a] = long(whole.dims[a]) + 2 * pad;
  // The padded coefficients any lookup with index coordinate in
  // [lo + t e, lo + (t + 1) e] along axis a gives weight: floor(u) - 1 ..
  // floor(u) + 2, where on a knot the last one's weight, and its difference's,
  // is 0 (the cubic's t^3 / 6, the quadratic's t^2 / 2 at t = 0).
  const auto foot = [&](int a, double e, long t, long& l, long& h) {
    l = std::max(0L, long(std::floor(lo + double(t) * e)) - 1 + pad);
    h = std::min(f.pd[a] - 1, long(std::ceil(lo + double(t + 1) * e)) + 1 + pad);
  };
  for (int s = 0; s < 2; ++s) {
    const int a = d.uv[std::size_t(s)];
    const double cells = double(whole.dims[a] - 1) - 2 * lo;
    const double edge = std::max(1.0, std::ceil(cells / kMostTiles));
    d.tiles[std::size_t(s)] = std::max(1, int(std::ceil(cells / edge)));
    d.origin[std::size_t(s)] = first[a] + lo * whole.spacing[a];
    d.tileSize[std::size_t(s)] = edge * whole.spacing[a];
    f.tileLo[s].assign(std::size_t(f.pd[a]), std::numeric_limits<long>::max());
    f.tileHi[s].assign(std::size_t(f.pd[a]), -1);
    for (long t = 0; t < d.tiles[std::size_t(s)]; ++t) {
      long l, h;
      foot(a, edge, t, l, h);
      for (long c = l; c <= h; ++c) {
        f.tileLo[s][std::size_t(c)] = std::min(f.tileLo[s][std::size_t(c)], t);
        f.tileHi[s][std::size_t(c)] = std::max(f.tileHi[s][std::size_t(c)], t);
      }
    }
  }
  d.layers = std::max(1, int(std::ceil(double(whole.dims[along] - 1) - 2 * lo)));
  d.layerOrigin = first[along] + lo * whole.spacing[along];
  d.layerSize = whole.spacing[along];
  return f;
}

// Layer l's padded coefficient planes along the frame's axis.
void layerFoot(const UniformGrid& whole, int pad, long l, long pd, long& lo, long& hi) {
  const double o = whole.centering == Centering::Cell ? -0.5 : 0.0;
  lo = std::max(0L, long(std::floor(o + double(l))) - 1 + pad);
  hi = std::min(pd - 1, long(std::ceil(o + double(l + 1))) + 1 + pad);
}

} // namespace

template <class Scalar>
std::vector<float> SplineMedium<Scalar>::columnPlanes(const UniformGrid& whole, int axis,
                                                      const std::array<std::size_t, 3>& lo,
                                                      const std::array<std::size_t, 3>& hi,
                                                      double& lowest) const {
  // As deflectionBound: a lookup is a convex combination of its 4 x 4 x 4
  // taps, its derivative along an axis one of the taps' differences along it
  // (or of the stored gradient's taps), so the largest of each over the taps
  // a tile's layer can touch bounds |grad n| there, component by component.
  const ColumnFrame f = columnFrame(whole, axis, kPad);
  const DeflectionColumns& d = f.d;
  const int along = d.axis;
  const std::size_t tiles = f.tiles();
  // planes[(p * tiles + tile) * 3 + a]: the largest |dn / dx_a| of whole
  // coefficient plane p (along `along`) within the tile's footprint.
  std::vector<float> planes(std::size_t(f.pd[along]) * tiles * 3, 0.0f);
  const long pd[3] = {long(padded_.dims[0]), long(padded_.dims[1]), long(padded_.dims[2])};
  const std::size_t channels = method_ == GradientMethod::SplineDerivative ? 1 : 4;
  const std::size_t stride[3] = {padded_.stride(0), padded_.stride(1), padded_.stride(2)};
  for (long k = long(lo[2]); k < std::min(long(hi[2]), pd[2]); ++k)
    for (long j = long(lo[1]); j < std::min(long(hi[1]), pd[1]); ++j)
      for (long i = long(lo[0]); i < std::min(long(hi[0]), pd[0]); ++i) {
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
        // In the whole's padded indices.
        const long w[3] = {i + shift_[0], j + shift_[1], k + shift_[2]};
        const long iu = w[d.uv[0]], iv = w[d.uv[1]], p = w[along];
        if (iu >= f.pd[d.uv[0]] || iv >= f.pd[d.uv[1]] || p >= f.pd[along]) continue;
        for (long tv = f.tileLo[1][std::size_t(iv)]; tv <= f.tileHi[1][std::size_t(iv)]; ++tv)
          for (long tu = f.tileLo[0][std::size_t(iu)]; tu <= f.tileHi[0][std::size_t(iu)]; ++tu) {
            float* m = &planes[(std::size_t(p) * tiles + std::size_t(tv) * std::size_t(d.tiles[0]) +
                                std::size_t(tu)) *
                               3];
            for (int a = 0; a < 3; ++a)
              m[a] = std::max(m[a], std::nextafter(float(g[a]), INFINITY));
          }
      }
  return planes;
}

template <class Scalar>
DeflectionColumns SplineMedium<Scalar>::columnsFromPlanes(const UniformGrid& whole, int axis,
                                                          const std::vector<float>& planes,
                                                          double lowest, double ambient) {
  const ColumnFrame f = columnFrame(whole, axis, kPad);
  DeflectionColumns d = f.d;
  const int along = d.axis;
  const std::size_t tiles = f.tiles();
  if (planes.size() != std::size_t(f.pd[along]) * tiles * 3)
    throw InvalidInput("column bounds: the planes' maxima do not match the volume's tiles");
  d.lowestIndex = ambient + lowest;
  // A layer of cells looks up the planes of its footprint along `along`.
  d.across.assign(std::size_t(d.layers) * tiles, 0.0f);
  d.along.assign(std::size_t(d.layers) * tiles, 0.0f);
  const std::size_t u = std::size_t(d.uv[0]), v = std::size_t(d.uv[1]), z = std::size_t(along);
  for (long l = 0; l < d.layers; ++l) {
    long lo, hi;
    layerFoot(whole, kPad, l, f.pd[along], lo, hi);
    for (std::size_t t = 0; t < tiles; ++t) {
      double m[3] = {0, 0, 0};
      for (long p = lo; p <= hi; ++p)
        for (std::size_t a = 0; a < 3; ++a)
          m[a] = std::max(m[a], double(planes[(std::size_t(p) * tiles + t) * 3 + a]));
      d.across[std::size_t(l) * tiles + t] =
          std::nextafter(float(std::hypot(m[u], m[v])), INFINITY);
      d.along[std::size_t(l) * tiles + t] = std::nextafter(float(m[z]), INFINITY);
    }
  }
  return d;
}

template <class Scalar> DeflectionColumns SplineMedium<Scalar>::deflectionColumns(int axis) const {
  double lowest = 0.0;
  const std::array<std::size_t, 3> lo{0, 0, 0},
      hi{padded_.dims[0], padded_.dims[1], padded_.dims[2]};
  const std::vector<float> planes = columnPlanes(grid_, axis, lo, hi, lowest);
  return columnsFromPlanes(grid_, axis, planes, lowest, ambient_);
}

template DeflectionColumns SplineMedium<float>::deflectionColumns(int) const;
template DeflectionColumns SplineMedium<double>::deflectionColumns(int) const;
template std::vector<float> SplineMedium<float>::columnPlanes(const UniformGrid&, int,
                                                              const std::array<std::size_t, 3>&,
                                                              const std::array<std::size_t, 3>&,
                                                              double&) const;
template std::vector<float> SplineMedium<double>::columnPlanes(const UniformGrid&, int,
                                                               const std::array<std::size_t, 3>&,
                                                               const std::array<std::size_t, 3>&,
                                                               double&) const;
template DeflectionColumns SplineMedium<float>::columnsFromPlanes(const UniformGrid&, int,
                                                                  const std::vector<float>&, double,
                                                                  double);
template DeflectionColumns SplineMedium<double>::columnsFromPlanes(const UniformGrid&, int,
                                                                   const std::vector<float>&,
                                                                   double, double);

} // namespace schlieren
