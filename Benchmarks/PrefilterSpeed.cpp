// The cubic B-spline prefilter of an N^3 volume: the whole-volume recursive
// double prefilter (prefilterVolume) against the in-place direct one on the
// padded float coefficients (prefilterPadded, which the spline derivative
// builds with), their largest difference relative to the largest
// coefficient, and the spline medium's whole build from slabs. Best of 3,
// wall time, all threads.
//   schlieren_prefilter_benchmark [N]
#include "schlieren/medium/PrefilterInPlace.h"
#include "schlieren/medium/SplineMedium.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <vector>

using namespace schlieren;

namespace {

template <class F> double bestOf3(F&& f) {
  double best = INFINITY;
  for (int r = 0; r < 3; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

double value(std::size_t i, std::size_t j, std::size_t k) {
  return 1e-4 * std::sin(0.05 * double(i)) * std::cos(0.03 * double(j + 2 * k));
}

} // namespace

int main(int argc, char* argv[]) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 512;
  const std::array<int, 3> dims{n, n, n};
  const std::size_t N = std::size_t(n), count = N * N * N;
  const double points = double(count);
  std::vector<double> d(count);
  {
    const double t = bestOf3([&] {
      for (std::size_t q = 0; q < count; ++q)
        d[q] = value(q % N, (q / N) % N, q / (N * N));
      prefilterVolume(d.data(), dims, Mirror::WholeSample);
    });
    std::cout << n << "^3 double prefilterVolume (with its fill): " << t << " s\n";
  }
  {
    const std::size_t P = N + 4;
    std::vector<float> c(P * P * P);
    double fill = INFINITY;
    const double t = bestOf3([&] {
      const auto t0 = std::chrono::steady_clock::now();
      for (std::size_t k = 0; k < N; ++k)
        for (std::size_t j = 0; j < N; ++j)
          for (std::size_t i = 0; i < N; ++i)
            c[((k + 2) * P + j + 2) * P + i + 2] = float(value(i, j, k));
      fill = std::min(fill,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      prefilterPadded(c.data(), dims, 2, Mirror::WholeSample);
    });
    std::cout << n << "^3 float prefilterPadded (with its fill): " << t << " s, fill alone " << fill
              << " s; prefilter " << (t - fill)
              << " s = " << 3 * 2 * 4.0 * points / (t - fill) / 1e9
              << " GB/s (3 passes, read and write)\n";
    double worst = 0, largest = 0;
    for (std::size_t k = 0; k < N; ++k)
      for (std::size_t j = 0; j < N; ++j)
        for (std::size_t i = 0; i < N; ++i) {
          const double r = d[(k * N + j) * N + i];
          worst = std::max(worst, std::fabs(double(c[((k + 2) * P + j + 2) * P + i + 2]) - r));
          largest = std::max(largest, std::fabs(r));
        }
    std::cout << n << "^3 float direct against double recursive: largest difference "
              << worst / largest << " of the largest coefficient\n";
  }
  UniformGrid g;
  g.dims = dims;
  g.spacing = {1e-4, 1e-4, 1e-4};
  const double t = bestOf3([&] {
    const SplineMedium<float> m(
        g,
        [&](int k, double* slab, bool) {
          for (std::size_t j = 0; j < N; ++j)
            for (std::size_t i = 0; i < N; ++i)
              slab[j * N + i] = 1.0 + value(i, j, std::size_t(k));
        },
        1.0);
    if (m.storageBytes() == 0) std::abort();
  });
  std::cout << n << "^3 SplineMedium<float> from slabs (fill, prefilter, quiet map): " << t
            << " s\n";
  return 0;
}
