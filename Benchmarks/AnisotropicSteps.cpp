// Steps on anisotropic cells (TraceSettings::cellScale) against steps of the
// smallest spacing everywhere: a sheet of n thin across x on cells of 0.1 x
// 10 x 10 mm (129 x 33 x 33 points), Standard's trace, shadowgraph at L = 2 m
// viewed along z (across the thin cells) and along x, one core. Prints steps
// per ray, CPU seconds and the largest film difference.
#include "schlieren/medium/Ambient.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/scene/Scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

using namespace schlieren;

int main() {
  UniformGrid g;
  g.dims = {129, 33, 33};
  g.spacing = {1e-4, 1e-2, 1e-2};
  g.origin = {-6.4e-3, -0.16, -0.16};
  std::vector<double> n(g.sampleCount());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const Vec3 p = g.worldFromIndex({double(i), double(j), double(k)});
        const double x = p.x - 2e-4;
        n[g.linearIndex(i, j, k)] =
            1.0003 + 2e-5 * std::exp(-x * x / (2 * 1e-3 * 1e-3) -
                                     (p.y * p.y + p.z * p.z) / (2 * 0.05 * 0.05));
      }
  const SplineMedium<float> medium(g, n.data(), n.size(), boundaryMeanIndex(n.data(), g.dims));
  for (int view : {4, 0}) {
    Scene scene;
    scene.mode = ImagingMode::Shadowgraph;
    scene.viewAxis = view;
    scene.imageResolution = view == 4 ? std::array<int, 2>{32, 256} : std::array<int, 2>{256, 256};
    scene.screenDistance = 2.0;
    ShadowgraphConfig c = resolveScene(scene, g.spacing.x, {0, 0, 0}, medium.bounds()).config;
    c.execution.serial = true;
    ShadowgraphImage img[2];
    double cpu[2];
    for (int after = 0; after < 2; ++after) {
      if (after) c.trace.cellScale = {1, 100, 100}; // as renderScene sets it for these cells
      const std::clock_t t0 = std::clock();
      img[after] = renderShadowgraph(medium, c);
      cpu[after] = double(std::clock() - t0) / CLOCKS_PER_SEC;
    }
    double diff = 0, contrast = 0;
    for (std::size_t i = 0; i < img[0].irradiance.size(); ++i) {
      diff = std::max(diff, std::fabs(img[1].irradiance[i] - img[0].irradiance[i]));
      contrast = std::max(contrast, std::fabs(img[0].irradiance[i] - 1.0));
    }
    for (int after = 0; after < 2; ++after)
      std::printf("view %s %s: %.1f steps per ray, %.3f s CPU\n", view == 4 ? "+Z" : "+X",
                  after ? "cells along the ray" : "smallest spacing",
                  double(img[after].vertexRays.steps) / double(img[after].tracedRays), cpu[after]);
    std::printf("view %s: largest film difference %.3g (film contrast %.3g)\n",
                view == 4 ? "+Z" : "+X", diff, contrast);
  }
}
