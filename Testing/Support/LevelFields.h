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
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace schlieren::testing {

using Field = std::function<double(double, double, double)>; // n at a point, m

// A level-l box in level-l cells.
struct BoxSpec {
  std::array<int, 3> lo, cells;
};

// h's levels (its origin, spacing and ratio set): boxes[l] level l's boxes,
// n at their cells' centres.
inline void addLevels(LevelHierarchy& h, const Field& n,
                      const std::vector<std::vector<BoxSpec>>& boxes) {
  for (std::size_t l = 0; l < boxes.size(); ++l) {
    const Vec3 s = h.spacing(int(l));
    std::vector<LevelBox> level;
    for (const BoxSpec& b : boxes[l]) {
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
}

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
  addLevels(h, n, all);
  return h;
}

// Levels long enough to cut into pieces (LevelPieces.h): 200 x 20 x 16
// level-0 cells of 5 mm; bumps along x, each under level-1
// boxes (one touching the y face, one the x face, two merged into one
// cluster across a cut), level 2 inside two of them.
inline LevelHierarchy longLevels() {
  const auto n = [](double x, double y, double z) {
    double v = 1.0003;
    for (double c : {0.15, 0.28, 0.45, 0.62, 0.9}) {
      const double d2 = (x - c) * (x - c) + (y - 0.05) * (y - 0.05) + (z - 0.04) * (z - 0.04);
      v += 2e-4 * std::exp(-d2 / (2 * 1e-4));
    }
    return v;
  };
  const std::vector<std::vector<BoxSpec>> boxes{
      {{{0, 0, 0}, {200, 20, 16}}},
      {{{40, 0, 4}, {40, 20, 24}},
       {{90, 4, 6}, {25, 12, 20}},
       {{118, 20, 6}, {22, 16, 20}},
       {{160, 8, 6}, {60, 24, 20}},
       {{226, 6, 6}, {44, 28, 20}},
       {{340, 10, 0}, {60, 20, 32}}},
      {{{340, 24, 20}, {80, 32, 24}}, {{700, 24, 8}, {90, 32, 48}}}};
  LevelHierarchy h;
  h.origin = {-0.5, -0.05, -0.04};
  h.spacing0 = {5e-3, 5e-3, 5e-3};
  h.cells0 = {200, 20, 16};
  h.ratio = 2;
  addLevels(h, n, boxes);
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
