// A curvilinear medium's build (best of 3) and 1e6 lookups at scattered
// points, on a warped and a stretched n^3 grid with a Gaussian bump of n:
// what the direct-form prefilter and the whole grid's frame cost on one rank.
//   schlieren_curvilinear_build [n, 128]
#include "schlieren/medium/CurvilinearMedium.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace schlieren;

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double fraction(double x) {
  return x - std::floor(x);
}

} // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 128;
  for (int stretched = 0; stretched < 2; ++stretched) {
    const std::array<int, 3> dims{n, n, n};
    std::vector<double> points, samples;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const double u = double(i) / (n - 1), v = double(j) / (n - 1), w = double(k) / (n - 1);
          const double x = stretched ? 0.5 * u * (1 + u) : u + 0.01 * std::sin(6 * v);
          const double y = stretched ? std::tanh(2 * (v - 0.5)) : v + 0.01 * std::sin(5 * w);
          const double z = stretched ? w : w + 0.01 * std::sin(4 * u);
          points.insert(points.end(), {x, y, z});
          const double r2 = (x - 0.5) * (x - 0.5) + y * y + (z - 0.5) * (z - 0.5);
          samples.push_back(1.0003 + 1e-4 * std::exp(-30 * r2));
        }
    double best = INFINITY, lookups = 0, sum = 0;
    for (int run = 0; run < 3; ++run) {
      const auto t0 = std::chrono::steady_clock::now();
      const CurvilinearMedium m(dims, points.data(), points.size(), samples.data(), samples.size(),
                                1.0003);
      best = std::min(best, seconds(t0));
      if (run < 2) continue;
      const Box b = m.bounds();
      const auto t1 = std::chrono::steady_clock::now();
      for (int q = 0; q < 1000000; ++q) {
        const Vec3 p{b.lo.x + fraction(q * 0.6180339887) * (b.hi.x - b.lo.x),
                     b.lo.y + fraction(q * 0.4142135624) * (b.hi.y - b.lo.y),
                     b.lo.z + fraction(q * 0.7320508076) * (b.hi.z - b.lo.z)};
        sum += m.sample(p).n;
      }
      lookups = seconds(t1);
    }
    std::printf("%s %d^3: build %.3f s, 1e6 lookups %.3f s (sum of n %.6f)\n",
                stretched ? "stretched" : "warped", n, best, lookups, sum);
  }
  return 0;
}
