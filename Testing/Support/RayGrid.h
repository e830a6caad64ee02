#pragma once
// A square of parallel rays along +z, the start of a trace benchmark or test.
#include "schlieren/rays/TraceBatch.h"

#include <algorithm>
#include <cstddef>

namespace schlierentest {

// side x side rays along +z, ray (i, j) (i fastest) from start(i, j).
template <class Start> schlieren::RayBatch raysAlongZ(int side, const Start& start) {
  schlieren::RayBatch b;
  b.resize(std::size_t(side * side));
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i)
      b.set(std::size_t(j * side + i), schlieren::Ray{start(i, j), {0, 0, 1}, 0});
  return b;
}

// side x side rays along +z from z = -1 over the square +-0.4, offset from
// the pixel-like centres so that no ray runs along a knot plane.
inline schlieren::RayBatch offsetSquareAlongZ(int side) {
  return raysAlongZ(side, [side](int i, int j) {
    return schlieren::Vec3{-0.4 + 0.8 * (i + 0.37) / side, -0.4 + 0.8 * (j + 0.61) / side, -1.0};
  });
}

// The largest difference of each ray's exit direction from the reference's (rad).
inline double largestTurnError(const schlieren::RayBatch& a, const schlieren::RayBatch& ref) {
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const schlieren::Vec3 wa{a.wx[k], a.wy[k], a.wz[k]}, wr{ref.wx[k], ref.wy[k], ref.wz[k]};
    worst = std::max(worst, length(wa - wr));
  }
  return worst;
}

} // namespace schlierentest
