// The render end to end against the plain kernel (NaiveKernel.h) on the same
// ray steps: the filter's scene in the core. rho = 1.2 + 2 exp(-r^2 / 2 s^2)
// kg/m^3, s = 5 mm, on N^3 points over +-20 mm, n = 1 + K rho (air, 532 nm);
// shadowgraph at 0.5 m, WIDTH^2 pixels, one beam vertex per pixel corner,
// fixed steps of 0.5 cell, film only, all threads given. Wall time, best of
// `repeats` (and the process's CPU time of that run: steadier on a shared
// machine), for the batched lookup and the one-ray lookup of the spline
// medium, then the plain kernel tracing parallel rays over the launched
// rectangle, scaled to the render's step count.
//   schlieren_end_to_end [N WIDTH THREADS repeats]   (default 128 512 2 3)
#include "DensityBump.h"
#include "NaiveKernel.h"

#include "schlieren/imager/Imager.h"
#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Shadowgraph.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <thread>
#include <vector>

using namespace schlieren;

namespace {

double seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double cpuSeconds() {
  return double(std::clock()) / CLOCKS_PER_SEC;
}

// Keeps the best wall time and the CPU time of that run.
struct Best {
  double wall = INFINITY, cpu = 0;
  void add(double w, double c) {
    if (w < wall) wall = w, cpu = c;
  }
};

} // namespace

int main(int argc, char** argv) {
  const int N = argc > 1 ? std::atoi(argv[1]) : 128, width = argc > 2 ? std::atoi(argv[2]) : 512;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 2,
            repeats = argc > 4 ? std::atoi(argv[4]) : 3;
  UniformGrid g;
  g.dims = {N, N, N};
  const double h = 40e-3 / (N - 1);
  const schlierentest::Bump bump;
  g.spacing = {h, h, h};
  g.origin = {-20e-3, -20e-3, -20e-3};
  const double K = gladstoneDaleCoefficient("air", 532e-9);
  std::vector<double> n(g.sampleCount());
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i) {
        const Vec3 p = g.worldFromIndex({double(i), double(j), double(k)});
        n[g.linearIndex(i, j, k)] = 1.0 + K * (bump.Rho0 + bump.Excess(dot(p, p)));
      }
  SplineMedium<float> medium(g, n.data(), n.size(), 1.0 + K * bump.Rho0);

  ShadowgraphConfig c;
  c.width = c.height = width;
  c.screenDistance = 0.5;
  c.beamSubdivision = 1;
  c.trace.stepSize = 0.5 * h;
  c.sourceMap = false;
  c.execution = {threads, false, 64};
  Best best[2];
  ShadowgraphImage img[2];
  for (int r = 0; r < repeats; ++r)
    for (int batched = 1; batched >= 0; --batched) {
      medium.setBatchedSampling(batched != 0);
      const double t0 = seconds(), c0 = cpuSeconds();
      img[batched] = renderShadowgraph(medium, c);
      best[batched].add(seconds() - t0, cpuSeconds() - c0);
    }
  double dI = 0;
  for (std::size_t q = 0; q < img[0].irradiance.size(); ++q)
    dI = std::max(dI, std::fabs(img[0].irradiance[q] - img[1].irradiance[q]));
  const double steps = double(img[1].vertexRays.steps);

  // The plain kernel: parallel rays along +z over the launched rectangle, a
  // (WIDTH + 1)^2 lattice like the vertices, rows split over the threads.
  const bench::NaiveMedium naive = bench::makeNaiveMedium(g, n);
  const std::array<double, 4> L = img[1].launched;
  const int side = width + 1;
  Best naiveBest;
  double naiveSteps = 0;
  for (int r = 0; r < repeats; ++r) {
    std::atomic<std::uint64_t> total{0};
    std::atomic<int> nextRow{0};
    const double t0 = seconds(), c0 = cpuSeconds();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        std::uint64_t mine = 0;
        for (int j = nextRow++; j < side; j = nextRow++)
          for (int i = 0; i < side; ++i) {
            const Vec3 p{L[0] + (L[2] - L[0]) * i / (side - 1),
                         L[1] + (L[3] - L[1]) * j / (side - 1), g.origin.z};
            mine += bench::naiveTrace(naive, p, {0, 0, 1}, c.trace.stepSize);
          }
        total += mine;
      });
    for (std::thread& t : pool)
      t.join();
    naiveBest.add(seconds() - t0, cpuSeconds() - c0);
    naiveSteps = double(total);
  }
  const double scale = steps / naiveSteps;
  std::printf("%d^3, %d^2, %d thread(s), best of %d (wall s, CPU s of all threads)\n", N, width,
              threads, repeats);
  std::printf("render, batched lookup:  %.3f, %.3f; %.0f ray steps\n", best[1].wall, best[1].cpu,
              steps);
  std::printf("render, one-ray lookup:  %.3f, %.3f; largest |dI| against batched %.3g\n",
              best[0].wall, best[0].cpu, dI);
  std::printf("plain kernel:            %.3f, %.3f for %.0f steps; %.3f, %.3f for the render's\n",
              naiveBest.wall, naiveBest.cpu, naiveSteps, naiveBest.wall * scale,
              naiveBest.cpu * scale);
  std::printf("plain / render, wall: batched %.2f, one-ray %.2f; CPU: batched %.2f, one-ray %.2f\n",
              naiveBest.wall * scale / best[1].wall, naiveBest.wall * scale / best[0].wall,
              naiveBest.cpu * scale / best[1].cpu, naiveBest.cpu * scale / best[0].cpu);
  return 0;
}
