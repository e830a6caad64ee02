#pragma once
// Nested levels of a field given as a function (the tests' and the
// benchmarks' AMR hierarchies): every level's boxes of cell-centre values,
// and the same field on one uniform grid at the finest spacing, as a front
// end would hand either to the core.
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
class UniformField final : public SceneInput {
public:
  UniformField(const Field& n, double side, int cells) {
    g_.centering = Centering::Cell;
    g_.dims = {cells, cells, cells};
    g_.spacing = {side / cells, side / cells, side / cells};
    g_.origin = {0, 0, 0};
    for (int k = 0; k < cells; ++k)
      for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i)
          n_.push_back(
              n((i + 0.5) * g_.spacing.x, (j + 0.5) * g_.spacing.y, (k + 0.5) * g_.spacing.z));
  }
  SampleGrid describe(double) override {
    SampleGrid s;
    s.grid = g_;
    s.dims = g_.dims;
    s.bounds = g_.bounds();
    s.cellSize = g_.spacing.x;
    s.kind = "uniform field";
    return s;
  }
  bool bySlabs() const override { return true; }
  void slab(int k, double* out, bool) override {
    const std::size_t s = std::size_t(g_.dims[0]) * std::size_t(g_.dims[1]);
    std::copy(n_.begin() + std::ptrdiff_t(s * std::size_t(k)),
              n_.begin() + std::ptrdiff_t(s * std::size_t(k + 1)), out);
  }
  std::vector<double> all(std::string&) override { return n_; }
  double valuesPerSample() const override { return 1.0; }
  const UniformGrid& grid() const { return g_; }

private:
  UniformGrid g_;
  std::vector<double> n_;
};

} // namespace schlieren::testing
