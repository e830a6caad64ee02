#include "schlieren/beams/BeamMesh.h"

#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace schlieren {

double BeamMesh::area(std::size_t t) const {
  const auto& q = triangles[t];
  return 0.5 *
         ((u[q[1]] - u[q[0]]) * (v[q[2]] - v[q[0]]) - (u[q[2]] - u[q[0]]) * (v[q[1]] - v[q[0]]));
}

double BeamMeshSize::vertices() const {
  const double even = std::ceil(0.5 * rows), odd = rows - even;
  return even * (columns + 1) + odd * (columns + 2);
}

BeamMeshSize beamMeshSize(double u0, double v0, double u1, double v1, double edge) {
  if (!(std::isfinite(u0) && std::isfinite(v0) && std::isfinite(u1) && std::isfinite(v1)) ||
      !(u1 - u0 > 0) || !(v1 - v0 > 0) || !std::isfinite(u1 - u0) || !std::isfinite(v1 - v0)) {
    std::ostringstream s;
    s << "beam aperture [" << u0 << ", " << u1 << "] x [" << v0 << ", " << v1
      << "] is empty or not finite";
    throw InvalidInput(s.str());
  }
  if (!std::isfinite(edge) || !(edge > 0.0))
    throw InvalidInput("beam mesh edge length must be finite and positive");
  // Row spacing as close to sqrt(3)/2 of the actual column spacing as the
  // rectangle allows, so the beams stay near-equilateral.
  BeamMeshSize size;
  size.columns = std::max(1.0, std::ceil((u1 - u0) / edge));
  size.rows =
      std::max(1.0, std::round((v1 - v0) / ((u1 - u0) / size.columns * std::sqrt(3.0) / 2.0))) +
      1.0;
  return size;
}

BeamMesh makeBeamMesh(double u0, double v0, double u1, double v1, double edge) {
  BeamMesh m;
  layBeamMesh(u0, v0, u1, v1, edge, nullptr, m);
  return m;
}

bool layBeamMesh(double u0, double v0, double u1, double v1, double edge,
                 ProgressObserver* progress, BeamMesh& m, std::array<std::size_t, 2> window) {
  const BeamMeshSize size = beamMeshSize(u0, v0, u1, v1, edge);
  const double cols = size.columns, rows = size.rows;
  if (cols * rows > double(1u << 31)) {
    std::ostringstream s;
    s << "beam mesh of " << cols << " x " << rows
      << " vertices is too large (ImageResolution, BeamSubdivision and ImageWindow set its size)";
    throw InvalidInput(s.str());
  }
  const std::size_t nc = std::size_t(cols), whole = std::size_t(rows);
  const double du = (u1 - u0) / double(nc);
  const std::size_t first = std::min(window[0], whole), last = std::min(window[1], whole);
  if (first % 2 || last < first)
    throw InvalidInput("a beam lattice's window must start on an even row and not end before it");
  const std::size_t nr = last - first;

  m = BeamMesh{};
  m.lattice = {nc, nr, first, whole, v0, v1};
  std::size_t nextPoll = kBeamMeshPoll;
  auto goOn = [&](std::size_t laid) {
    if (!progress || laid < nextPoll) return true;
    nextPoll = laid + kBeamMeshPoll;
    return progress->report(0.0);
  };
  m.u.reserve(std::size_t(size.vertices()));
  m.v.reserve(std::size_t(size.vertices()));
  std::vector<std::uint32_t> rowStart(nr + 1);
  for (std::size_t j = 0; j < nr; ++j) {
    rowStart[j] = std::uint32_t(m.u.size());
    const double vj = latticeRowV(v0, v1, whole, first + j);
    // Even rows hold u0 + i du, i <= nc; the shifted ones are closed by
    // vertices on both sides.
    const bool shifted = j % 2 == 1;
    const std::size_t count = shifted ? nc + 2 : nc + 1;
    for (std::size_t i = 0; i < count; ++i) {
      if (!goOn(m.u.size())) return false;
      m.u.push_back(i + 1 == count ? u1
                    : shifted      ? (i == 0 ? u0 : u0 + (double(i) - 0.5) * du)
                                   : u0 + double(i) * du);
      m.v.push_back(vj);
    }
  }
  rowStart[nr] = std::uint32_t(m.u.size());
  m.triangles.reserve(std::size_t(size.triangles()));
  nextPoll = kBeamMeshPoll;
  // Zip each pair of rows: always advance along the row whose next vertex lies
  // further left, which gives a valid strip for any two sorted rows; on a tie
  // (the rows' last vertices) advance the row that lags behind, for fat beams.
  for (std::size_t j = 0; j + 1 < nr; ++j) {
    std::uint32_t a = rowStart[j], b = rowStart[j + 1];
    const std::uint32_t aEnd = rowStart[j + 1] - 1, bEnd = rowStart[j + 2] - 1;
    while (a < aEnd || b < bEnd) {
      if (!goOn(m.triangles.size())) return false;
      const bool advanceA =
          b == bEnd ||
          (a < aEnd && (m.u[a + 1] < m.u[b + 1] || (m.u[a + 1] == m.u[b + 1] && m.u[a] <= m.u[b])));
      if (advanceA) {
        m.triangles.push_back({a, a + 1, b});
        ++a;
      } else {
        m.triangles.push_back({a, b + 1, b});
        ++b;
      }
    }
  }
  return true;
}

} // namespace schlieren
