#include "schlieren/imager/SourceMap.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace schlieren {

std::vector<double> interpolateToPixels(const BeamMesh& mesh, const std::vector<double>& values,
                                        int channels, const PixelCentres& px) {
  const std::size_t k = std::size_t(channels);
  const std::size_t n = std::size_t(px.width) * std::size_t(px.height);
  std::vector<double> out(n * k, std::nan(""));
  std::vector<std::uint8_t> done(n, 0);
  // Barycentric weights may dip below 0 by round-off on a shared edge; the
  // first beam that takes the pixel keeps it.
  constexpr double kEdge = -1e-12;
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
    for (int j = j0; j <= j1; ++j) {
      const double dv = px.v0 + j * px.dv - va;
      for (int i = i0; i <= i1; ++i) {
        const std::size_t p = std::size_t(j) * std::size_t(px.width) + std::size_t(i);
        if (done[p]) continue;
        const double du = px.u0 + i * px.du - ua;
        const double wb = (du * vc - uc * dv) / det, wc = (ub * dv - du * vb) / det;
        const double wa = 1.0 - wb - wc;
        if (wa < kEdge || wb < kEdge || wc < kEdge) continue;
        done[p] = 1;
        for (std::size_t c = 0; c < k; ++c)
          out[p * k + c] =
              wa * values[q[0] * k + c] + wb * values[q[1] * k + c] + wc * values[q[2] * k + c];
      }
    }
  }
  return out;
}

} // namespace schlieren
