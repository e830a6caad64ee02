// The medium's build against the render it serves: the float spline medium
// built slab by slab from a density volume, as the filter builds it (n = 1 +
// K rho per slab, the boundary-mean ambient, the in-place prefilter, the quiet
// map), and a Standard shadowgraph through it over the whole box, on THREADS
// threads: CPU time of the process and wall time of each.
//   schlieren_build_share [N] [PIXELS] [THREADS] [shock|gaussian] [build]
// shock: the harness's blast front (Scenes.h) on N^3 points over the same 20 mm
// cube, L = 0.1 m; gaussian: the bump of the gaussian scene (sigma 1 mm, Phi0 2
// um) on N^3 points over +-4 sigma, L = 0.1 m. "build": the build alone.
#include "Scenes.h"

#include "schlieren/imager/Imager.h"
#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/scene/Accuracy.h"
#include "schlieren/support/Constants.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

using namespace schlieren;

namespace {

struct Clock {
  std::clock_t cpu0 = std::clock();
  std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  double cpu() const { return double(std::clock() - cpu0) / CLOCKS_PER_SEC; }
  double wall() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  }
};

} // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 512;
  const int pixels = argc > 2 ? std::atoi(argv[2]) : 1024;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 1;
  const std::string sceneName = argc > 4 ? argv[4] : "shock";
  const bool buildOnly = argc > 5 && std::string(argv[5]) == "build";
  const double K = gladstoneDaleCoefficient("air", 532e-9);

  // The density volume in float, as a solver's output would come (outside the timing).
  UniformGrid grid;
  std::vector<float> rho(std::size_t(n) * std::size_t(n) * std::size_t(n));
  if (sceneName == "gaussian") {
    bench::GaussianScene g;
    g.cellsPerSigma = (n - 1) / 8.0;
    grid = g.grid();
    const bench::GaussianBump b = g.exact();
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          rho[grid.linearIndex(i, j, k)] =
              float((b.sample(grid.worldFromIndex({double(i), double(j), double(k)})).n - 1.0) / K);
  } else {
    bench::ShockScene s;
    s.points = n;
    grid = s.grid();
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          rho[grid.linearIndex(i, j, k)] =
              float(s.densityAt(length(grid.worldFromIndex({double(i), double(j), double(k)}))));
  }
  const ExecutionSettings ex{threads, false, 64};
  const std::size_t slab = std::size_t(n) * std::size_t(n);

  const Clock build;
  const SplineMedium<float> medium(
      grid,
      [&](int k, double* out, bool) {
        const float* in = rho.data() + std::size_t(k) * slab;
        for (std::size_t q = 0; q < slab; ++q)
          out[q] = 1.0 + K * double(in[q]);
      },
      std::nan(""), ex);
  const double buildCpu = build.cpu(), buildWall = build.wall();
  std::printf("%s %d^3, %d thread(s): build CPU %.2f s, wall %.2f s (quiet bricks %.1f %%)\n",
              sceneName.c_str(), n, threads, buildCpu, buildWall, 100 * medium.quietFraction());
  if (buildOnly) return 0;

  ShadowgraphConfig c;
  c.width = c.height = pixels;
  c.screenDistance = 0.1;
  c.execution = ex;
  applyAccuracy(Accuracy::Standard, grid.spacing.x, c);
  const Clock render;
  const ShadowgraphImage img = renderShadowgraph(medium, c);
  const double renderCpu = render.cpu(), renderWall = render.wall();
  std::printf("Standard %d^2 render: CPU %.2f s, wall %.2f s, %zu vertex rays, %.3g steps; "
              "build / render: CPU %.2f %%, wall %.2f %%\n",
              pixels, renderCpu, renderWall, img.tracedRays, double(img.vertexRays.steps),
              100 * buildCpu / renderCpu, 100 * buildWall / renderWall);
  return 0;
}
