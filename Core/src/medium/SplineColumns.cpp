#include "schlieren/medium/SplineMedium.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>

namespace schlieren {

namespace {

// At most this many tiles a side (tiles of a cell or more): the bounds stay
// small beside the volume.
constexpr double kMostTiles = 96;

// The whole volume's tiles and layers (arrays left empty).
struct ColumnFrame {
  DeflectionColumns d;
  long pd[3]; // the whole's padded coefficients per axis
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
  for (int s = 0; s < 2; ++s) {
    const int a = d.uv[std::size_t(s)];
    const double cells = double(whole.dims[a] - 1) - 2 * lo;
    const double edge = std::max(1.0, std::ceil(cells / kMostTiles));
    d.tiles[std::size_t(s)] = std::max(1, int(std::ceil(cells / edge)));
    d.origin[std::size_t(s)] = first[a] + lo * whole.spacing[a];
    d.tileSize[std::size_t(s)] = edge * whole.spacing[a];
  }
  d.layers = std::max(1, int(std::ceil(double(whole.dims[along] - 1) - 2 * lo)));
  d.layerOrigin = first[along] + lo * whole.spacing[along];
  d.layerSize = whole.spacing[along];
  return f;
}

// Bernstein coefficients, in place, of a cell's uniform B-spline pieces along
// axis a of a block [x][y][z] (strides 16, 4, 1) with `size` taps along each
// axis: a cubic (4 taps) or a quadratic (3: a derivative's differences). The
// piece is a convex combination of them, and they lie closer together than
// the taps.
void toBernstein(double* b, const int size[3], int a) {
  const int st[3] = {16, 4, 1};
  const int o0 = a == 0 ? 1 : 0, o1 = a == 2 ? 1 : 2, s = st[a];
  for (int p = 0; p < size[o0]; ++p)
    for (int q = 0; q < size[o1]; ++q) {
      double* r = b + p * st[o0] + q * st[o1];
      if (size[a] == 4) {
        const double c0 = r[0], c1 = r[s], c2 = r[2 * s], c3 = r[3 * s];
        r[0] = (c0 + 4 * c1 + c2) / 6;
        r[s] = (2 * c1 + c2) / 3;
        r[2 * s] = (c1 + 2 * c2) / 3;
        r[3 * s] = (c1 + 4 * c2 + c3) / 6;
      } else {
        const double d0 = r[0], d1 = r[s], d2 = r[2 * s];
        r[0] = 0.5 * (d0 + d1);
        r[2 * s] = 0.5 * (d1 + d2);
      }
    }
}

// The whole's spline cells [b, b + 1] (index coordinates, b from `base`) per
// axis, and per cell the first and last tile ([0], [1]: along uv) and layer
// ([2]) it overlaps.
struct CellFrame {
  long base = 0, cells[3] = {0, 0, 0};
  std::vector<int> first[3], last[3];
};

CellFrame cellFrame(const UniformGrid& g, const DeflectionColumns& d) {
  CellFrame cf;
  const double lo = g.centering == Centering::Cell ? -0.5 : 0.0;
  cf.base = long(std::floor(lo));
  const int axes[3] = {d.uv[0], d.uv[1], d.axis}, counts[3] = {d.tiles[0], d.tiles[1], d.layers};
  for (int s = 0; s < 3; ++s) {
    const int a = axes[s];
    cf.cells[a] = long(std::ceil(double(g.dims[a] - 1) - lo)) - cf.base;
    const double e = s < 2 ? std::round(d.tileSize[std::size_t(s)] / g.spacing[a]) : 1.0;
    cf.first[s].assign(std::size_t(cf.cells[a]), counts[s]);
    cf.last[s].assign(std::size_t(cf.cells[a]), -1);
    for (long c = 0; c < cf.cells[a]; ++c) {
      const double c0 = double(cf.base + c);
      const int t0 = std::max(0, int(std::floor((c0 - lo) / e)) - 1);
      for (int t = t0; t < std::min(counts[s], t0 + 4); ++t)
        if (c0 < lo + (t + 1) * e && c0 + 1 > lo + t * e) {
          cf.first[s][std::size_t(c)] = std::min(cf.first[s][std::size_t(c)], t);
          cf.last[s][std::size_t(c)] = std::max(cf.last[s][std::size_t(c)], t);
        }
    }
  }
  return cf;
}

} // namespace

template <class Scalar>
std::vector<float> SplineMedium<Scalar>::columnPlanes(const UniformGrid& whole, int axis,
                                                      const std::array<std::size_t, 3>& lo,
                                                      const std::array<std::size_t, 3>& hi,
                                                      double& lowest) const {
  // A lookup in the spline's cell [b, b + 1]^3 (index coordinates) is a
  // polynomial of its 4 x 4 x 4 taps, b - 1 .. b + 2; its derivative along an
  // axis one of the taps' differences along it (or of the stored gradient's
  // taps). In Bernstein form that polynomial is a convex combination of its
  // coefficients, so their extremes bound |grad n| on the cell, component by
  // component, and their signed extremes bound it from either side. Each cell
  // is counted by the piece that owns its tap b.
  const ColumnFrame f = columnFrame(whole, axis, kPad);
  const DeflectionColumns& d = f.d;
  const CellFrame cf = cellFrame(whole, d);
  const int along = d.axis;
  const std::size_t tiles = f.tiles();
  // planes[(c * tiles + tile) * F]: the largest |grad n| across the axis and
  // (+ 1) along it of whole cell plane c (along `along`) within the tile, then
  // (+ 2 + 2 s, + 3 + 2 s) the largest dn/du_s and -dn/du_s, at least 0.
  constexpr std::size_t F = kColumnFields;
  std::vector<float> planes(std::size_t(f.pd[along]) * tiles * F, 0.0f);
  const long pd[3] = {long(padded_.dims[0]), long(padded_.dims[1]), long(padded_.dims[2])};
  const bool spline = method_ == GradientMethod::SplineDerivative;
  const std::size_t channels = spline ? 1 : 4;
  const std::size_t stride[3] = {padded_.stride(0), padded_.stride(1), padded_.stride(2)};
  double taps[4][64], b[64];
  for (long k = long(lo[2]); k < std::min(long(hi[2]), pd[2]); ++k)
    for (long j = long(lo[1]); j < std::min(long(hi[1]), pd[1]); ++j)
      for (long i = long(lo[0]); i < std::min(long(hi[0]), pd[0]); ++i) {
        const std::size_t q = padded_.index(std::size_t(i), std::size_t(j), std::size_t(k));
        lowest = std::min(lowest, double(coeff_[q * channels]));
        // The cell whose tap b this is, in the whole's cells.
        const long index[3] = {i, j, k}, w[3] = {i + shift_[0], j + shift_[1], k + shift_[2]};
        long cell[3];
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          cell[a] = w[a] - kPad - cf.base;
          inside = inside && cell[a] >= 0 && cell[a] < cf.cells[a] && index[a] >= 1 &&
                   index[a] + 2 < pd[a];
        }
        if (!inside) continue;
        const Scalar* base = coeff_.data() + (q - stride[0] - stride[1] - stride[2]) * channels;
        bool quiet = true;
        for (int z = 0; z < 4; ++z)
          for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x) {
              const Scalar* t = base + (std::size_t(z) * stride[2] + std::size_t(y) * stride[1] +
                                        std::size_t(x) * stride[0]) *
                                           channels;
              for (std::size_t c = 0; c < channels; ++c) {
                taps[c][(x * 4 + y) * 4 + z] = double(t[c]);
                quiet = quiet && (spline ? t[c] == base[0] : c == 0 || t[c] == Scalar(0));
              }
            }
        if (quiet) continue;
        double m[3], up[3], down[3];
        for (int a = 0; a < 3; ++a) {
          int size[3] = {4, 4, 4};
          if (spline) {
            // The derivative along a: the taps' differences along it.
            const int st = a == 0 ? 16 : a == 1 ? 4 : 1;
            size[a] = 3;
            for (int x = 0; x < size[0]; ++x)
              for (int y = 0; y < size[1]; ++y)
                for (int z = 0; z < size[2]; ++z) {
                  const int p = (x * 4 + y) * 4 + z;
                  b[p] = taps[0][p + st] - taps[0][p];
                }
          } else {
            std::copy(taps[1 + a], taps[1 + a] + 64, b);
          }
          for (int e = 0; e < 3; ++e)
            toBernstein(b, size, e);
          double rise = 0.0, fall = 0.0;
          for (int x = 0; x < size[0]; ++x)
            for (int y = 0; y < size[1]; ++y)
              for (int z = 0; z < size[2]; ++z) {
                rise = std::max(rise, b[(x * 4 + y) * 4 + z]);
                fall = std::max(fall, -b[(x * 4 + y) * 4 + z]);
              }
          const double scale = spline ? invh_[a] : 1.0;
          up[a] = rise * scale;
          down[a] = fall * scale;
          m[a] = std::max(rise, fall) * scale;
        }
        const float across = std::nextafter(float(std::hypot(m[d.uv[0]], m[d.uv[1]])), INFINITY);
        const float high = std::nextafter(float(m[along]), INFINITY);
        float sign[4];
        for (int s = 0; s < 2; ++s) {
          const int a = d.uv[std::size_t(s)];
          sign[2 * s] = up[a] > 0 ? std::nextafter(float(up[a]), INFINITY) : 0.0f;
          sign[2 * s + 1] = down[a] > 0 ? std::nextafter(float(down[a]), INFINITY) : 0.0f;
        }
        const long cu = cell[d.uv[0]], cv = cell[d.uv[1]], p = cell[along];
        for (int tv = cf.first[1][std::size_t(cv)]; tv <= cf.last[1][std::size_t(cv)]; ++tv)
          for (int tu = cf.first[0][std::size_t(cu)]; tu <= cf.last[0][std::size_t(cu)]; ++tu) {
            float* out = &planes[(std::size_t(p) * tiles +
                                  std::size_t(tv) * std::size_t(d.tiles[0]) + std::size_t(tu)) *
                                 F];
            out[0] = std::max(out[0], across);
            out[1] = std::max(out[1], high);
            for (int e = 0; e < 4; ++e)
              out[2 + e] = std::max(out[2 + e], sign[e]);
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
  const CellFrame cf = cellFrame(whole, d);
  const int along = d.axis;
  const std::size_t tiles = f.tiles();
  constexpr std::size_t F = kColumnFields;
  if (planes.size() != std::size_t(f.pd[along]) * tiles * F)
    throw InvalidInput("column bounds: the planes' maxima do not match the volume's tiles");
  d.lowestIndex = ambient + lowest;
  // A layer of cells takes the cell planes it overlaps along `along`.
  d.across.assign(std::size_t(d.layers) * tiles, 0.0f);
  d.along.assign(std::size_t(d.layers) * tiles, 0.0f);
  for (int s = 0; s < 2; ++s) {
    d.rise(s).assign(std::size_t(d.layers) * tiles, 0.0f);
    d.fall(s).assign(std::size_t(d.layers) * tiles, 0.0f);
  }
  std::vector<float>* out[F] = {&d.across,  &d.along,   &d.rise(0),
                                &d.fall(0), &d.rise(1), &d.fall(1)};
  for (long c = 0; c < cf.cells[along]; ++c)
    for (int l = cf.first[2][std::size_t(c)]; l <= cf.last[2][std::size_t(c)]; ++l)
      for (std::size_t t = 0; t < tiles; ++t) {
        const float* m = &planes[(std::size_t(c) * tiles + t) * F];
        const std::size_t q = std::size_t(l) * tiles + t;
        for (std::size_t e = 0; e < F; ++e)
          (*out[e])[q] = std::max((*out[e])[q], m[e]);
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
