#pragma once
// A deliberately plain reference kernel for the throughput comparison: float
// coefficients, 4 interleaved channels (n, grad n) on an unpadded grid, 64 taps
// with a clamped index computed per tap, RK4 on the unit-direction system. It is
// what a first straightforward implementation looks like, and the yardstick the
// core's kernel is measured against.
#include "schlieren/medium/Grid.h"
#include "schlieren/support/Vec3.h"

#include <cstdint>
#include <vector>

namespace bench {

struct NaiveMedium {
  schlieren::UniformGrid grid;
  std::vector<float> coeff; // sampleCount() x 4, x fastest
  double ambient = 1.0;
};

// Builds from the samples of n with the core's prefilter and differences.
NaiveMedium makeNaiveMedium(const schlieren::UniformGrid& g, const std::vector<double>& n);

// Traces one ray with fixed steps until it leaves the grid; returns the steps.
std::uint32_t naiveTrace(const NaiveMedium& m, schlieren::Vec3 r, schlieren::Vec3 w, double h);

} // namespace bench
