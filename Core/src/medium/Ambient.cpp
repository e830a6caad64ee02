#include "schlieren/medium/Ambient.h"

#include "schlieren/support/Summation.h"

#include <algorithm>

namespace schlieren {

double boundaryMeanIndex(const double* n, const std::array<int, 3>& dims) {
  ExactSum sum;
  std::size_t count = 0;
  // Interior rows contribute their two end samples only.
  const int interiorStep = std::max(1, dims[0] - 1);
  for (int k = 0; k < dims[2]; ++k) {
    const bool kFace = k == 0 || k == dims[2] - 1;
    for (int j = 0; j < dims[1]; ++j) {
      const bool jFace = kFace || j == 0 || j == dims[1] - 1;
      const std::size_t row =
          (std::size_t(k) * std::size_t(dims[1]) + std::size_t(j)) * std::size_t(dims[0]);
      for (int i = 0; i < dims[0]; i += (jFace || i == dims[0] - 1) ? 1 : interiorStep) {
        sum.add(n[row + std::size_t(i)]);
        ++count;
      }
    }
  }
  return count ? sum.value() / double(count) : 1.0;
}

} // namespace schlieren
