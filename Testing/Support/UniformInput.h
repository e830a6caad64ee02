#pragma once
// n on a uniform grid (x fastest) as a front end hands it to the core, slab
// by slab: the tests' and the benchmarks' scene input for a field they hold.
#include "schlieren/medium/Grid.h"
#include "schlieren/render/Render.h"

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace schlieren::testing {

class UniformInput : public SceneInput {
public:
  UniformInput(std::vector<double> n, const UniformGrid& g, std::string kind)
      : n_(std::move(n)), g_(g), kind_(std::move(kind)) {}
  SampleGrid describe(double) override {
    SampleGrid s;
    s.grid = g_;
    s.dims = g_.dims;
    s.bounds = g_.bounds();
    s.cellSize = g_.spacing.x;
    s.kind = kind_;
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
  std::vector<double> n_;
  UniformGrid g_;
  std::string kind_;
};

} // namespace schlieren::testing
