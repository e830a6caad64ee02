// Deflection bounds of a curvilinear grid, column by column (DeflectionColumns.h).
//
// Why they hold. In a cell (the lookups with floor(xi) fixed), the spline's
// derivative along xi_a is a convex combination of its 4^3 taps' differences
// along a, for n (g_a = dn/dxi_a, |g_a| <= G_a) and for the map (the Jacobian's
// column J_a, within eps_a of the centre c_a of those differences' box), and
// the cell's image lies in the box of its coordinate taps. With C = (c_0 c_1
// c_2), rows r_a of C^-1 and J = C + E, grad n = J^-T g = (I + M)^-1 C^-T g with
// |M| = |E C^-1| <= sum_a eps_a |r_a| =: kappa; for kappa < 1,
//   |Q grad n| <= |Q C^-T g| + kappa / (1 - kappa) |C^-T g|,
//   |Q C^-T g|^2 <= sum_ab |Q r_a . Q r_b| G_a G_b,
// for Q the projection across the view axis (or along it, or none). Each
// cell's bounds go to every tile and layer its box meets; outside the grid n
// is ambient.
#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/support/Parallel.h"

#include <algorithm>
#include <cmath>

namespace schlieren {

namespace {

// At most this many tiles (and layers) a side, of about a cell each.
constexpr long kMostTiles = 96;

struct CellBound {
  float lo[3], hi[3];  // the cell's image's box
  float across, along; // |grad n| across the view axis and along it
};

// A cell's bounds from its 4^3 taps (4 channels each: x, y, z, n - ambient);
// false where n's taps are all equal (no gradient).
bool boundCell(const double* base, const std::size_t stride[3], int axis, double slack,
               CellBound& out) {
  const auto tap = [&](int a, int b, int c) {
    return base +
           (std::size_t(a) * stride[0] + std::size_t(b) * stride[1] + std::size_t(c) * stride[2]) *
               4;
  };
  double G[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 4; ++c)
      for (int b = 0; b < 4; ++b)
        for (int s = 0; s < 3; ++s) {
          int q[3];
          q[a] = s, q[(a + 1) % 3] = b, q[(a + 2) % 3] = c;
          const double* p = tap(q[0], q[1], q[2]);
          const std::size_t step = stride[a] * 4;
          G[a] = std::max(G[a], std::fabs(p[step + 3] - p[3]));
        }
  if (G[0] == 0 && G[1] == 0 && G[2] == 0) return false;
  // The Jacobian's columns: the box of the coordinate differences along each axis.
  double lo[3][3], hi[3][3], boxLo[3], boxHi[3];
  for (int a = 0; a < 3; ++a)
    for (int e = 0; e < 3; ++e)
      lo[a][e] = boxLo[e] = INFINITY, hi[a][e] = boxHi[e] = -INFINITY;
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b)
      for (int i = 0; i < 4; ++i) {
        const double* p = tap(i, b, c);
        for (int e = 0; e < 3; ++e) {
          boxLo[e] = std::min(boxLo[e], p[e]);
          boxHi[e] = std::max(boxHi[e], p[e]);
        }
        const int at[3] = {i, b, c};
        for (int a = 0; a < 3; ++a) {
          if (at[a] == 3) continue;
          const double* n = p + stride[a] * 4;
          for (int e = 0; e < 3; ++e) {
            lo[a][e] = std::min(lo[a][e], n[e] - p[e]);
            hi[a][e] = std::max(hi[a][e], n[e] - p[e]);
          }
        }
      }
  for (int e = 0; e < 3; ++e) {
    out.lo[e] = std::nextafter(float(boxLo[e] - slack), -INFINITY);
    out.hi[e] = std::nextafter(float(boxHi[e] + slack), INFINITY);
  }
  Vec3 col[3];
  double eps[3];
  for (int a = 0; a < 3; ++a) {
    col[a] = {0.5 * (lo[a][0] + hi[a][0]), 0.5 * (lo[a][1] + hi[a][1]),
              0.5 * (lo[a][2] + hi[a][2])};
    eps[a] = 0.5 * std::sqrt((hi[a][0] - lo[a][0]) * (hi[a][0] - lo[a][0]) +
                             (hi[a][1] - lo[a][1]) * (hi[a][1] - lo[a][1]) +
                             (hi[a][2] - lo[a][2]) * (hi[a][2] - lo[a][2]));
  }
  const double det = dot(col[0], cross(col[1], col[2]));
  out.across = out.along = INFINITY;
  if (!(det > 0)) return true;
  const Vec3 r[3] = {cross(col[1], col[2]) * (1 / det), cross(col[2], col[0]) * (1 / det),
                     cross(col[0], col[1]) * (1 / det)};
  const double kappa = eps[0] * length(r[0]) + eps[1] * length(r[1]) + eps[2] * length(r[2]);
  if (!(kappa < 1)) return true;
  double full = 0, across = 0, along = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      const double gg = G[a] * G[b], z = r[a][axis] * r[b][axis];
      full += std::fabs(dot(r[a], r[b])) * gg;
      along += std::fabs(z) * gg;
      across += std::fabs(dot(r[a], r[b]) - z) * gg;
    }
  const double rest = kappa / (1 - kappa) * std::sqrt(full);
  out.across = std::nextafter(float(std::sqrt(across) + rest), INFINITY);
  out.along = std::nextafter(float(std::sqrt(along) + rest), INFINITY);
  return true;
}

} // namespace

DeflectionColumns CurvilinearMedium::deflectionColumns(int axis) const {
  std::array<long, 3> lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[std::size_t(a)] = off_[std::size_t(a)] == 0 ? -1 : off_[std::size_t(a)];
    hi[std::size_t(a)] = off_[std::size_t(a)] + dims_[std::size_t(a)] == whole_[std::size_t(a)]
                             ? whole_[std::size_t(a)]
                             : off_[std::size_t(a)] + dims_[std::size_t(a)] - 1;
  }
  return deflectionColumns(axis, lo, hi);
}

DeflectionColumns CurvilinearMedium::deflectionColumns(int axis, const std::array<long, 3>& cellLo,
                                                       const std::array<long, 3>& cellHi) const {
  DeflectionColumns d;
  d.axis = std::min(std::max(axis, 0), 2);
  d.uv = {(d.axis + 1) % 3, (d.axis + 2) % 3};
  // Tiles and layers of about a cell, over the whole grid's bounding box.
  const Vec3 ext = frame_.hi - frame_.lo;
  const double cells = double(whole_[0] - 1) * double(whole_[1] - 1) * double(whole_[2] - 1);
  const double edge = std::cbrt(ext.x * ext.y * ext.z / cells);
  long count[3];
  for (int a = 0; a < 3; ++a)
    count[a] = std::clamp(long(std::ceil(ext[a] / edge)), 1L, kMostTiles);
  for (int s = 0; s < 2; ++s) {
    const int a = d.uv[std::size_t(s)];
    d.tiles[std::size_t(s)] = int(count[a]);
    d.origin[std::size_t(s)] = frame_.lo[a];
    d.tileSize[std::size_t(s)] = ext[a] / double(count[a]);
  }
  d.layers = int(count[d.axis]);
  d.layerOrigin = frame_.lo[d.axis];
  d.layerSize = ext[d.axis] / double(count[d.axis]);
  // The cells asked for, in this grid's padded indices of their first taps
  // (cell c's are c + 1 .. c + 4); cells -1 .. N - 1 of the whole are all of it.
  long c0[3], c1[3];
  for (int a = 0; a < 3; ++a) {
    c0[a] = std::max(cellLo[std::size_t(a)] - off_[std::size_t(a)], -1L) + 1;
    c1[a] =
        std::min(cellHi[std::size_t(a)] - off_[std::size_t(a)], long(dims_[std::size_t(a)])) + 1;
    c1[a] = std::max(c1[a], c0[a]);
  }
  double lowest = 0; // outside the grid n is ambient
  for (long k = c0[2]; k < c1[2] + 3; ++k)
    for (long j = c0[1]; j < c1[1] + 3; ++j)
      for (long i = c0[0]; i < c1[0] + 3; ++i)
        if (c1[0] > c0[0] && c1[1] > c0[1] && c1[2] > c0[2])
          lowest = std::min(
              lowest,
              coeff_[padded_.index(std::size_t(i), std::size_t(j), std::size_t(k)) * kChannels +
                     3]);
  d.lowestIndex = ambient_ + lowest;
  const std::size_t tiles = std::size_t(d.tiles[0]) * std::size_t(d.tiles[1]);
  d.across.assign(std::size_t(d.layers) * tiles, 0.0f);
  d.along.assign(std::size_t(d.layers) * tiles, 0.0f);
  // Cells -1 .. N - 1 per axis: lookups clamped onto a face may floor to -1.
  // Their first taps are the padded coefficients (i + 1, j + 1, k + 1).
  const std::size_t stride[3] = {padded_.stride(0), padded_.stride(1), padded_.stride(2)};
  const long n[3] = {c1[0] - c0[0], c1[1] - c0[1], c1[2] - c0[2]};
  const double slack = tolerance_;
  const auto tileOf = [&](double x, double origin, double size, int last) {
    return std::clamp(int(std::floor((x - origin) / size)), 0, last - 1);
  };
  std::vector<CellBound> slab;
  std::vector<std::uint8_t> loud;
  for (long k = 0; k < n[2]; ++k) {
    const std::size_t rows = std::size_t(n[0]) * std::size_t(n[1]);
    slab.resize(rows);
    loud.assign(rows, 0);
    parallelFor({0, std::size_t(n[1]), 4}, ExecutionSettings{},
                [&](std::size_t j0, std::size_t j1) {
                  for (std::size_t j = j0; j < j1; ++j)
                    for (std::size_t i = 0; i < std::size_t(n[0]); ++i) {
                      const double* base = coeff_.data() + padded_.index(i + std::size_t(c0[0]),
                                                                         j + std::size_t(c0[1]),
                                                                         std::size_t(k + c0[2])) *
                                                               kChannels;
                      const std::size_t q = j * std::size_t(n[0]) + i;
                      loud[q] = boundCell(base, stride, d.axis, slack, slab[q]);
                    }
                });
    for (std::size_t q = 0; q < rows; ++q) {
      if (!loud[q]) continue;
      const CellBound& c = slab[q];
      const int u = d.uv[0], v = d.uv[1], z = d.axis;
      const int u0 = tileOf(c.lo[u], d.origin[0], d.tileSize[0], d.tiles[0]),
                u1 = tileOf(c.hi[u], d.origin[0], d.tileSize[0], d.tiles[0]),
                v0 = tileOf(c.lo[v], d.origin[1], d.tileSize[1], d.tiles[1]),
                v1 = tileOf(c.hi[v], d.origin[1], d.tileSize[1], d.tiles[1]),
                l0 = tileOf(c.lo[z], d.layerOrigin, d.layerSize, d.layers),
                l1 = tileOf(c.hi[z], d.layerOrigin, d.layerSize, d.layers);
      for (int l = l0; l <= l1; ++l)
        for (int tv = v0; tv <= v1; ++tv)
          for (int tu = u0; tu <= u1; ++tu) {
            const std::size_t t = d.index(l, tu, tv);
            d.across[t] = std::max(d.across[t], c.across);
            d.along[t] = std::max(d.along[t], c.along);
          }
    }
  }
  return d;
}

double CurvilinearMedium::deflectionBound(int axis) const {
  return boundOf(deflectionColumns(axis));
}

double CurvilinearMedium::boundOf(const DeflectionColumns& d) {
  // Per layer, the largest gradient of any tile: a path crossing the bounds
  // once along `axis` meets each layer once.
  if (!(d.lowestIndex > 0)) return INFINITY;
  const std::size_t tiles = std::size_t(d.tiles[0]) * std::size_t(d.tiles[1]);
  double integral = 0;
  for (int l = 0; l < d.layers; ++l) {
    double most = 0;
    for (std::size_t t = std::size_t(l) * tiles; t < std::size_t(l + 1) * tiles; ++t)
      most = std::max(most, std::hypot(double(d.across[t]), double(d.along[t])));
    integral += most * d.layerSize;
  }
  return integral / d.lowestIndex;
}

} // namespace schlieren
