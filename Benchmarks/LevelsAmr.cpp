// Nested levels of refinement through the core's multi-resolution medium
// (LevelMedium.h, renderLevels) against the same field on a uniform grid at
// the finest spacing (renderScene), and both against the analytic field
// itself (its exact n and grad n traced with the same settings). The scenes
// are Benchmarks/amr.py's: 32^3 coarse cells over a 0.1 m cube, ratio 2, a
// Gaussian bump and a planar tanh front 3 finest cells thick on 2 and 3
// levels, and a narrow bump (ambient to 1e-10 past about 5 sigma, where the
// level-0 cells are quiet) on the bump's levels; a shadowgraph at 0.5 m along z, 256 x 256 pixels.
// Per render: RMS of the film's difference from the analytic film and from the uniform one (units
// of the undisturbed irradiance), the largest difference within 3 finest cells of a level boundary
// (seen along z) over the RMS elsewhere, the medium's bytes, the render's peak resident memory
// above what the process held before it (MB) and its wall time; then the steps per ray along z
// through either medium, and within 3 finest cells of a level boundary the levels film's largest
// difference from the analytic one against that of level 0 alone (the field on level 0's cells
// everywhere); then the levels' quiet cells, steps per ray and film time with and without crossing
// them straight, and the two films' largest difference. Figures only.
//   schlieren_levels_benchmark [repeats]
#include "LevelFields.h"
#include "RayGrid.h"

#include "schlieren/medium/LevelMedium.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/rays/TraceBatch.h"
#include "schlieren/render/RenderLevels.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <malloc.h>
#include <string>
#include <vector>

using namespace schlieren;
using schlieren::testing::BoxSpec;

namespace {

constexpr double kSide = 0.1, kGd = 2.27e-4;
constexpr int kCoarse = 32, kPixels = 256;

// n and grad n of a density field with its gradient, exactly.
struct AnalyticMedium {
  std::function<MediumSample(const Vec3&)> field;
  double ambient;
  MediumSample sample(const Vec3& p) const { return field(p); }
  Box bounds() const { return {{0, 0, 0}, {kSide, kSide, kSide}}; }
  double ambientIndex() const { return ambient; }
};

MediumSample bumpAt(const Vec3& p, double s) {
  const Vec3 d = p - Vec3{0.05, 0.05, 0.05};
  const double e = 0.6 * std::exp(-dot(d, d) / (2 * s * s));
  return {1 + kGd * (1.2 + e), d * (-kGd * e / (s * s))};
}

MediumSample shockAt(const Vec3& p, double hf) {
  const double a = 2 / (3 * hf), t = std::tanh(a * (p.x - 0.05));
  return {1 + kGd * (1.2 + 0.05 * (1 + t)), {kGd * 0.05 * a * (1 - t * t), 0, 0}};
}

long memoryKb(const char* field) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(f, line))
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + key.size());
  return 0;
}

// Resets the high-water mark; returns the resident size now (kB).
long resetPeak() {
  malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
  return memoryKb("VmRSS");
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Timed {
  std::vector<double> film;
  double time = INFINITY, peakMb = 0;
};

template <class F> Timed timed(int repeats, F&& render) {
  Timed t;
  for (int r = 0; r < repeats; ++r) {
    const long before = resetPeak();
    const auto t0 = std::chrono::steady_clock::now();
    RenderOutputs out = render();
    t.time = std::min(t.time, seconds(t0));
    if (r == 0) t.peakMb = double(memoryKb("VmHWM") - before) / 1024.0;
    t.film = std::move(out.image.irradiance);
  }
  return t;
}

// Pixels within 3 finest cells of a refined box's face inside the cube, as
// seen along z (film u = x, v = y).
std::vector<char> boundaryBand(const std::vector<std::vector<BoxSpec>>& boxes, double hf) {
  std::vector<char> band(std::size_t(kPixels) * kPixels, 0);
  for (int j = 0; j < kPixels; ++j)
    for (int i = 0; i < kPixels; ++i) {
      const double u = (i + 0.5) / kPixels * kSide, v = (j + 0.5) / kPixels * kSide;
      for (std::size_t l = 0; l < boxes.size(); ++l) {
        const double h = kSide / kCoarse / std::pow(2.0, double(l + 1));
        for (const BoxSpec& b : boxes[l]) {
          const double b0[2] = {b.lo[0] * h, b.lo[1] * h},
                       b1[2] = {(b.lo[0] + b.cells[0]) * h, (b.lo[1] + b.cells[1]) * h};
          const bool nearX = v > b0[1] - 3 * hf && v < b1[1] + 3 * hf;
          const bool nearY = u > b0[0] - 3 * hf && u < b1[0] + 3 * hf;
          for (double face : {b0[0], b1[0]})
            if (face > 1e-12 && face < kSide - 1e-12 && std::fabs(u - face) < 3 * hf && nearX)
              band[std::size_t(j) * kPixels + std::size_t(i)] = 1;
          for (double face : {b0[1], b1[1]})
            if (face > 1e-12 && face < kSide - 1e-12 && std::fabs(v - face) < 3 * hf && nearY)
              band[std::size_t(j) * kPixels + std::size_t(i)] = 1;
        }
      }
    }
  return band;
}

struct Difference {
  double rms, bandOverRest;
};
Difference compare(const std::vector<double>& a, const std::vector<double>& b,
                   const std::vector<char>& band) {
  double all = 0, rest = 0, restN = 0, bandMax = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = a[i] - b[i];
    all += d * d;
    if (band[i])
      bandMax = std::max(bandMax, std::fabs(d));
    else
      rest += d * d, ++restN;
  }
  return {std::sqrt(all / double(a.size())), bandMax / std::sqrt(rest / std::max(1.0, restN))};
}

} // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 1;
  // Large blocks straight from the system and back to it when freed, so that
  // each render's peak is its own (as amr.py sets it).
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  struct Case {
    const char* field;
    int levels;
    std::vector<std::vector<BoxSpec>> boxes; // levels 1 ..
    double sigma = 0;                        // a bump's; 0: the shock
  };
  const std::vector<Case> cases = {
      {"bump", 2, {{{{16, 16, 16}, {32, 32, 32}}}}, 0.012},
      {"bump", 3, {{{{8, 8, 8}, {48, 48, 48}}}, {{{32, 32, 32}, {64, 64, 64}}}}, 0.012},
      {"shock", 2, {{{{24, 0, 0}, {16, 64, 64}}}}},
      {"shock", 3, {{{{16, 0, 0}, {32, 64, 64}}}, {{{48, 0, 0}, {32, 128, 128}}}}},
      // Ambient (to 1e-10) beyond about 3 sigma: quiet cells around it.
      {"narrow bump", 2, {{{{16, 16, 16}, {32, 32, 32}}}}, 0.006},
      {"narrow bump", 3, {{{{8, 8, 8}, {48, 48, 48}}}, {{{32, 32, 32}, {64, 64, 64}}}}, 0.006},
  };
  Scene scene;
  scene.mode = ImagingMode::Shadowgraph;
  scene.screenDistance = 0.5;
  scene.imageResolution = {kPixels, kPixels};
  std::printf("%d^3 coarse cells over a %.1f m cube, ratio 2; shadowgraph at 0.5 m, %d x %d, "
              "Standard accuracy; best of %d\n",
              kCoarse, kSide, kPixels, kPixels, repeats);
  std::printf("| field | levels | input | samples | medium bytes | RMS vs analytic | x uniform's | "
              "RMS vs uniform | boundary / elsewhere (vs analytic) | (vs uniform) | peak MB | "
              "time s | x uniform |\n");
  for (const Case& c : cases) {
    const int fineCells = kCoarse << (c.levels - 1);
    const double hf = kSide / fineCells;
    const double sigma = c.sigma;
    const std::function<MediumSample(const Vec3&)> exact =
        sigma > 0 ? std::function<MediumSample(const Vec3&)>(
                        [sigma](const Vec3& p) { return bumpAt(p, sigma); })
                  : [hf](const Vec3& p) { return shockAt(p, hf); };
    const schlieren::testing::Field n = [&](double x, double y, double z) {
      return exact({x, y, z}).n;
    };
    const std::vector<char> band = boundaryBand(c.boxes, hf);

    // The analytic film: the exact field, traced with the same settings.
    const ResolvedScene plan =
        resolveScene(scene, hf, {0, 0, 0}, Box{{0, 0, 0}, {kSide, kSide, kSide}});
    const AnalyticMedium analytic{exact, exact({0, 0, 0}).n};
    const ShadowgraphImage truth = renderShadowgraph(analytic, plan.config);

    schlieren::testing::UniformField uniform(n, kSide, fineCells);
    const Timed u = timed(repeats, [&] { return renderScene(scene, uniform, RenderOptions{}); });
    const SplineMedium<float> uniformMedium(
        uniform.grid(), [&](int k, double* s, bool r) { uniform.slab(k, s, r); }, std::nan(""));
    const LevelHierarchy levels = schlieren::testing::levelsOf(n, kSide, kCoarse, c.boxes);
    const Timed l = timed(repeats, [&] { return renderLevels(scene, levels, RenderOptions{}); });
    const LevelMedium levelMedium(levels);
    LevelMedium finestSteps(levels); // the steps of the finest level everywhere, for the count
    finestSteps.setFinestStepsForTesting(true);
    LevelMedium noSkipping(levels); // stepping through the quiet cells too
    noSkipping.setQuietSkippingForTesting(false);
    // Level 0 alone: the same field on level 0's cells everywhere.
    schlieren::testing::UniformField coarse(n, kSide, kCoarse);
    const RenderOutputs c0 = renderScene(scene, coarse, RenderOptions{});

    // Samples: cells not under a finer level's.
    double samples = levels.samples();
    for (std::size_t k = 1; k < levels.levels.size(); ++k)
      for (const LevelBox& b : levels.levels[k])
        samples -= double(b.cells[0]) * b.cells[1] * b.cells[2] / 8.0;
    const Difference ut = compare(u.film, truth.irradiance, band);
    const Difference lt = compare(l.film, truth.irradiance, band);
    const Difference lu = compare(l.film, u.film, band);
    double bandLevels = 0, bandCoarse = 0;
    for (std::size_t i = 0; i < band.size(); ++i)
      if (band[i]) {
        bandLevels = std::max(bandLevels, std::fabs(l.film[i] - truth.irradiance[i]));
        bandCoarse = std::max(bandCoarse, std::fabs(c0.image.irradiance[i] - truth.irradiance[i]));
      }
    // Steps per ray along z through each medium, with the render's settings.
    const auto stepsPerRay = [&](const auto& medium) {
      RayBatch rays = schlierentest::raysAlongZ(64, [](int i, int j) {
        return Vec3{kSide * (i + 0.37) / 64, kSide * (j + 0.61) / 64, -0.01};
      });
      const BatchStats st = traceBatch(medium, plan.config.trace, rays);
      return double(st.steps) / double(rays.size());
    };
    double contrast = 0;
    for (double v : truth.irradiance)
      contrast = std::max(contrast, std::fabs(v - 1));
    std::printf("| %s | %d | uniform finest (largest \\|I - 1\\| %.3f) | %.0f | %zu | %.2g | 1.00 "
                "| - | %.1f | - | %.0f | %.2f | 1.00 |\n",
                c.field, c.levels, contrast, double(uniform.grid().sampleCount()),
                uniformMedium.storageBytes(), ut.rms, ut.bandOverRest, u.peakMb, u.time);
    std::printf(
        "| %s | %d | levels | %.0f | %zu | %.2g | %.2f | %.2g | %.1f | %.1f | %.0f | %.2f | "
        "%.2f |\n",
        c.field, c.levels, samples, levelMedium.storageBytes(), lt.rms, lt.rms / ut.rms, lu.rms,
        lt.bandOverRest, lu.bandOverRest, l.peakMb, l.time, l.time / u.time);
    std::printf(
        "  steps per ray along z: uniform finest %.1f, levels %.1f (on the finest level's knots "
        "everywhere %.1f); within 3 finest cells of a level boundary, the largest difference "
        "from the analytic film: levels %.2g, level 0 alone (uniform at its spacing) %.2g "
        "(x %.2f)\n",
        stepsPerRay(uniformMedium), stepsPerRay(levelMedium), stepsPerRay(finestSteps), bandLevels,
        bandCoarse, bandLevels / bandCoarse);
    // The film with and without quiet skipping, through the same medium.
    double skipTime = INFINITY, stepTime = INFINITY, skipDiff = 0;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      const ShadowgraphImage a = renderShadowgraph(levelMedium, plan.config);
      skipTime = std::min(skipTime, seconds(t0));
      t0 = std::chrono::steady_clock::now();
      const ShadowgraphImage b = renderShadowgraph(noSkipping, plan.config);
      stepTime = std::min(stepTime, seconds(t0));
      skipDiff = 0;
      for (std::size_t i = 0; i < a.irradiance.size(); ++i)
        skipDiff = std::max(skipDiff, std::fabs(a.irradiance[i] - b.irradiance[i]));
    }
    std::printf("  quiet skipping: %.1f %% of level-0 cells quiet; steps per ray along z %.1f "
                "(without skipping %.1f); film %.2f s (without %.2f s, x %.2f); largest film "
                "difference %.2g of the largest |I - 1|\n",
                100 * levelMedium.quietFraction(), stepsPerRay(levelMedium),
                stepsPerRay(noSkipping), skipTime, stepTime, skipTime / stepTime,
                skipDiff / contrast);
    std::printf("  medium bytes per sample: levels %.2f (x %.2f the uniform's %.2f per sample)\n",
                double(levelMedium.storageBytes()) / samples,
                double(levelMedium.storageBytes()) / samples /
                    (double(uniformMedium.storageBytes()) / double(uniform.grid().sampleCount())),
                double(uniformMedium.storageBytes()) / double(uniform.grid().sampleCount()));
    std::fflush(stdout);
  }
  return 0;
}
