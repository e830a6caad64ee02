// fillMaskedSamples over the masked nodes and their valid rim only: the
// layers and sweeps of ValidMask.cpp, each node's neighbours looked up once.
#include "medium/MaskedFill.h"
#include "schlieren/medium/Lattice.h"
#include "schlieren/medium/ValidMask.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace schlieren {

namespace {

constexpr std::size_t kNone = std::size_t(-1);

// Masked node m's neighbours in the grid, in forNeighbours' order (ValidMask.cpp).
struct Neighbours {
  std::size_t at[6];
  int count = 0;
};

} // namespace

std::vector<double> fillMaskedNodes(const std::array<int, 3>& dims,
                                    const std::vector<std::size_t>& masked,
                                    const std::vector<std::size_t>& rimIds,
                                    const std::vector<double>& rimValues,
                                    const ExecutionSettings& ex) {
  const Lattice grid(dims);
  const std::size_t count = grid.count();
  if (masked.size() == count)
    throw InvalidInput("valid-point mask: none of the " + std::to_string(count) +
                       " samples is valid (the resampled region misses the data)");
  if (masked.empty()) return {};
  if (rimIds.size() != rimValues.size())
    throw InvalidInput("masked fill: the rim's ids and values differ in count");
  // Nodes [0, M) are the masked ones, [M, M + R) the rim's.
  const std::size_t m = masked.size();
  std::vector<double> values(m + rimIds.size(), 0.0);
  std::copy(rimValues.begin(), rimValues.end(), values.begin() + std::ptrdiff_t(m));
  auto find = [&](std::size_t id) {
    auto it = std::lower_bound(masked.begin(), masked.end(), id);
    if (it != masked.end() && *it == id) return std::size_t(it - masked.begin());
    auto r = std::lower_bound(rimIds.begin(), rimIds.end(), id);
    if (r != rimIds.end() && *r == id) return m + std::size_t(r - rimIds.begin());
    throw InvalidInput("masked fill: a masked node's neighbour " + std::to_string(id) +
                       " is neither masked nor on the rim");
  };
  std::vector<Neighbours> near(m);
  for (std::size_t q = 0; q < m; ++q) {
    const std::size_t id = masked[q];
    const auto index = grid.ijk(id);
    Neighbours& nb = near[q];
    for (int a = 0; a < 3; ++a) {
      if (index[std::size_t(a)] > 0) nb.at[nb.count++] = find(id - grid.stride(a));
      if (index[std::size_t(a)] + 1 < grid.dims[std::size_t(a)])
        nb.at[nb.count++] = find(id + grid.stride(a));
    }
  }
  // Layers (fillByLayers): depth 0 on the rim.
  std::vector<int> depth(values.size(), -1);
  std::fill(depth.begin() + std::ptrdiff_t(m), depth.end(), 0);
  std::vector<std::size_t> frontier, next;
  for (std::size_t q = 0; q < m; ++q) {
    bool touches = false;
    for (int k = 0; k < near[q].count; ++k)
      touches = touches || depth[near[q].at[k]] == 0;
    if (touches) frontier.push_back(q);
  }
  for (std::size_t q : frontier)
    depth[q] = 1;
  int layers = 0;
  while (!frontier.empty()) {
    ++layers;
    for (std::size_t q : frontier) {
      double sum = 0.0;
      int n = 0;
      for (int k = 0; k < near[q].count; ++k) {
        const std::size_t p = near[q].at[k];
        if (depth[p] >= 0 && depth[p] < layers) sum += values[p], ++n;
      }
      values[q] = sum / n;
    }
    next.clear();
    for (std::size_t q : frontier)
      for (int k = 0; k < near[q].count; ++k) {
        const std::size_t p = near[q].at[k];
        if (depth[p] < 0) depth[p] = layers + 1, next.push_back(p);
      }
    frontier.swap(next);
  }
  depth = {};
  // Sweeps (relaxMasked).
  const int sweeps = std::min(detail::kMaxSweeps, detail::kSweepsPerLayer * layers);
  const double omega = 2.0 / (1.0 + std::sin(kPi / (2.0 * layers + 2.0)));
  std::vector<std::size_t> colour[2];
  for (std::size_t q = 0; q < m; ++q) {
    const auto index = grid.ijk(masked[q]);
    colour[(index[0] + index[1] + index[2]) % 2].push_back(q);
  }
  for (int s = 0; s < sweeps; ++s)
    for (const auto& ids : colour)
      parallelFor({0, ids.size(), 4096}, ex, [&](std::size_t m0, std::size_t m1) {
        for (std::size_t i = m0; i != m1; ++i) {
          const std::size_t q = ids[i];
          double sum = 0.0;
          int n = 0;
          for (int k = 0; k < near[q].count; ++k)
            sum += values[near[q].at[k]], ++n;
          values[q] += omega * (sum / n - values[q]);
        }
      });
  values.resize(m);
  return values;
}

} // namespace schlieren
