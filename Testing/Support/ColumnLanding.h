#pragma once
// Rays launched along +z from an (n + 1)^2 lattice over a rectangle of the
// start plane, traced and carried straight on to the plane z = L, each with
// the column tile it starts in: what the window tests hold the media's column
// bounds (DeflectionColumns) against.
#include "schlieren/imager/ImagerSettings.h"
#include "schlieren/medium/DeflectionColumns.h"
#include "schlieren/rays/Trace.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace schlierentest {

// The window tests' film: w x h pixels over `window` (unset: the whole
// projection), the screen 0.3 m on, 3 beams a pixel, fixed steps of
// `step` metres, no source map.
inline schlieren::ShadowgraphConfig windowFilm(int w, int h, std::array<double, 4> window,
                                               double step) {
  schlieren::ShadowgraphConfig c;
  c.width = w;
  c.height = h;
  c.window = window;
  c.screenDistance = 0.3;
  c.beamSubdivision = 3;
  c.trace.stepSize = step;
  c.sourceMap = false;
  return c;
}

struct Traced {
  double u0, v0, u, v; // launched at, landed at
  std::size_t tile;
};

// lo: the lattice's first corner (its z the start plane), hi: the opposite
// corner in x and y; steps: the trace's fixed step (m).
template <class M>
std::vector<Traced> traceLattice(const M& medium, const schlieren::DeflectionColumns& cols,
                                 double L, int n, const schlieren::Vec3& lo,
                                 const schlieren::Vec3& hi, double step) {
  schlieren::TraceSettings ts;
  ts.stepSize = step;
  std::vector<Traced> out;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const schlieren::Vec3 start{lo.x + (hi.x - lo.x) * i / n, lo.y + (hi.y - lo.y) * j / n, lo.z};
      const schlieren::TraceResult r =
          schlieren::traceRay(medium, ts, schlieren::Ray{start, {0, 0, 1}, 0});
      const double t = (L - r.ray.r.z) / r.ray.w.z;
      const int tu = std::min(cols.tiles[0] - 1,
                              int(std::floor((start.x - cols.origin[0]) / cols.tileSize[0])));
      const int tv = std::min(cols.tiles[1] - 1,
                              int(std::floor((start.y - cols.origin[1]) / cols.tileSize[1])));
      out.push_back({start.x, start.y, r.ray.r.x + t * r.ray.w.x, r.ray.r.y + t * r.ray.w.y,
                     std::size_t(tv) * std::size_t(cols.tiles[0]) + std::size_t(tu)});
    }
  return out;
}

// The largest traced displacement on the plane, and the largest over its
// column's bound (reach, per tile).
struct Landings {
  double largest = 0, worstRatio = 0;
};
inline Landings landings(const std::vector<Traced>& rays, const std::vector<double>& reach) {
  Landings l;
  for (const Traced& r : rays) {
    const double d = std::hypot(r.u - r.u0, r.v - r.v0);
    l.largest = std::max(l.largest, d);
    l.worstRatio = std::max(l.worstRatio, d / reach[r.tile]);
  }
  return l;
}

// The largest traced displacement along an image axis and sign over its
// column's bound that way (side: per tile {-u, -v, +u, +v}).
inline double worstSideRatio(const std::vector<Traced>& rays,
                             const std::vector<std::array<double, 4>>& side) {
  double worst = 0;
  for (const Traced& r : rays) {
    const double d[2] = {r.u - r.u0, r.v - r.v0};
    for (std::size_t s = 0; s < 2; ++s)
      if (d[s] != 0) worst = std::max(worst, std::fabs(d[s]) / side[r.tile][d[s] > 0 ? 2 + s : s]);
  }
  return worst;
}

// The largest of each side's bound over the tiles.
inline std::array<double, 4> largestSides(const std::vector<std::array<double, 4>>& side) {
  std::array<double, 4> most{0, 0, 0, 0};
  for (const std::array<double, 4>& t : side)
    for (std::size_t e = 0; e < 4; ++e)
      most[e] = std::max(most[e], t[e]);
  return most;
}

// Of the rays that land in the window w (u0, v0, u1, v1): how many, how many
// of those were launched outside it (bent in), and how many were launched
// outside one of the rectangles `launches` (which must hold them all); the
// first of those, if any.
struct WindowLandings {
  std::size_t landed = 0, outside = 0, strays = 0;
  Traced firstStray{};
};
inline WindowLandings landIn(const std::vector<Traced>& rays, const std::array<double, 4>& w,
                             const std::vector<std::array<double, 4>>& launches) {
  WindowLandings l;
  for (const Traced& r : rays) {
    if (r.u < w[0] || r.u > w[2] || r.v < w[1] || r.v > w[3]) continue;
    ++l.landed;
    if (r.u0 < w[0] || r.u0 > w[2] || r.v0 < w[1] || r.v0 > w[3]) ++l.outside;
    for (const std::array<double, 4>& b : launches)
      if (!(r.u0 >= b[0] && r.u0 <= b[2] && r.v0 >= b[1] && r.v0 <= b[3])) {
        if (l.strays++ == 0) l.firstStray = r;
        break;
      }
  }
  return l;
}

} // namespace schlierentest
