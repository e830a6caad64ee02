// Zoomed films of the demo volume in the core, as the filter renders them
// (renderScene, Standard accuracy, along +Y at 512 x 512): the full film and
// 2x and 4x windows around the plume and the blast wave, Shadowgraph at
// ScreenDistance 0.5 m and Schlieren at 0. Per render: wall time, rays traced,
// ray steps, and how far beyond the window light was launched against how far
// it had to be: the largest distance from the window of a launch point whose
// ray lands in it, over a lattice of rays traced at a quarter cell over the
// whole projection (the same trace settings).
//   schlieren_zoom_launch [demo_volume.vti] [repeats]
#include "VtiReader.h"

#include "UniformInput.h"
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/render/Render.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace schlieren;

namespace {

struct Landing {
  double u0, v0, u, v; // launch and landing on the focus plane (image axes)
};

// Rays over the whole projection every `h` m, carried to the focus plane.
std::vector<Landing> landings(const SplineMedium<float>& medium, const ShadowgraphConfig& c,
                              double h) {
  const Box b = medium.bounds();
  const std::array<int, 2> uv = imageAxes(c.axis);
  const double focus = 0.5 * (b.lo[c.axis] + b.hi[c.axis]) + c.screenDistance;
  std::vector<Landing> out;
  for (double v = b.lo[uv[1]]; v <= b.hi[uv[1]]; v += h)
    for (double u = b.lo[uv[0]]; u <= b.hi[uv[0]]; u += h) {
      double p[3], d[3] = {0, 0, 0};
      p[c.axis] = b.lo[c.axis], p[uv[0]] = u, p[uv[1]] = v;
      d[c.axis] = 1;
      const TraceResult r =
          traceRay(medium, c.trace, Ray{{p[0], p[1], p[2]}, {d[0], d[1], d[2]}, 0});
      if (r.status != RayStatus::Exited) continue;
      const double t = (focus - r.ray.r[c.axis]) / r.ray.w[c.axis];
      out.push_back(
          {u, v, r.ray.r[uv[0]] + t * r.ray.w[uv[0]], r.ray.r[uv[1]] + t * r.ray.w[uv[1]]});
    }
  return out;
}

double outside(const std::array<double, 4>& w, double u, double v) {
  return std::max({w[0] - u, u - w[2], w[1] - v, v - w[3], 0.0});
}

} // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "Data/demo_volume.vti";
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 1;
  const bench::VtiVolume vol = bench::readVti(path, "rho");
  const GladstoneDaleMixture air({}, 532e-9);
  std::vector<double> n(vol.values.size());
  air.refractiveIndex(vol.values.data(), {}, n.size(), n.data(), "rho");
  const int N = 512;
  const double lo = -0.044, pixel = 0.088 / N;
  struct Window {
    const char* name;
    int i0, j0, side; // full-film pixels: first along u = z, along v = x, per side
  };
  const Window windows[] = {{"full", 0, 0, N},
                            {"plume2x", 128, 221, 256},
                            {"plume4x", 192, 285, 128},
                            {"blast2x", 140, 41, 256},
                            {"blast4x", 204, 105, 128}};
  for (int mode = 0; mode < 2; ++mode) {
    Scene scene;
    scene.mode = mode == 0 ? ImagingMode::Shadowgraph : ImagingMode::Schlieren;
    scene.viewAxis = 2; // +Y
    scene.imageResolution = {N, N};
    scene.screenDistance = mode == 0 ? 0.5 : 0.0;
    std::vector<Landing> land;
    for (const Window& w : windows) {
      if (w.side != N)
        scene.imageWindow = {lo + w.i0 * pixel, lo + w.j0 * pixel, lo + (w.i0 + w.side) * pixel,
                             lo + (w.j0 + w.side) * pixel};
      std::vector<double> times;
      RenderOutputs out;
      for (int r = 0; r < repeats; ++r) {
        testing::UniformInput source(n, vol.grid, "demo volume");
        const auto t0 = std::chrono::steady_clock::now();
        out = renderScene(scene, source, RenderOptions{});
        times.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      std::sort(times.begin(), times.end());
      const ShadowgraphImage& img = out.image;
      const std::array<double, 4> win = out.layout.window;
      if (land.empty()) {
        testing::UniformInput source(n, vol.grid, "demo volume");
        const SampleGrid grid = source.describe(1.0);
        const ResolvedScene plan = planScene(scene, grid, source);
        const std::unique_ptr<SplineMedium<float>> medium =
            splineFromSamples(scene, vol.grid, n, std::nan(""), true);
        land = landings(*medium, plan.config, 0.25 * vol.grid.spacing.x);
        double largest = 0;
        for (const Landing& l : land)
          largest = std::max(largest, std::hypot(l.u - l.u0, l.v - l.v0));
        const Box b = medium->bounds();
        const std::vector<double> columns =
            columnDisplacements(medium->deflectionColumns(1), scene.screenDistance);
        std::printf(
            "%s: deflection bound %.4g rad, displacement bound %.4g m, largest column "
            "bound %.4g m, largest traced %.4g m (%zu rays)\n",
            mode ? "Schlieren" : "Shadowgraph", medium->deflectionBound(1),
            displacementBound(medium->deflectionBound(1), b.hi.y - b.lo.y, scene.screenDistance),
            *std::max_element(columns.begin(), columns.end()), largest, land.size());
      }
      // How far beyond the window light had to be launched, and was.
      double needed = 0;
      for (const Landing& l : land)
        if (outside(win, l.u, l.v) == 0) needed = std::max(needed, outside(win, l.u0, l.v0));
      const std::array<double, 4>& L = img.launched;
      const double margin = 2 * std::min(out.layout.spacing[0], out.layout.spacing[1]);
      const double launched =
          std::max({win[0] - L[0], L[2] - win[2], win[1] - L[1], L[3] - win[3]}) - margin;
      std::printf("%-11s %-7s %6.2f s (median of %d)  %8zu rays  %11.4g steps  launched %.3g mm "
                  "beyond the window (+ margin), needed %.3g mm\n",
                  mode ? "Schlieren" : "Shadowgraph", w.name, times[times.size() / 2], repeats,
                  img.tracedRays, double(img.vertexRays.steps), launched * 1e3, needed * 1e3);
      std::fflush(stdout);
    }
  }
  return 0;
}
