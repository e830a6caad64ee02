#include "schlieren/imager/SourceMap.h"
#include "schlieren/support/Point2.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace schlieren {

std::vector<double> interpolateLinearly(const BeamMesh& mesh, const std::vector<double>& values,
                                        int channels, const PixelCentres& px) {
  const std::size_t k = std::size_t(channels);
  const std::size_t n = std::size_t(px.width) * std::size_t(px.height);
  std::vector<double> out(n * k, std::nan(""));
  // Barycentric weights may dip below 0 by round-off on a shared edge. Of the
  // beams that hold a pixel, the one that holds it deepest inside (the
  // largest least weight) gives it its value, ties to the lower centroid
  // (v, then u): the choice does not depend on the beams' order, so a window
  // of the mesh interpolates its pixels as the whole mesh does.
  constexpr double kEdge = -1e-12;
  std::vector<double> depth(n, -HUGE_VAL);
  std::vector<Point2> key(n);
  for (const auto& q : mesh.triangles) {
    const double ua = mesh.u[q[0]], va = mesh.v[q[0]];
    const double ub = mesh.u[q[1]] - ua, vb = mesh.v[q[1]] - va;
    const double uc = mesh.u[q[2]] - ua, vc = mesh.v[q[2]] - va;
    const double det = ub * vc - uc * vb;
    if (!(std::fabs(det) > 0)) continue;
    const double umin = ua + std::min({0.0, ub, uc}), umax = ua + std::max({0.0, ub, uc});
    const double vmin = va + std::min({0.0, vb, vc}), vmax = va + std::max({0.0, vb, vc});
    const int i0 = std::max(0, int(std::ceil((umin - px.u0) / px.du - 1e-9)));
    const int i1 = std::min(px.width - 1, int(std::floor((umax - px.u0) / px.du + 1e-9)));
    const int j0 = std::max(0, int(std::ceil((vmin - px.v0) / px.dv - 1e-9)));
    const int j1 = std::min(px.height - 1, int(std::floor((vmax - px.v0) / px.dv + 1e-9)));
    const Point2 centroid{(mesh.u[q[0]] + mesh.u[q[1]] + mesh.u[q[2]]) / 3.0,
                          (mesh.v[q[0]] + mesh.v[q[1]] + mesh.v[q[2]]) / 3.0};
    for (int j = j0; j <= j1; ++j) {
      const double dv = px.v0 + j * px.dv - va;
      for (int i = i0; i <= i1; ++i) {
        const std::size_t p = std::size_t(j) * std::size_t(px.width) + std::size_t(i);
        const double du = px.u0 + i * px.du - ua;
        const double wb = (du * vc - uc * dv) / det, wc = (ub * dv - du * vb) / det;
        const double wa = 1.0 - wb - wc;
        const double least = std::min({wa, wb, wc});
        if (least < kEdge || least < depth[p]) continue;
        if (least == depth[p] &&
            (centroid.v > key[p].v || (centroid.v == key[p].v && centroid.u >= key[p].u)))
          continue;
        depth[p] = least;
        key[p] = centroid;
        for (std::size_t c = 0; c < k; ++c)
          out[p * k + c] =
              wa * values[q[0] * k + c] + wb * values[q[1] * k + c] + wc * values[q[2] * k + c];
      }
    }
  }
  return out;
}

namespace {

// Lagrange weights at `at` of the nodes x[0 .. 3].
void cubicWeights(const double* x, double at, double* w) {
  for (int a = 0; a < 4; ++a) {
    double p = 1;
    for (int b = 0; b < 4; ++b)
      if (b != a) p *= (at - x[b]) / (x[a] - x[b]);
    w[a] = p;
  }
}

// Lattice vertices that belong to a refined beam (one with a vertex that
// refinement added): the map changes there on a scale the lattice misses.
std::vector<std::uint8_t> refinedVertices(const BeamMesh& mesh, std::size_t latticeVertices) {
  std::vector<std::uint8_t> refined(latticeVertices, 0);
  for (const auto& q : mesh.triangles) {
    if (q[0] < latticeVertices && q[1] < latticeVertices && q[2] < latticeVertices) continue;
    for (std::uint32_t i : q)
      if (i < latticeVertices) refined[i] = 1;
  }
  return refined;
}

// The vertices strictly inside (lo, hi) of n sorted ones from x: [first,
// last]; first > last when there are none. Those on the edge are left out:
// whether their rays met the medium is a matter of round-off.
std::array<std::size_t, 2> inside(const double* x, std::size_t n, double lo, double hi) {
  const double tol = 1e-9 * (x[n - 1] - x[0]);
  const std::size_t first = std::size_t(std::upper_bound(x, x + n, lo + tol) - x);
  const std::size_t end = std::size_t(std::lower_bound(x, x + n, hi - tol) - x);
  return {first, end > 0 ? end - 1 : 0};
}

} // namespace

std::vector<double> interpolateToPixels(const BeamMesh& mesh, const std::vector<double>& values,
                                        int channels, const PixelCentres& px,
                                        const std::array<double, 4>& smooth) {
  std::vector<double> out = interpolateLinearly(mesh, values, channels, px);
  const BeamLattice& lat = mesh.lattice;
  if (lat.rows < 4 || lat.columns < 3 || mesh.vertexCount() < lat.vertices()) return out;
  const std::size_t k = std::size_t(channels), nc = lat.columns, rows = lat.rows;
  const std::vector<std::uint8_t> refined = refinedVertices(mesh, lat.vertices());
  const double u0 = mesh.u[0], du = (mesh.u[nc] - u0) / double(nc);
  std::vector<double> rowV(rows);
  std::vector<std::array<std::size_t, 2>> rowInside(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    rowV[r] = mesh.v[lat.rowStart(r)];
    rowInside[r] = inside(&mesh.u[lat.rowStart(r)], lat.rowLength(r), smooth[0], smooth[2]);
  }
  // The rows inside `smooth` and the stencils in the whole lattice's rows, so
  // that a window of it (from lat.firstRow) picks the whole mesh's stencils.
  const bool window = lat.wholeRows > 0;
  const std::size_t whole = window ? lat.wholeRows : rows, first = window ? lat.firstRow : 0;
  std::vector<double> wholeV(whole);
  for (std::size_t r = 0; r < whole; ++r)
    wholeV[r] = window ? lat.wholeRowV(r) : rowV[r];
  const std::array<std::size_t, 2> rowsInside = inside(wholeV.data(), whole, smooth[1], smooth[3]);
  if (rowsInside[0] > rowsInside[1] || rowsInside[1] - rowsInside[0] < 3) return out;
  const double dv = (wholeV[whole - 1] - wholeV[0]) / double(whole - 1);
  // The first of 4 consecutive nodes in [lo, hi] around interval `at`.
  auto stencil = [](double at, const std::array<std::size_t, 2>& range) {
    return std::size_t(std::clamp(std::floor(at) - 1.0, double(range[0]), double(range[1] - 3)));
  };
  std::vector<double> sum(k);
  for (int j = 0; j < px.height; ++j) {
    const double pv = px.v0 + j * px.dv;
    if (!(pv >= smooth[1] && pv <= smooth[3])) continue;
    const std::size_t w0 = stencil((pv - wholeV[0]) / dv, rowsInside);
    if (w0 < first || w0 + 4 > first + rows) continue; // its stencil lies beyond the window
    const std::size_t r0 = w0 - first;
    double wv[4];
    cubicWeights(&rowV[r0], pv, wv);
    for (int i = 0; i < px.width; ++i) {
      const double pu = px.u0 + i * px.du;
      if (!(pu >= smooth[0] && pu <= smooth[2])) continue;
      std::fill(sum.begin(), sum.end(), 0.0);
      bool full = true;
      for (std::size_t r = 0; r < 4 && full; ++r) {
        const std::size_t row = r0 + r; // even or odd as the whole lattice's (first is even)
        const std::array<std::size_t, 2>& in = rowInside[row];
        if (in[0] > in[1] || in[1] - in[0] < 3) {
          full = false;
          break;
        }
        // Even rows hold u0 + i du; the shifted ones u0, u0 + (i - 1/2) du, u1.
        const double at = (pu - u0) / du + (row % 2 ? 0.5 : 0.0);
        const std::size_t n0 = lat.rowStart(row) + stencil(at, in);
        double w[4];
        cubicWeights(&mesh.u[n0], pu, w);
        for (std::size_t a = 0; a < 4 && full; ++a) {
          const std::size_t vertex = n0 + a;
          full = !refined[vertex];
          for (std::size_t c = 0; c < k && full; ++c) {
            const double value = values[vertex * k + c];
            full = std::isfinite(value);
            sum[c] += wv[r] * w[a] * value;
          }
        }
      }
      if (!full) continue;
      const std::size_t p = std::size_t(j) * std::size_t(px.width) + std::size_t(i);
      for (std::size_t c = 0; c < k; ++c)
        out[p * k + c] = sum[c];
    }
  }
  return out;
}

} // namespace schlieren
