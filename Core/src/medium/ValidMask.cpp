#include "schlieren/medium/ValidMask.h"

#include "medium/MaskedFill.h"

#include "schlieren/medium/Lattice.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace schlieren {

namespace {

using detail::kMaxSweeps;
using detail::kSweepsPerLayer;
// Calls f(neighbour) for each of id's 6-neighbours inside the grid.
template <class F> void forNeighbours(const Lattice& grid, std::size_t id, F&& f) {
  const auto index = grid.ijk(id);
  for (int a = 0; a < 3; ++a) {
    if (index[std::size_t(a)] > 0) f(id - grid.stride(a));
    if (index[std::size_t(a)] + 1 < grid.dims[std::size_t(a)]) f(id + grid.stride(a));
  }
}

// Layers by breadth-first search from the valid samples: a sample of layer
// L takes the mean of its neighbours of layers below L, which are final.
// Returns the number of layers.
int fillByLayers(const Lattice& grid, const unsigned char* valid,
                 const std::vector<std::size_t>& masked, double* values) {
  const std::size_t count = grid.count();
  std::vector<int> depth(count, -1);
  std::vector<std::size_t> frontier, next;
  for (std::size_t id = 0; id < count; ++id)
    if (valid[id]) depth[id] = 0;
  for (std::size_t id : masked) {
    bool touches = false;
    forNeighbours(grid, id, [&](std::size_t q) { touches = touches || depth[q] == 0; });
    if (touches) frontier.push_back(id);
  }
  for (std::size_t id : frontier)
    depth[id] = 1;
  int layers = 0;
  while (!frontier.empty()) {
    ++layers;
    for (std::size_t id : frontier) {
      double sum = 0.0;
      int n = 0;
      forNeighbours(grid, id, [&](std::size_t q) {
        if (depth[q] >= 0 && depth[q] < layers) sum += values[q], ++n;
      });
      values[id] = sum / n;
    }
    next.clear();
    for (std::size_t id : frontier)
      forNeighbours(grid, id, [&](std::size_t q) {
        if (depth[q] < 0) depth[q] = layers + 1, next.push_back(q);
      });
    frontier.swap(next);
  }
  return layers;
}

// Red-black SOR over the masked samples only (a sample's colour is the
// parity of i + j + k, so each half-sweep reads only the other colour and the
// result does not depend on the visiting order). At the grid's faces a
// missing neighbour drops out of the mean: zero normal slope there.
void relaxMasked(const Lattice& grid, const std::vector<std::size_t>& masked, int layers,
                 double* values, const ExecutionSettings& ex) {
  const int sweeps = std::min(kMaxSweeps, kSweepsPerLayer * layers);
  const double omega = 2.0 / (1.0 + std::sin(kPi / (2.0 * layers + 2.0)));
  std::vector<std::size_t> colour[2];
  for (std::size_t id : masked) {
    const auto index = grid.ijk(id);
    colour[(index[0] + index[1] + index[2]) % 2].push_back(id);
  }
  for (int s = 0; s < sweeps; ++s)
    for (const auto& ids : colour)
      parallelFor({0, ids.size(), 4096}, ex, [&](std::size_t m0, std::size_t m1) {
        for (std::size_t m = m0; m != m1; ++m) {
          const std::size_t id = ids[m];
          double sum = 0.0;
          int n = 0;
          forNeighbours(grid, id, [&](std::size_t q) { sum += values[q], ++n; });
          values[id] += omega * (sum / n - values[id]);
        }
      });
}

} // namespace

std::size_t fillMaskedSamples(const std::array<int, 3>& dims, const unsigned char* valid,
                              double* values, const ExecutionSettings& ex) {
  const Lattice grid(dims);
  const std::size_t count = grid.count();
  std::vector<std::size_t> masked;
  for (std::size_t id = 0; id < count; ++id)
    if (!valid[id]) masked.push_back(id);
  if (masked.size() == count)
    throw InvalidInput("valid-point mask: none of the " + std::to_string(count) +
                       " samples is valid (the resampled region misses the data)");
  if (masked.empty()) return 0;
  relaxMasked(grid, masked, fillByLayers(grid, valid, masked, values), values, ex);
  return masked.size();
}

} // namespace schlieren
