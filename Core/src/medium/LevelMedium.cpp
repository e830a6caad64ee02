#include "schlieren/medium/LevelMedium.h"

#include "schlieren/medium/Ambient.h"
#include "schlieren/medium/BSpline.h"
#include "schlieren/medium/QuietBricks.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

namespace schlieren {

namespace {

std::string boxText(int level, std::size_t k, const LevelBox& b) {
  std::ostringstream s;
  s << "level " << level << " box " << k << " (cells " << b.lo[0] << " " << b.lo[1] << " "
    << b.lo[2] << " .. " << b.lo[0] + b.cells[0] - 1 << " " << b.lo[1] + b.cells[1] - 1 << " "
    << b.lo[2] + b.cells[2] - 1 << ")";
  return s.str();
}

// Cells two boxes [lo, lo + cells) share.
double overlap(const std::array<long, 3>& alo, const std::array<long, 3>& ahi,
               const std::array<long, 3>& blo, const std::array<long, 3>& bhi) {
  double v = 1;
  for (int a = 0; a < 3; ++a)
    v *= double(std::max(0L, std::min(ahi[std::size_t(a)], bhi[std::size_t(a)]) -
                                 std::max(alo[std::size_t(a)], blo[std::size_t(a)])));
  return v;
}

std::array<long, 3> lowOf(const LevelBox& b) {
  return {b.lo[0], b.lo[1], b.lo[2]};
}
std::array<long, 3> highOf(const LevelBox& b) {
  return {long(b.lo[0]) + b.cells[0], long(b.lo[1]) + b.cells[1], long(b.lo[2]) + b.cells[2]};
}

} // namespace

// Each axis's B-spline weights (value and derivative, index units).
struct LevelMedium::Taps {
  long i[3]; // floor(u): taps i - 1 .. i + 2
  double w[3][4], d[3][4];
  explicit Taps(const Vec3& u) {
    for (int a = 0; a < 3; ++a) {
      i[a] = long(std::floor(u[a]));
      const double t = u[a] - double(i[a]);
      bsplineWeights(t, w[a]);
      bsplineDerivativeWeights(t, d[a]);
    }
  }
};

Vec3 LevelHierarchy::spacing(int level) const {
  const double s = std::pow(double(ratio), double(level));
  return {spacing0.x / s, spacing0.y / s, spacing0.z / s};
}

double LevelHierarchy::samples() const {
  double s = 0;
  for (const auto& lv : levels)
    for (const LevelBox& b : lv)
      s += double(b.cells[0]) * double(b.cells[1]) * double(b.cells[2]);
  return s;
}

void LevelHierarchy::validate() const {
  if (!(ratio >= 2 && ratio <= 16))
    throw InvalidInput("the levels' refinement ratio is " + std::to_string(ratio) +
                       ": it must be an integer of 2 .. 16");
  for (int a = 0; a < 3; ++a) {
    if (!(std::isfinite(spacing0[a]) && spacing0[a] > 0 && std::isfinite(origin[a])))
      throw InvalidInput("level 0's spacing must be finite and > 0 and its origin finite");
    if (cells0[std::size_t(a)] < 4)
      throw InvalidInput("level 0 spans " + std::to_string(cells0[std::size_t(a)]) +
                         " cells along axis " + std::to_string(a) +
                         ": the splines need at least 4");
  }
  if (levels.empty() || levels[0].empty())
    throw InvalidInput("the hierarchy has no level 0 boxes: give level 0 over the whole domain");
  const bool piece = isPiece();
  for (int a = 0; a < 3 && piece; ++a)
    if (!(regionLo[std::size_t(a)] >= 0 && regionLo[std::size_t(a)] < regionHi[std::size_t(a)] &&
          regionHi[std::size_t(a)] <= cells0[std::size_t(a)]))
      throw InvalidInput("the levels' region spans level-0 cells " +
                         std::to_string(regionLo[std::size_t(a)]) + " .. " +
                         std::to_string(regionHi[std::size_t(a)] - 1) + " along axis " +
                         std::to_string(a) + ", outside the domain's 0 .. " +
                         std::to_string(cells0[std::size_t(a)] - 1) +
                         ": cut the piece from the whole (cutLevels)");
  for (int a = 0; a < 3 && piece; ++a)
    if (!(ownedLo[std::size_t(a)] >= regionLo[std::size_t(a)] &&
          ownedLo[std::size_t(a)] < ownedHi[std::size_t(a)] &&
          ownedHi[std::size_t(a)] <= regionHi[std::size_t(a)]))
      throw InvalidInput("the piece owns level-0 cells " + std::to_string(ownedLo[std::size_t(a)]) +
                         " .. " + std::to_string(ownedHi[std::size_t(a)] - 1) + " along axis " +
                         std::to_string(a) + ", not within its region's " +
                         std::to_string(regionLo[std::size_t(a)]) + " .. " +
                         std::to_string(regionHi[std::size_t(a)] - 1) +
                         ": cut the piece from the whole (cutLevels)");
  if (piece && layout.size() != levels.size())
    throw InvalidInput("the piece holds the whole's boxes of " + std::to_string(layout.size()) +
                       " levels for its " + std::to_string(levels.size()) +
                       ": cut the piece from the whole (cutLevels)");
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const double scale = std::pow(double(ratio), double(l));
    // The region in level l's cells: the domain, or the piece's.
    std::array<long, 3> dom0, dom;
    for (int a = 0; a < 3; ++a) {
      const std::size_t s = std::size_t(a);
      dom0[s] = piece ? long(regionLo[s] * scale) : 0;
      dom[s] = long((piece ? regionHi[s] : cells0[s]) * scale);
    }
    double cells = 0;
    for (std::size_t k = 0; k < levels[l].size(); ++k) {
      const LevelBox& b = levels[l][k];
      const auto lo = lowOf(b), hi = highOf(b);
      for (int a = 0; a < 3; ++a)
        if (b.cells[std::size_t(a)] < 1 || lo[std::size_t(a)] < dom0[std::size_t(a)] ||
            hi[std::size_t(a)] > dom[std::size_t(a)])
          throw InvalidInput(
              boxText(int(l), k, b) + " lies outside level " + std::to_string(l) + "'s " +
              (piece ? "region" : "domain") + " of " + std::to_string(dom[0] - dom0[0]) + " x " +
              std::to_string(dom[1] - dom0[1]) + " x " + std::to_string(dom[2] - dom0[2]) +
              " cells: place it inside, or give level 0 the whole domain");
      const double count = overlap(lo, hi, lo, hi);
      if (double(b.n.size()) != count)
        throw InvalidInput(boxText(int(l), k, b) + " has " + std::to_string(b.n.size()) +
                           " values of n for " + std::to_string(long(count)) +
                           " cells: give one per cell, x fastest");
      for (std::size_t i = 0; i < b.n.size(); ++i)
        if (!(std::isfinite(b.n[i]) && b.n[i] > 0))
          throw InvalidInput(boxText(int(l), k, b) + ": n at its value " + std::to_string(i) +
                             " is " + std::to_string(b.n[i]) +
                             "; the refractive index must be finite and > 0");
      for (std::size_t j = 0; j < k; ++j)
        if (overlap(lo, hi, lowOf(levels[l][j]), highOf(levels[l][j])) > 0)
          throw InvalidInput(boxText(int(l), k, b) + " overlaps box " + std::to_string(j) +
                             " of its level: a level's boxes must be disjoint");
      if (l > 0) {
        // Nested: the coarser cells under it are all coarser data.
        std::array<long, 3> clo, chi;
        for (int a = 0; a < 3; ++a) {
          clo[std::size_t(a)] = lo[std::size_t(a)] / ratio;
          chi[std::size_t(a)] = (hi[std::size_t(a)] + ratio - 1) / ratio;
        }
        double under = 0;
        for (const LevelBox& c : levels[l - 1])
          under += overlap(clo, chi, lowOf(c), highOf(c));
        if (under < overlap(clo, chi, clo, chi))
          throw InvalidInput(boxText(int(l), k, b) + " does not nest in level " +
                             std::to_string(l - 1) + "'s boxes: extend level " +
                             std::to_string(l - 1) + " under it or shrink the box");
      }
      cells += count;
    }
    if (l == 0 && cells != overlap(dom0, dom, dom0, dom))
      throw InvalidInput("level 0's boxes hold " + std::to_string(long(cells)) +
                         " cells, not the " + (piece ? "region's " : "domain's ") +
                         std::to_string(long(overlap(dom0, dom, dom0, dom))) +
                         ": level 0 must tile the " + (piece ? "region" : "domain (cells0)"));
  }
}

bool LevelHierarchy::isPiece() const {
  return regionHi[0] != 0 || regionHi[1] != 0 || regionHi[2] != 0;
}

LevelMedium::LevelMedium(const LevelHierarchy& h, double ambientIndex) : faceEnd_(h.faces) {
  h.validate();
  const bool piece = h.isPiece();
  if (piece && std::isnan(ambientIndex))
    throw InvalidInput("a piece of the levels (cutLevels) takes the whole's ambient index: merge "
                       "the pieces' levelFaceSum and give it");
  ratio_ = h.ratio;
  origin_ = h.origin;
  cells0_ = {h.cells0[0], h.cells0[1], h.cells0[2]};
  for (std::size_t a = 0; a < 3; ++a) {
    regionLo_[a] = piece ? h.regionLo[a] : 0;
    regionHi_[a] = piece ? h.regionHi[a] : h.cells0[a];
    ownedLo_[a] = piece ? h.ownedLo[a] : 0;
    ownedHi_[a] = piece ? h.ownedHi[a] : h.cells0[a];
  }
  whole_ = {h.origin,
            {h.origin.x + h.cells0[0] * h.spacing0.x, h.origin.y + h.cells0[1] * h.spacing0.y,
             h.origin.z + h.cells0[2] * h.spacing0.z}};
  box_ = {{h.origin.x + double(regionLo_[0]) * h.spacing0.x,
           h.origin.y + double(regionLo_[1]) * h.spacing0.y,
           h.origin.z + double(regionLo_[2]) * h.spacing0.z},
          {h.origin.x + double(regionHi_[0]) * h.spacing0.x,
           h.origin.y + double(regionHi_[1]) * h.spacing0.y,
           h.origin.z + double(regionHi_[2]) * h.spacing0.z}};
  // Level 0 as one volume over the region: its boundary mean is the ambient
  // index (the whole's).
  const std::array<long, 3> span{regionHi_[0] - regionLo_[0], regionHi_[1] - regionLo_[1],
                                 regionHi_[2] - regionLo_[2]};
  std::vector<double> n0(std::size_t(span[0] * span[1] * span[2]));
  for (const LevelBox& b : h.levels[0]) {
    std::size_t q = 0;
    for (long k = 0; k < b.cells[2]; ++k)
      for (long j = 0; j < b.cells[1]; ++j)
        for (long i = 0; i < b.cells[0]; ++i)
          n0[std::size_t(((b.lo[2] + k - regionLo_[2]) * span[1] + b.lo[1] + j - regionLo_[1]) *
                             span[0] +
                         b.lo[0] + i - regionLo_[0])] = b.n[q++];
  }
  ambient_ = std::isnan(ambientIndex) ? boundaryMeanIndex(n0.data(), h.cells0) : ambientIndex;
  levels_.resize(h.levels.size());
  residual_.assign(h.levels.size(), 0.0);
  for (std::size_t l = 0; l < h.levels.size(); ++l) {
    const Vec3 s = h.spacing(int(l));
    levels_[l].h = s;
    levels_[l].invh = {1 / s.x, 1 / s.y, 1 / s.z};
  }
  {
    for (double& v : n0)
      v -= ambient_;
    // A cut is no data edge: its lines end exact for cubics, past every
    // lookup of the owned cells (kLevelCoefficientCells).
    std::array<LineEnd, 3> lo, hi;
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = regionLo_[a] == 0 ? faceEnd_ : LineEnd::ExactCubic;
      hi[a] = regionHi_[a] == cells0_[a] ? faceEnd_ : LineEnd::ExactCubic;
    }
    Patch p;
    p.first = {regionLo_[0] - 2, regionLo_[1] - 2, regionLo_[2] - 2};
    p.dims = {span[0] + 4, span[1] + 4, span[2] + 4};
    const std::vector<double> c = exactCubicVolume(n0, span, lo, hi);
    p.coeff.assign(c.begin(), c.end());
    p.lo = {regionLo_[0] - 1, regionLo_[1] - 1, regionLo_[2] - 1};
    p.hi = {regionHi_[0], regionHi_[1], regionHi_[2]};
    levels_[0].patches.push_back(std::move(p));
  }
  for (int l = 1; l < int(h.levels.size()); ++l)
    buildLevel(l, h);
  markStepLevels();
  markQuietCells();
}

Lattice LevelMedium::regionCells() const {
  return {std::size_t(regionHi_[0] - regionLo_[0]), std::size_t(regionHi_[1] - regionLo_[1]),
          std::size_t(regionHi_[2] - regionLo_[2])};
}

bool LevelMedium::ownsKnot(int level, const std::array<long, 3>& knot) const {
  // Knot K of level l is the centre of its cell K, in level-0 cell floor(K / per).
  const long per = std::lround(std::pow(double(ratio_), double(level)));
  for (std::size_t a = 0; a < 3; ++a) {
    const long k = knot[a];
    const long cell = std::clamp(k >= 0 ? k / per : -((-k + per - 1) / per), 0L, cells0_[a] - 1);
    if (cell < ownedLo_[a] || cell >= ownedHi_[a]) return false;
  }
  return true;
}

void LevelMedium::setResiduals(const std::vector<double>& r) {
  if (r.size() != residual_.size())
    throw InvalidInput("the levels' residuals number " + std::to_string(r.size()) + " for " +
                       std::to_string(residual_.size()) +
                       " levels: give the pieces' maxima, one a level");
  residual_ = r;
}

template <class T, class Merge>
void LevelMedium::spreadOntoCells(int l, const Patch& p, const std::vector<T>& v,
                                  std::vector<T>& cells, Merge merge) const {
  // A point of level-0 cell c has level-l knot coordinates u in [c per -
  // 1/2, (c + 1) per - 1/2]: its taps are knots c per - 2 .. (c + 1) per + 1,
  // so knot K is tapped from cells ceil((K - 1) / per) - 1 .. floor((K + 2) /
  // per). Axis by axis (a max or an or is separable), over the cells the
  // patch reaches.
  const auto floorDiv = [](long a, long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
  const long per = std::lround(std::pow(double(ratio_), double(l)));
  std::array<std::vector<long>, 3> lo, hi;
  std::array<long, 3> first, n, d = p.dims;
  for (std::size_t a = 0; a < 3; ++a) {
    lo[a].resize(std::size_t(d[a]));
    hi[a].resize(std::size_t(d[a]));
    long c0 = regionHi_[a], c1 = regionLo_[a] - 1;
    for (long i = 0; i < d[a]; ++i) {
      const long knot = p.first[a] + i;
      lo[a][std::size_t(i)] = std::max(regionLo_[a], floorDiv(knot - 2 + per, per) - 1);
      hi[a][std::size_t(i)] = std::min(regionHi_[a] - 1, floorDiv(knot + 2, per));
      if (lo[a][std::size_t(i)] <= hi[a][std::size_t(i)])
        c0 = std::min(c0, lo[a][std::size_t(i)]), c1 = std::max(c1, hi[a][std::size_t(i)]);
    }
    if (c1 < c0) return;
    first[a] = c0;
    n[a] = c1 - c0 + 1;
  }
  std::vector<T> x(std::size_t(n[0] * d[1] * d[2]), T{});
  for (long k = 0; k < d[2]; ++k)
    for (long j = 0; j < d[1]; ++j)
      for (long i = 0; i < d[0]; ++i)
        for (long c = lo[0][std::size_t(i)]; c <= hi[0][std::size_t(i)]; ++c)
          merge(x[std::size_t((k * d[1] + j) * n[0] + c - first[0])],
                v[std::size_t((k * d[1] + j) * d[0] + i)]);
  std::vector<T> xy(std::size_t(n[0] * n[1] * d[2]), T{});
  for (long k = 0; k < d[2]; ++k)
    for (long j = 0; j < d[1]; ++j)
      for (long c = lo[1][std::size_t(j)]; c <= hi[1][std::size_t(j)]; ++c)
        for (long i = 0; i < n[0]; ++i)
          merge(xy[std::size_t((k * n[1] + c - first[1]) * n[0] + i)],
                x[std::size_t((k * d[1] + j) * n[0] + i)]);
  const Lattice all = regionCells();
  for (long k = 0; k < d[2]; ++k)
    for (long c = lo[2][std::size_t(k)]; c <= hi[2][std::size_t(k)]; ++c)
      for (long j = 0; j < n[1]; ++j)
        for (long i = 0; i < n[0]; ++i)
          merge(cells[all.index(std::size_t(i + first[0] - regionLo_[0]),
                                std::size_t(j + first[1] - regionLo_[1]),
                                std::size_t(c - regionLo_[2]))],
                xy[std::size_t((k * n[1] + j) * n[0] + i)]);
}

void LevelMedium::markQuietCells() {
  const Lattice cells = regionCells();
  std::vector<std::uint8_t> loud(cells.count(), 0), v;
  for (std::size_t l = 0; l < levels_.size(); ++l)
    for (const Patch& p : levels_[l].patches) {
      v.resize(p.coeff.size());
      for (std::size_t q = 0; q < v.size(); ++q)
        v[q] = std::fabs(double(p.coeff[q])) > kQuietTolerance;
      spreadOntoCells(int(l), p, v, loud, [](std::uint8_t& a, std::uint8_t b) { a |= b; });
    }
  quiet_.resize(cells.count());
  for (std::size_t q = 0; q < cells.count(); ++q)
    quiet_[q] = !loud[q];
  // Nothing to skip: the trace then walks no cells.
  if (std::find(quiet_.begin(), quiet_.end(), 1) == quiet_.end()) quiet_.clear();
}

DeflectionColumns LevelMedium::deflectionColumns(int axis) const {
  // Per level-0 cell, a bound on |dn/dx_a| there: the largest tap difference
  // over the spacing of any level a lookup there taps (a blend is a convex
  // combination of its levels' gradients), plus each tapped level's blend
  // term, its residual times |grad w| (as deflectionBound). Tiles of at most
  // kMostTiles a side of level-0 cells, a layer per level-0 cell.
  constexpr long kMostTiles = 96;
  const Lattice cells = regionCells();
  struct Bound {
    float g[3];
    std::uint32_t levels; // those with a blend term, a bit each
  };
  const auto merge = [](Bound& a, const Bound& b) {
    for (int k = 0; k < 3; ++k)
      a.g[k] = std::max(a.g[k], b.g[k]);
    a.levels |= b.levels;
  };
  std::vector<Bound> g(cells.count(), Bound{}), v;
  double lowest = 0;
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    const Level& lv = levels_[l];
    const std::uint32_t bit = residual_[l] > 0 ? 1u << std::min(l, std::size_t(31)) : 0u;
    for (const Patch& p : lv.patches) {
      v.resize(p.coeff.size());
      const long stride[3] = {1, p.dims[0], p.dims[0] * p.dims[1]};
      for (long k = 0; k < p.dims[2]; ++k)
        for (long j = 0; j < p.dims[1]; ++j)
          for (long i = 0; i < p.dims[0]; ++i) {
            const long idx[3] = {i, j, k};
            const std::size_t q = std::size_t((k * p.dims[1] + j) * p.dims[0] + i);
            const double c = double(p.coeff[q]);
            if (ownsKnot(int(l), {p.first[0] + i, p.first[1] + j, p.first[2] + k}))
              lowest = std::min(lowest, c);
            v[q].levels = bit;
            for (int a = 0; a < 3; ++a)
              v[q].g[a] = std::nextafter(
                  float((idx[a] > 0 ? std::fabs(c - double(p.coeff[q - std::size_t(stride[a])]))
                                    : 0.0) *
                        lv.invh[a]),
                  INFINITY);
          }
      spreadOntoCells(int(l), p, v, g, merge);
    }
  }
  std::vector<float> e(3 * cells.count());
  for (std::size_t cell = 0; cell < cells.count(); ++cell)
    for (int a = 0; a < 3; ++a) {
      double b = g[cell].g[a];
      for (std::size_t l = 1; l < levels_.size(); ++l)
        if (g[cell].levels & (1u << std::min(l, std::size_t(31))))
          b += residual_[l] * 2 * levels_[l].invh[a];
      e[3 * cell + std::size_t(a)] = std::nextafter(float(b), INFINITY);
    }
  DeflectionColumns d;
  d.axis = std::min(std::max(axis, 0), 2);
  d.uv = {(d.axis + 1) % 3, (d.axis + 2) % 3};
  const std::size_t along = std::size_t(d.axis);
  long edge[2];
  for (std::size_t s = 0; s < 2; ++s) {
    const std::size_t a = std::size_t(d.uv[s]);
    edge[s] = (cells0_[a] + kMostTiles - 1) / kMostTiles;
    d.tiles[s] = int((cells0_[a] + edge[s] - 1) / edge[s]);
    d.origin[s] = whole_.lo[int(a)];
    d.tileSize[s] = double(edge[s]) * levels_[0].h[int(a)];
  }
  d.layers = int(cells0_[along]);
  d.layerOrigin = whole_.lo[d.axis];
  d.layerSize = levels_[0].h[d.axis];
  d.lowestIndex = ambient_ + lowest;
  const std::size_t tiles = std::size_t(d.tiles[0]) * std::size_t(d.tiles[1]);
  d.across.assign(std::size_t(d.layers) * tiles, 0.0f);
  d.along.assign(std::size_t(d.layers) * tiles, 0.0f);
  for (std::size_t q = 0; q < cells.count(); ++q) {
    std::array<std::size_t, 3> ijk = cells.ijk(q);
    bool owned = true;
    for (std::size_t a = 0; a < 3; ++a) {
      ijk[a] += std::size_t(regionLo_[a]); // the whole's cell
      owned = owned && long(ijk[a]) >= ownedLo_[a] && long(ijk[a]) < ownedHi_[a];
    }
    if (!owned) continue;
    const std::size_t t =
        d.index(int(ijk[along]), int(ijk[std::size_t(d.uv[0])] / std::size_t(edge[0])),
                int(ijk[std::size_t(d.uv[1])] / std::size_t(edge[1])));
    const float* b = &e[3 * q];
    d.across[t] =
        std::max(d.across[t], std::nextafter(std::hypot(b[d.uv[0]], b[d.uv[1]]), INFINITY));
    d.along[t] = std::max(d.along[t], b[along]);
  }
  return d;
}

double LevelMedium::quietDistance(const Vec3& r, const Vec3& dir) const {
  if (quiet_.empty() || !skipQuiet_) return 0.0;
  const Vec3& inv = levels_[0].invh;
  const double p[3] = {(r.x - origin_.x) * inv.x, (r.y - origin_.y) * inv.y,
                       (r.z - origin_.z) * inv.z};
  const double d[3] = {dir.x * inv.x, dir.y * inv.y, dir.z * inv.z};
  return quietRun(p, d, regionCells(), quiet_.data(), regionLo_.data());
}

double LevelMedium::quietFraction() const {
  if (quiet_.empty()) return 0.0;
  return double(std::count(quiet_.begin(), quiet_.end(), 1)) / double(quiet_.size());
}

void LevelMedium::markStepLevels() {
  const Lattice cells = regionCells();
  stepLevel_.assign(cells.count(), 0);
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    // Level l's weight is > 0 where a tap of its B-spline reaches an inner
    // box: knot coordinates u in [lo - 2, hi + 1), cells [lo - 1.5, hi + 1.5).
    const double per = std::pow(double(ratio_), double(l)); // level-l cells per level-0 cell
    for (const Patch& p : levels_[l].patches)
      for (const CellBox& b : p.inner) {
        long c0[3], c1[3];
        for (int a = 0; a < 3; ++a) {
          const double lo = std::max(-1.0, (double(b.lo[std::size_t(a)]) - 1.5) / per);
          const double hi = std::min(double(cells0_[std::size_t(a)]) + 1,
                                     (double(b.hi[std::size_t(a)]) + 1.5) / per);
          c0[a] = std::max(regionLo_[std::size_t(a)], long(std::floor(lo)));
          c1[a] = std::min(regionHi_[std::size_t(a)], long(std::ceil(hi)));
        }
        for (long k = c0[2]; k < c1[2]; ++k)
          for (long j = c0[1]; j < c1[1]; ++j)
            for (long i = c0[0]; i < c1[0]; ++i) {
              std::uint8_t& m = stepLevel_[cells.index(std::size_t(i - regionLo_[0]),
                                                       std::size_t(j - regionLo_[1]),
                                                       std::size_t(k - regionLo_[2]))];
              m = std::max(m, std::uint8_t(l));
            }
      }
  }
}

int LevelMedium::stepLevel(const Vec3& r, const Vec3& dir, double reach) const {
  const int finest = int(levels_.size()) - 1;
  if (finestSteps_ || finest == 0) return finest;
  const Lattice cells = regionCells();
  const Vec3& inv = levels_[0].invh;
  const double p[3] = {(r.x - origin_.x) * inv.x, (r.y - origin_.y) * inv.y,
                       (r.z - origin_.z) * inv.z};
  const double d[3] = {dir.x * inv.x, dir.y * inv.y, dir.z * inv.z};
  const long* shift = regionLo_.data();
  long b[3];
  double tMax[3], tDelta[3];
  if (!startBrickWalk(p, d, cells, shift, b, tMax, tDelta)) return finest; // on a face
  const auto mark = [&] {
    return int(stepLevel_[cells.index(std::size_t(b[0] - shift[0]), std::size_t(b[1] - shift[1]),
                                      std::size_t(b[2] - shift[2]))]);
  };
  int best = mark();
  while (best < finest) {
    const int a = tMax[0] < tMax[1] ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
    if (!(tMax[a] <= reach)) break;
    b[a] += d[a] > 0 ? 1 : -1;
    if (b[a] < shift[a] || b[a] >= regionHi_[std::size_t(a)]) break;
    best = std::max(best, mark());
    tMax[a] += tDelta[a];
  }
  return best;
}

void LevelMedium::buildLevel(int l, const LevelHierarchy& h) {
  // The whole's boxes lay the clusters and weights (a piece's as the
  // whole's); the values come from the boxes held, over the region.
  const std::vector<LevelBox>& boxes =
      h.isPiece() ? h.layout[std::size_t(l)] : h.levels[std::size_t(l)];
  const std::vector<LevelBox>& held = h.levels[std::size_t(l)];
  const double scale = std::pow(double(ratio_), double(l));
  const long per = std::lround(scale);
  const std::array<long, 3> dom{long(cells0_[0] * scale), long(cells0_[1] * scale),
                                long(cells0_[2] * scale)};
  const std::array<long, 3> rlo{regionLo_[0] * per, regionLo_[1] * per, regionLo_[2] * per},
      rhi{regionHi_[0] * per, regionHi_[1] * per, regionHi_[2] * per};
  const long g = kGhostCells, e = kBandCells;
  // Clusters: boxes whose grown boxes meet share one patch (no seam between
  // adjacent boxes); patches that would overlap are merged too.
  struct Cluster {
    std::array<long, 3> lo, hi;
    std::vector<std::size_t> members;
  };
  std::vector<Cluster> clusters;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    Cluster c{lowOf(boxes[k]), highOf(boxes[k]), {k}};
    for (int a = 0; a < 3; ++a) {
      c.lo[std::size_t(a)] = std::max(0L, c.lo[std::size_t(a)] - g);
      c.hi[std::size_t(a)] = std::min(dom[std::size_t(a)], c.hi[std::size_t(a)] + g);
    }
    clusters.push_back(c);
  }
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < clusters.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < clusters.size() && !merged; ++j)
        if (overlap(clusters[i].lo, clusters[i].hi, clusters[j].lo, clusters[j].hi) > 0) {
          for (int a = 0; a < 3; ++a) {
            clusters[i].lo[std::size_t(a)] =
                std::min(clusters[i].lo[std::size_t(a)], clusters[j].lo[std::size_t(a)]);
            clusters[i].hi[std::size_t(a)] =
                std::max(clusters[i].hi[std::size_t(a)], clusters[j].hi[std::size_t(a)]);
          }
          clusters[i].members.insert(clusters[i].members.end(), clusters[j].members.begin(),
                                     clusters[j].members.end());
          clusters.erase(clusters.begin() + std::ptrdiff_t(j));
          merged = true;
        }
  }
  Level& lv = levels_[std::size_t(l)];
  for (const Cluster& c : clusters) {
    std::array<long, 3> n, lo, hi, m;
    bool outside = false;
    for (std::size_t a = 0; a < 3; ++a) {
      n[a] = c.hi[a] - c.lo[a];
      lo[a] = std::max(c.lo[a], rlo[a]);
      hi[a] = std::min(c.hi[a], rhi[a]);
      m[a] = hi[a] - lo[a];
      outside = outside || m[a] <= 0;
    }
    if (n[0] < 4 || n[1] < 4 || n[2] < 4)
      throw InvalidInput("level " + std::to_string(l) +
                         " holds a region narrower than 4 cells with its ghosts: give its "
                         "boxes at least 2 cells");
    if (outside) continue; // another piece's
    const std::size_t count = std::size_t(n[0] * n[1] * n[2]);
    const auto at = [&](long i, long j, long k) { return std::size_t((k * n[1] + j) * n[0] + i); };
    std::vector<std::uint8_t> inData(count, 0);
    for (std::size_t k : c.members) {
      const LevelBox& b = boxes[k];
      for (long z = 0; z < b.cells[2]; ++z)
        for (long y = 0; y < b.cells[1]; ++y)
          for (long x = 0; x < b.cells[0]; ++x)
            inData[at(b.lo[0] + x - c.lo[0], b.lo[1] + y - c.lo[1], b.lo[2] + z - c.lo[2])] = 1;
    }
    // The eroded indicator: cells whose neighbours within e (a cube) are all
    // data or past the domain's faces; a min filter axis by axis.
    std::vector<std::uint8_t> chi = inData, tmp(count);
    for (int a = 0; a < 3; ++a) {
      for (long k = 0; k < n[2]; ++k)
        for (long j = 0; j < n[1]; ++j)
          for (long i = 0; i < n[0]; ++i) {
            const long ijk[3] = {i, j, k};
            std::uint8_t v = 1;
            for (long s = -e; s <= e && v; ++s) {
              long q[3] = {i, j, k};
              q[a] = ijk[a] + s;
              const long cell = q[a] + c.lo[std::size_t(a)];
              if (cell < 0 || cell >= dom[std::size_t(a)]) continue; // past a face
              if (q[a] < 0 || q[a] >= n[std::size_t(a)]) {
                v = 0;
                continue;
              }
              v = chi[at(q[0], q[1], q[2])];
            }
            tmp[at(i, j, k)] = v;
          }
      chi.swap(tmp);
    }
    // ... as disjoint boxes, greedily; open past the domain's faces.
    Patch p;
    std::vector<std::uint8_t> taken(count, 0);
    for (long k = 0; k < n[2]; ++k)
      for (long j = 0; j < n[1]; ++j)
        for (long i = 0; i < n[0]; ++i) {
          if (!chi[at(i, j, k)] || taken[at(i, j, k)]) continue;
          const auto free = [&](long x, long y, long z) {
            return chi[at(x, y, z)] && !taken[at(x, y, z)];
          };
          long i1 = i + 1;
          while (i1 < n[0] && free(i1, j, k))
            ++i1;
          long j1 = j + 1;
          for (bool ok = true; ok && j1 < n[1]; ok ? ++j1 : 0)
            for (long x = i; x < i1 && ok; ++x)
              ok = free(x, j1, k);
          long k1 = k + 1;
          for (bool ok = true; ok && k1 < n[2]; ok ? ++k1 : 0)
            for (long y = j; y < j1 && ok; ++y)
              for (long x = i; x < i1 && ok; ++x)
                ok = free(x, y, k1);
          for (long z = k; z < k1; ++z)
            for (long y = j; y < j1; ++y)
              for (long x = i; x < i1; ++x)
                taken[at(x, y, z)] = 1;
          CellBox b{{i + c.lo[0], j + c.lo[1], k + c.lo[2]},
                    {i1 + c.lo[0], j1 + c.lo[1], k1 + c.lo[2]}};
          for (int a = 0; a < 3; ++a) {
            if (b.lo[std::size_t(a)] == 0) b.lo[std::size_t(a)] = -kOpen;
            if (b.hi[std::size_t(a)] == dom[std::size_t(a)]) b.hi[std::size_t(a)] = kOpen;
          }
          p.inner.push_back(b);
        }
    taken = {};
    tmp = {};
    if (p.inner.empty()) continue; // too thin to weigh anything: the coarser levels stand
    // A sliver at the region's edge: no lookup of the owned cells reaches it.
    if (m[0] < 4 || m[1] < 4 || m[2] < 4) continue;
    // The values over the cluster's part in the region (all of it for the
    // whole): no other cluster's boxes meet it.
    const auto part = [&](long i, long j, long k) {
      return std::size_t((k * m[1] + j) * m[0] + i);
    };
    std::vector<double> f(std::size_t(m[0] * m[1] * m[2]), NAN);
    for (const LevelBox& b : held) {
      std::array<long, 3> blo, bhi;
      for (std::size_t a = 0; a < 3; ++a) {
        blo[a] = std::max(long(b.lo[a]), lo[a]);
        bhi[a] = std::min(long(b.lo[a]) + b.cells[a], hi[a]);
      }
      if (bhi[0] <= blo[0] || bhi[1] <= blo[1] || bhi[2] <= blo[2]) continue;
      for (long z = blo[2]; z < bhi[2]; ++z)
        for (long y = blo[1]; y < bhi[1]; ++y)
          for (long x = blo[0]; x < bhi[0]; ++x)
            f[part(x - lo[0], y - lo[1], z - lo[2])] =
                b.n[std::size_t(((z - b.lo[2]) * b.cells[1] + y - b.lo[1]) * b.cells[0] + x -
                                b.lo[0])] -
                ambient_;
    }
    // Ghosts and gaps from the levels below; the residual bounds the blend's
    // gradient where the weight varies (over the owned cells: the pieces'
    // maxima are the whole's).
    double residual = 0;
    for (long k = 0; k < m[2]; ++k)
      for (long j = 0; j < m[1]; ++j)
        for (long i = 0; i < m[0]; ++i) {
          const long ci = i + lo[0] - c.lo[0], cj = j + lo[1] - c.lo[1], ck = k + lo[2] - c.lo[2];
          const std::size_t s = at(ci, cj, ck);
          bool band = !inData[s];
          if (!band) {
            // Data cells near the indicator's edge only (the blend's band).
            for (long dz = -3; dz <= 3 && !band; dz += 3)
              for (long dy = -3; dy <= 3 && !band; dy += 3)
                for (long dx = -3; dx <= 3 && !band; dx += 3) {
                  const long x = ci + dx, y = cj + dy, z = ck + dz;
                  band = x < 0 || y < 0 || z < 0 || x >= n[0] || y >= n[1] || z >= n[2]
                             ? false
                             : !chi[at(x, y, z)];
                }
          }
          if (!band) continue;
          const long cell[3] = {i + lo[0], j + lo[1], k + lo[2]};
          const Vec3 centre{origin_.x + (double(cell[0]) + 0.5) * lv.h.x,
                            origin_.y + (double(cell[1]) + 0.5) * lv.h.y,
                            origin_.z + (double(cell[2]) + 0.5) * lv.h.z};
          const double below = composite(l - 1, centre).n;
          if (!inData[s]) {
            f[part(i, j, k)] = below;
            continue;
          }
          bool owned = true;
          for (std::size_t a = 0; a < 3; ++a)
            owned = owned && cell[a] / per >= ownedLo_[a] && cell[a] / per < ownedHi_[a];
          if (owned) residual = std::max(residual, std::fabs(f[part(i, j, k)] - below));
        }
    residual_[std::size_t(l)] = std::max(residual_[std::size_t(l)], residual);
    // Lines that end at a domain face close as the faces do; the others end
    // in ghosts, past the blend, exact for cubics; a cut is no data edge, and
    // lies past every lookup of the owned cells.
    std::array<LineEnd, 3> ends[2];
    for (std::size_t a = 0; a < 3; ++a) {
      ends[0][a] = lo[a] == 0 ? faceEnd_ : LineEnd::ExactCubic;
      ends[1][a] = hi[a] == dom[a] ? faceEnd_ : LineEnd::ExactCubic;
    }
    const std::vector<double> coeff = exactCubicVolume(f, m, ends[0], ends[1]);
    // Keep the pad only where the patch meets a domain face.
    std::array<long, 3> keepLo, keepHi; // in the full coefficients' index (knot + 2 - lo)
    for (std::size_t a = 0; a < 3; ++a) {
      keepLo[a] = lo[a] == 0 ? 0 : 2;
      keepHi[a] = hi[a] == dom[a] ? m[a] + 4 : m[a] + 2;
      p.first[a] = lo[a] - 2 + keepLo[a];
      p.dims[a] = keepHi[a] - keepLo[a];
      p.lo[a] = p.first[a] + 1;
      p.hi[a] = p.first[a] + p.dims[a] - 2;
    }
    const long fx = m[0] + 4, fy = m[1] + 4;
    p.coeff.resize(std::size_t(p.dims[0] * p.dims[1] * p.dims[2]));
    std::size_t q = 0;
    for (long k = keepLo[2]; k < keepHi[2]; ++k)
      for (long j = keepLo[1]; j < keepHi[1]; ++j)
        for (long i = keepLo[0]; i < keepHi[0]; ++i)
          p.coeff[q++] = float(coeff[std::size_t((k * fy + j) * fx + i)]);
    lv.patches.push_back(std::move(p));
  }
}

const LevelMedium::Patch* LevelMedium::patchAt(const Level& lv, const Vec3& u) const {
  const long i = long(std::floor(u.x)), j = long(std::floor(u.y)), k = long(std::floor(u.z));
  for (const Patch& p : lv.patches)
    if (i >= p.lo[0] && i < p.hi[0] && j >= p.lo[1] && j < p.hi[1] && k >= p.lo[2] && k < p.hi[2])
      return &p;
  return nullptr;
}

bool LevelMedium::spline(const Level& lv, const Patch& patch, const Taps& t,
                         MediumSample& s) const {
  const long bx = t.i[0] - 1 - patch.first[0], by = t.i[1] - 1 - patch.first[1],
             bz = t.i[2] - 1 - patch.first[2];
  if (bx < 0 || by < 0 || bz < 0 || bx + 4 > patch.dims[0] || by + 4 > patch.dims[1] ||
      bz + 4 > patch.dims[2])
    return false;
  // Separably, an x-row of 4 taps per vector: the rows summed over y and z
  // with value and derivative weights (v, v_y, v_z), then each over x.
  typedef double D4 __attribute__((vector_size(32)));
  typedef float F4 __attribute__((vector_size(16)));
  D4 v{}, vy{}, vz{};
  for (int c = 0; c < 4; ++c) {
    D4 slab{}, slabY{};
    for (int b = 0; b < 4; ++b) {
      F4 row;
      std::memcpy(&row,
                  patch.coeff.data() +
                      std::size_t(((bz + c) * patch.dims[1] + by + b) * patch.dims[0] + bx),
                  sizeof row);
      const D4 r = __builtin_convertvector(row, D4);
      slab += t.w[1][b] * r;
      slabY += t.d[1][b] * r;
    }
    v += t.w[2][c] * slab;
    vy += t.w[2][c] * slabY;
    vz += t.d[2][c] * slab;
  }
  double n = 0, gx = 0, gy = 0, gz = 0;
  for (int a = 0; a < 4; ++a) {
    n += t.w[0][a] * v[a];
    gx += t.d[0][a] * v[a];
    gy += t.w[0][a] * vy[a];
    gz += t.w[0][a] * vz[a];
  }
  s.n = n;
  s.grad = {gx * lv.invh.x, gy * lv.invh.y, gz * lv.invh.z};
  return true;
}

double LevelMedium::weightAt(const Patch& patch, const Vec3& u, const Taps& t, Vec3& gradU) const {
  gradU = {};
  const double uu[3] = {u.x, u.y, u.z};
  if (stepBlend_) {
    // The C0 blend the tests must tell apart: 1 on the indicator's cells.
    for (const CellBox& b : patch.inner) {
      bool in = true;
      for (int a = 0; a < 3 && in; ++a) {
        const long i = long(std::floor(uu[a] + 0.5));
        in = i >= b.lo[std::size_t(a)] && i < b.hi[std::size_t(a)];
      }
      if (in) return 1.0;
    }
    return 0.0;
  }
  double w = 0;
  for (const CellBox& b : patch.inner) {
    double s[3], d[3];
    bool all = true, none = false;
    for (int a = 0; a < 3 && !none; ++a) {
      const long first = t.i[a] - 1, lo = b.lo[std::size_t(a)], hi = b.hi[std::size_t(a)];
      if (first + 3 < lo || first >= hi) {
        none = true;
        break;
      }
      all = all && first >= lo && first + 3 < hi;
      s[a] = d[a] = 0;
      for (int m = 0; m < 4; ++m)
        if (first + m >= lo && first + m < hi) s[a] += t.w[a][m], d[a] += t.d[a][m];
    }
    if (none) continue;
    if (all) { // every tap inside one box: exactly 1
      gradU = {};
      return 1.0;
    }
    w += s[0] * s[1] * s[2];
    gradU += Vec3{d[0] * s[1] * s[2], s[0] * d[1] * s[2], s[0] * s[1] * d[2]};
  }
  return w;
}

double LevelMedium::weight(int level, const Vec3& p, Vec3* grad) const {
  const Level& lv = levels_[std::size_t(level)];
  const Vec3 u{(p.x - origin_.x) * lv.invh.x - 0.5, (p.y - origin_.y) * lv.invh.y - 0.5,
               (p.z - origin_.z) * lv.invh.z - 0.5};
  if (level == 0) {
    if (grad) *grad = {};
    return 1.0;
  }
  const Patch* patch = patchAt(lv, u);
  Vec3 g;
  const double w = patch ? weightAt(*patch, u, Taps(u), g) : 0.0;
  if (grad) *grad = patch ? Vec3{g.x * lv.invh.x, g.y * lv.invh.y, g.z * lv.invh.z} : Vec3{};
  return w;
}

MediumSample LevelMedium::composite(int level, const Vec3& p) const {
  const Level& lv = levels_[std::size_t(level)];
  const Vec3 u{(p.x - origin_.x) * lv.invh.x - 0.5, (p.y - origin_.y) * lv.invh.y - 0.5,
               (p.z - origin_.z) * lv.invh.z - 0.5};
  MediumSample f;
  if (level == 0) {
    if (!spline(lv, lv.patches[0], Taps(u), f)) return {0.0, {}};
    return f;
  }
  const Patch* patch = patchAt(lv, u);
  if (!patch) return composite(level - 1, p);
  const Taps t(u);
  Vec3 gw;
  const double w = weightAt(*patch, u, t, gw);
  if (!(w > 0)) return composite(level - 1, p);
  if (!spline(lv, *patch, t, f)) return composite(level - 1, p);
  if (w == 1.0 && gw.x == 0 && gw.y == 0 && gw.z == 0) return f;
  const MediumSample c = composite(level - 1, p);
  const double diff = f.n - c.n;
  MediumSample out;
  out.n = w * f.n + (1 - w) * c.n;
  out.grad = w * f.grad + (1 - w) * c.grad +
             diff * Vec3{gw.x * lv.invh.x, gw.y * lv.invh.y, gw.z * lv.invh.z};
  return out;
}

std::size_t LevelMedium::storageBytes() const {
  std::size_t b = 0;
  for (const Level& lv : levels_)
    for (const Patch& p : lv.patches)
      b += p.coeff.size() * sizeof(float) + p.inner.size() * sizeof(CellBox);
  return b + stepLevel_.size() + quiet_.size();
}

double LevelMedium::deflectionBound(int axis) const {
  double lowest = 0;
  const std::vector<double> slabs = deflectionSlabs(axis, lowest);
  return boundOfSlabs(axis, slabs, lowest);
}

std::vector<double> LevelMedium::deflectionSlabs(int axis, double& lowest) const {
  // Per finest-cell slab across `axis`: the largest |grad n| any level's
  // coefficients allow there (a B-spline's derivative is one of its taps'
  // differences over the spacing), plus the blend's |n_l - n_(l-1)| |grad w|
  // (w's derivative is at most 1 per cell along each axis).
  const int along = std::min(std::max(axis, 0), 2);
  const Level& fine = levels_.back();
  const double hf = fine.h[along];
  const long slabs = long(std::llround((whole_.hi[along] - whole_.lo[along]) / hf));
  std::vector<double> g(3 * std::size_t(slabs), 0.0);
  lowest = 0;
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    const Level& lv = levels_[l];
    const long per = long(std::llround(lv.h[along] / hf)); // finest slabs per cell of l
    for (const Patch& p : lv.patches) {
      const long d0 = p.dims[0], d1 = p.dims[1];
      for (long k = 0; k < p.dims[2]; ++k)
        for (long j = 0; j < p.dims[1]; ++j)
          for (long i = 0; i < p.dims[0]; ++i) {
            if (!ownsKnot(int(l), {p.first[0] + i, p.first[1] + j, p.first[2] + k})) continue;
            const std::size_t q = std::size_t((k * d1 + j) * d0 + i);
            const long idx[3] = {i, j, k};
            const double c = double(p.coeff[q]);
            lowest = std::min(lowest, c);
            double m[3];
            for (int a = 0; a < 3; ++a) {
              m[a] = idx[a] > 0
                         ? std::fabs(c - double(p.coeff[q - std::size_t(a == 0   ? 1
                                                                        : a == 1 ? d0
                                                                                 : d0 * d1)])) *
                               lv.invh[a]
                         : 0.0;
              m[a] += residual_[l] * 2 * lv.invh[a];
            }
            // Knot first + idx lies at cell centre; its taps reach 2 cells either way.
            const long knot = p.first[std::size_t(along)] + idx[along];
            const long s0 = std::max(0L, (knot - 2) * per), s1 = std::min(slabs, (knot + 3) * per);
            for (long s = s0; s < s1; ++s)
              for (std::size_t a = 0; a < 3; ++a)
                g[3 * std::size_t(s) + a] = std::max(g[3 * std::size_t(s) + a], m[a]);
          }
    }
  }
  return g;
}

double LevelMedium::boundOfSlabs(int axis, const std::vector<double>& slabs, double lowest) const {
  const int along = std::min(std::max(axis, 0), 2);
  const double hf = levels_.back().h[along];
  const double nMin = ambient_ + lowest;
  if (!(nMin > 0)) return INFINITY;
  double integral = 0;
  for (std::size_t s = 0; s + 2 < slabs.size(); s += 3)
    integral +=
        std::sqrt(slabs[s] * slabs[s] + slabs[s + 1] * slabs[s + 1] + slabs[s + 2] * slabs[s + 2]) *
        hf;
  return integral / nMin;
}

} // namespace schlieren
