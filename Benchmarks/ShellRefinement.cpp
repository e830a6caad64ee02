// Adaptive beam refinement on a thin spherical shell (a blast front two cells
// thick on a 96^3 grid, 128^2 shadowgraph 0.3 m past it, where beams fold into
// caustics): RMS error against uniform subdivision 16, rays traced and wall
// (CPU) time on one core, for the runs named on the command line (see main). Prints
// a Markdown table (Benchmarks/README.md).
#include "Scenes.h"

#include "schlieren/imager/Imager.h"
#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/scene/Accuracy.h"

#include <cmath>
#include <cstdio>
#include <ctime>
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

int main(int argc, char** argv) {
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
    // CPU time of the one thread: the machine is shared, its wall time drifts.
    const std::clock_t t0 = std::clock();
    Run r{label, renderShadowgraph(medium, c), 0};
    r.wall = double(std::clock() - t0) / CLOCKS_PER_SEC;
    std::fprintf(stderr, "%s: %.1f s\n", label.c_str(), r.wall);
    return r;
  };
  auto preset = [&](Accuracy a) {
    ShadowgraphConfig c = base;
    applyAccuracy(a, cell, c);
    return c;
  };
  // The reference is cached in `ref` (argv[1], if given): it takes minutes.
  std::vector<double> ref;
  const std::string cache = argc > 1 ? argv[1] : "";
  if (FILE* f = cache.empty() ? nullptr : std::fopen(cache.c_str(), "rb")) {
    ref.resize(std::size_t(base.width) * base.height);
    if (std::fread(ref.data(), sizeof(double), ref.size(), f) != ref.size()) ref.clear();
    std::fclose(f);
  }
  if (cache == "none") ref.assign(std::size_t(base.width) * base.height, 0.0); // rays only
  if (ref.empty()) {
    ShadowgraphConfig c = preset(Accuracy::Reference);
    c.refinement.mode = BeamRefinementMode::Uniform;
    c.beamSubdivision = 16;
    ref = render("uniform 16 (reference)", c).img.irradiance;
    if (FILE* f = cache.empty() ? nullptr : std::fopen(cache.c_str(), "wb")) {
      std::fwrite(ref.data(), sizeof(double), ref.size(), f);
      std::fclose(f);
    }
  }
  std::printf("| run | rays | CPU s | RMS | levels |\n|---|---|---|---|---|\n");
  auto row = [&](const Run& r) {
    std::printf("| %s | %zu | %.2f | %.2e | %d |\n", r.label.c_str(), r.img.tracedRays, r.wall,
                rms(r.img.irradiance, ref), r.img.refinementLevels);
    std::fflush(stdout);
  };
  // Arguments after the cache: "u4" (uniform, Reference's trace), "Draft",
  // "Standard", "Reference" (the presets), "a2,0.01,3" (adaptive from
  // subdivision 2 to 0.01 within 3 levels; a fourth number picks the trace
  // of Draft 0, Standard 1 or Reference 2, the default).
  const char* names[] = {"Draft", "Standard", "Reference"};
  for (int k = 2; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg[0] == 'u') {
      ShadowgraphConfig c = preset(Accuracy::Reference);
      c.refinement.mode = BeamRefinementMode::Uniform;
      c.beamSubdivision = std::stoi(arg.substr(1));
      row(render("uniform " + arg.substr(1), c));
    } else if (arg[0] == 'a') {
      int sub = 2, levels = 3, trace = 2;
      double tolerance = 0.01;
      std::sscanf(arg.c_str() + 1, "%d,%lf,%d,%d", &sub, &tolerance, &levels, &trace);
      ShadowgraphConfig c = preset(Accuracy(trace));
      c.beamSubdivision = sub;
      c.refinement = {BeamRefinementMode::Adaptive, tolerance, levels};
      row(render("adaptive from " + std::to_string(sub) + " to " + arg.substr(3), c));
    } else {
      for (int a = 0; a < 3; ++a)
        if (arg == names[a]) row(render("preset " + arg, preset(Accuracy(a))));
    }
  }
  return 0;
}
