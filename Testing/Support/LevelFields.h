#pragma once
// Nested levels of a field given as a function (the tests' and the
// benchmarks' AMR hierarchies): every level's boxes of cell-centre values,
// and the same field on one uniform grid at the finest spacing, as a front
// end would hand either to the core.
#include "UniformInput.h"
#include "schlieren/medium/Grid.h"
#include "schlieren/medium/LevelMedium.h"
#include "schlieren/render/Render.h"

#include <algorithm>
#include <array>
#include <functional>
#include <string>
#include <vector>

namespace schlieren::testing {

using Field = std::function<double(double, double, double)>; // n at a point, m

// A level-l box in level-l cells.
struct BoxSpec {
  std::array<int, 3> lo, cells;
};

// A cube of `side` m from the origin, `coarse` cells of level 0 along each
// axis; boxes[l] the boxes of level l + 1.
inline LevelHierarchy levelsOf(const Field& n, double side, int coarse,
                               const std::vector<std::vector<BoxSpec>>& boxes, int ratio = 2) {
  LevelHierarchy h;
  h.origin = {0, 0, 0};
  h.spacing0 = {side / coarse, side / coarse, side / coarse};
  h.cells0 = {coarse, coarse, coarse};
  h.ratio = ratio;
  std::vector<std::vector<BoxSpec>> all{{BoxSpec{{0, 0, 0}, {coarse, coarse, coarse}}}};
  all.insert(all.end(), boxes.begin(), boxes.end());
  for (std::size_t l = 0; l < all.size(); ++l) {
    const Vec3 s = h.spacing(int(l));
    std::vector<LevelBox> level;
    for (const BoxSpec& b : all[l]) {
      LevelBox box;
      box.lo = b.lo;
      box.cells = b.cells;
      for (int k = 0; k < b.cells[2]; ++k)
        for (int j = 0; j < b.cells[1]; ++j)
          for (int i = 0; i < b.cells[0]; ++i)
            box.n.push_back(
                n((b.lo[0] + i + 0.5) * s.x, (b.lo[1] + j + 0.5) * s.y, (b.lo[2] + k + 0.5) * s.z));
      level.push_back(std::move(box));
    }
    h.levels.push_back(std::move(level));
  }
  return h;
}

// The same field on cells of `cells` per side: the uniform path's input.
inline UniformGrid uniformCells(double side, int cells) {
  UniformGrid g;
  g.centering = Centering::Cell;
  g.dims = {cells, cells, cells};
  g.spacing = {side / cells, side / cells, side / cells};
  g.origin = {0, 0, 0};
  return g;
}

inline std::vector<double> uniformValues(const Field& n, const UniformGrid& g) {
  std::vector<double> values;
  values.reserve(g.sampleCount());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i)
        values.push_back(
            n((i + 0.5) * g.spacing.x, (j + 0.5) * g.spacing.y, (k + 0.5) * g.spacing.z));
  return values;
}

class UniformField final : public UniformInput {
public:
  UniformField(const Field& n, double side, int cells)
      : UniformInput(uniformValues(n, uniformCells(side, cells)), uniformCells(side, cells),
                     "uniform field") {}
};

} // namespace schlieren::testing
