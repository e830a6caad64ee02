#pragma once
// A square of parallel rays along +z, the start of a trace benchmark or test.
#include "schlieren/rays/TraceBatch.h"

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

} // namespace schlierentest
