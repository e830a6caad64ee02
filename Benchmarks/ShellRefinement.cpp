// Adaptive beam refinement on a thin spherical shell (a blast front two cells
// thick on a 96^3 grid, 128^2 shadowgraph 0.3 m past it, where beams fold into
// caustics): RMS error against uniform subdivision 16, rays traced and wall
// time on one core, for the uniform ladder, the Accuracy presets and a grid of
// adaptive settings. Prints a Markdown table (Benchmarks/README.md).
#include "Scenes.h"

#include "schlieren/Accuracy.h"
#include "schlieren/GladstoneDale.h"
#include "schlieren/Imager.h"
#include "schlieren/SplineMedium.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace schlieren;

namespace {

struct Run {
  std::string label;
  ShadowgraphImage img;
  double wall = 0;
};

double rms(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / double(a.size()));
}

} // namespace

int main() {
  bench::ShockScene s;
  s.points = 96;
  const double cell = 2 * s.half / (s.points - 1);
  s.halfWidth = cell; // 10-90 % rise over about two cells
  s.decay = 2 * cell; // and as thin behind: a shell
  const UniformGrid grid = s.grid();
  const std::vector<double> rho = s.density();
  const GladstoneDaleMixture air({}, 532e-9);
  std::vector<double> n(rho.size());
  air.refractiveIndex(rho.data(), {}, rho.size(), n.data(), "rho");
  const double ambient = 1.0 + gladstoneDaleCoefficient("air", 532e-9) * s.rhoAmbient;
  const SplineMedium<float> medium(grid, n.data(), n.size(), ambient);

  ShadowgraphConfig base;
  base.width = base.height = 128;
  base.window = {-8e-3, -8e-3, 8e-3, 8e-3};
  base.screenDistance = 0.3;
  base.sourceMap = false;
  base.execution = {1, false, 64};
  auto render = [&](const std::string& label, ShadowgraphConfig c) {
    const auto t0 = std::chrono::steady_clock::now();
    Run r{label, renderShadowgraph(medium, c), 0};
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "%s: %.1f s\n", label.c_str(), r.wall);
    return r;
  };
  auto preset = [&](Accuracy a) {
    ShadowgraphConfig c = base;
    applyAccuracy(a, cell, c);
    return c;
  };
  std::vector<Run> runs;
  const Run ref = [&] {
    ShadowgraphConfig c = preset(Accuracy::Reference);
    c.refinement.mode = BeamRefinementMode::Uniform;
    c.beamSubdivision = 16;
    return render("uniform 16 (reference)", c);
  }();
  for (int sub : {1, 2, 4, 8}) {
    ShadowgraphConfig c = preset(Accuracy::Reference);
    c.refinement.mode = BeamRefinementMode::Uniform;
    c.beamSubdivision = sub;
    runs.push_back(render("uniform " + std::to_string(sub), c));
  }
  const char* names[] = {"Draft", "Standard", "Reference"};
  for (int a = 0; a < 3; ++a)
    runs.push_back(render(std::string("preset ") + names[a], preset(Accuracy(a))));
  struct Setting {
    int sub;
    double tolerance;
    int levels;
  };
  for (const Setting& g : std::vector<Setting>{{1, 0.03, 2},
                                               {1, 0.01, 2},
                                               {2, 0.03, 2},
                                               {2, 0.01, 2},
                                               {2, 0.003, 2},
                                               {2, 0.003, 3},
                                               {2, 0.001, 3},
                                               {2, 3e-4, 3},
                                               {4, 0.001, 2}}) {
    ShadowgraphConfig c = preset(Accuracy::Reference);
    c.beamSubdivision = g.sub;
    c.refinement = {BeamRefinementMode::Adaptive, g.tolerance, g.levels};
    char label[96];
    std::snprintf(label, sizeof label, "adaptive sub %d tol %g levels %d", g.sub, g.tolerance,
                  g.levels);
    runs.push_back(render(label, c));
  }
  std::printf("| run | rays | wall s | RMS | levels |\n|---|---|---|---|---|\n");
  std::printf("| %s | %zu | %.1f | 0 | %d |\n", ref.label.c_str(), ref.img.tracedRays, ref.wall,
              ref.img.refinementLevels);
  for (const Run& r : runs)
    std::printf("| %s | %zu | %.2f | %.2e | %d |\n", r.label.c_str(), r.img.tracedRays, r.wall,
                rms(r.img.irradiance, ref.img.irradiance), r.img.refinementLevels);
  return 0;
}
