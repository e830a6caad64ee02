#pragma once
// The walk both gridded media use to let rays cross quiet bricks (where n is
// ambient) as straight lines: a 3D DDA over a uniform lattice of bricks. The
// spline medium walks the same bricks to bound the trace's steps by the
// features each brick holds (boundedStep).
#include "schlieren/medium/Lattice.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace schlieren {

// The DDA's start for the ray p + t d (lattice units) in a lattice whose first
// brick is at `shift`: p's brick b, and per axis the t of the next face
// (tMax) and between faces (tDelta), INFINITY along an axis d does not move
// on. False if p lies outside the lattice.
inline bool startBrickWalk(const double p[3], const double d[3], const Lattice& bricks,
                           const long shift[3], long b[3], double tMax[3], double tDelta[3]) {
  for (int a = 0; a < 3; ++a) {
    b[a] = long(std::floor(p[a]));
    if (b[a] < shift[a] || std::size_t(b[a] - shift[a]) >= bricks.dims[a]) return false;
    if (d[a] > 0) {
      tMax[a] = (double(b[a]) + 1.0 - p[a]) / d[a];
      tDelta[a] = 1.0 / d[a];
    } else if (d[a] < 0) {
      tMax[a] = (double(b[a]) - p[a]) / d[a];
      tDelta[a] = -1.0 / d[a];
    } else {
      tMax[a] = tDelta[a] = INFINITY;
    }
  }
  return true;
}

// p and d in lattice units: brick (i, j, k) spans [i, i + 1) x [j, j + 1) x
// [k, k + 1), and the ray is p + t d. quiet holds one flag per brick, i
// fastest. Returns the t at which the run of quiet bricks from p ends: 0 if
// p's brick is not quiet or p is outside the lattice, INFINITY if the run
// leaves the lattice. shift: with p in a larger lattice's frame, the index
// there of this lattice's first brick (the walk then rounds as that
// lattice's own would).
inline double quietRun(const double p[3], const double d[3], const Lattice& bricks,
                       const std::uint8_t* quiet, const long shift[3] = nullptr) {
  long b[3], s[3] = {0, 0, 0};
  double tMax[3], tDelta[3];
  if (shift)
    for (int a = 0; a < 3; ++a)
      s[a] = shift[a];
  if (!startBrickWalk(p, d, bricks, s, b, tMax, tDelta)) return 0.0;
  double travelled = 0.0;
  while (quiet[bricks.index(std::size_t(b[0] - s[0]), std::size_t(b[1] - s[1]),
                            std::size_t(b[2] - s[2]))]) {
    const int a = tMax[0] < tMax[1] ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
    if (std::isinf(tMax[a])) return INFINITY; // not moving: a zero direction
    travelled = tMax[a];
    b[a] += d[a] > 0 ? 1 : -1;
    if (b[a] < s[a] || std::size_t(b[a] - s[a]) >= bricks.dims[a]) return INFINITY;
    tMax[a] += tDelta[a];
  }
  return travelled;
}

// The longest step, at most h, that the ray p + t d (lattice units, as in
// quietRun) may take from t = 0 without passing into a brick whose bound is
// shorter than the step: brick b allows 2^floor(bound[3 b + a] + level) cells
// (at least one) along axis a, brickCells cells to its edge. A brick it would
// pass into with a shorter bound cuts the step at that brick's bound, or at
// the brick's face if that is farther. h if p is outside the lattice; the
// walk ends where the ray leaves it.
inline double boundedStep(const double p[3], const double d[3], const Lattice& bricks,
                          const float* bound, double brickCells, double level, double h,
                          const long shift[3]) {
  long b[3];
  double tMax[3], tDelta[3], cellT[3]; // cellT: t per cell along each axis
  if (!startBrickWalk(p, d, bricks, shift, b, tMax, tDelta)) return h;
  for (int a = 0; a < 3; ++a) {
    const double ad = std::fabs(d[a]);
    cellT[a] = ad > 0 ? 1.0 / (ad * brickCells) : INFINITY;
  }
  double step = h, entered = 0.0;
  for (;;) {
    const float* e =
        bound + 3 * bricks.index(std::size_t(b[0] - shift[0]), std::size_t(b[1] - shift[1]),
                                 std::size_t(b[2] - shift[2]));
    double allowed = INFINITY;
    for (int a = 0; a < 3; ++a) {
      if (std::isinf(cellT[a])) continue;
      const int k = int(std::min(30.0, std::max(0.0, std::floor(double(e[a]) + level))));
      allowed = std::min(allowed, cellT[a] * double(1u << k)); // exact, as ldexp, and cheaper
    }
    step = std::min(step, std::max(allowed, entered));
    const int a = tMax[0] < tMax[1] ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
    entered = tMax[a];
    if (!(entered < step)) return step;
    b[a] += d[a] > 0 ? 1 : -1;
    if (b[a] < shift[a] || std::size_t(b[a] - shift[a]) >= bricks.dims[a]) return step;
    tMax[a] += tDelta[a];
  }
}

} // namespace schlieren
