// Deflection maps of a Gaussian bump against the thin-object law, for
// comparing with other programs on a common input. The bump n = 1 + A exp(-|r|^2
// / 2 s^2), s = 1 mm, over +-4 s on an N^3 point grid; its exact deflection along
// y over the box is eps = grad Phi, Phi(x, z) = A s sqrt(2 pi) erf(2 sqrt 2)
// exp(-(x^2 + z^2) / 2 s^2) (docs/numerics.md 2.1, the box's faces cut the line).
//   schlieren_thin_deflection write DIR [N] [PHI0] [K]
//     PLOT3D files (unformatted, double, one block): DIR/gaussian.gu, the grid,
//     and DIR/gaussian.fu, the density (n - 1) / K (K in m^3/kg, default
//     0.000292 / 1.293, air at 0 C).
//   schlieren_thin_deflection ours [N] [PIXELS] [PHI0] [PRESET] [exact]
//     the core's shadowgraph of the same samples viewed along +y with preset
//     Draft (or Standard, Reference) on one thread, its source map PIXELS^2
//     over the box: CPU time of the build and the render, deflection error.
//     PRESET ",C": its first and largest step C cells instead of 2.
//     "exact": the analytic bump instead of the grid (the thick object's own
//     departure from the thin law).
//   schlieren_thin_deflection score PIXELS.gu FUNCTIONS.fu [PHI0]
//     a map read from a 2D PLOT3D grid (the sample points' x, z) and function
//     file whose functions 2 and 3 are the deflections along x and z.
//   schlieren_thin_deflection map [N] [PIXELS,...] [PHI0] [PRESET] [REPEATS]
//     the source map against bent rays: one ray per pixel centre traced
//     through the analytic bump (fixed RK4 steps of sigma / 50), for the map
//     from the film's vertex rays and for the traced map (one more ray per
//     pixel), on the float spline medium of N^3 points; max and RMS deflection
//     and OPD errors, and the CPU time of the render (best of REPEATS, one
//     thread) with each map and with the film alone.
// PHI0 (m, default 2e-6): the peak optical path difference of the whole line.
#include "Scenes.h"

#include "schlieren/imager/Imager.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/scene/Accuracy.h"
#include "schlieren/support/Constants.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace schlieren;

namespace {

const double kSigma = 1e-3;

struct Bump {
  double phi0 = 2e-6;
  // Phi over the box's +-4 sigma, per unit exp(-(x^2 + z^2) / 2 s^2).
  double linePhi() const { return phi0 * std::erf(2 * std::sqrt(2.0)); }
  double A() const { return phi0 / (std::sqrt(2 * kPi) * kSigma); }
  // Exact thin-object deflection at (x, z): d Phi / dx, d Phi / dz.
  void deflection(double x, double z, double& ex, double& ez) const {
    const double p = linePhi() * std::exp(-(x * x + z * z) / (2 * kSigma * kSigma));
    ex = -x / (kSigma * kSigma) * p;
    ez = -z / (kSigma * kSigma) * p;
  }
  double peak() const { return linePhi() / kSigma * std::exp(-0.5); } // max |eps|, at r = s
};

bench::GaussianScene scene(int points, const Bump& b) {
  bench::GaussianScene g;
  g.sigma = kSigma;
  g.Phi0 = b.phi0;
  g.cellsPerSigma = (points - 1) / 8.0;
  return g;
}

// Error of a map against the exact deflection: RMS and max of |eps - exact|.
struct Score {
  double sum2 = 0, max = 0, maxX = 0, maxZ = 0;
  std::size_t count = 0;
  void add(double ex, double ez, double x, double z, const Bump& b) {
    double tx, tz;
    b.deflection(x, z, tx, tz);
    const double e = std::hypot(ex - tx, ez - tz);
    sum2 += e * e;
    if (e > max) {
      max = e;
      maxX = x;
      maxZ = z;
    }
    ++count;
  }
  void print(const char* what, const Bump& b) const {
    const double rms = std::sqrt(sum2 / double(count));
    std::printf("%s: %zu samples, deflection error RMS %.3e rad, max %.3e rad; "
                "of the peak deflection %.3e rad: RMS %.3e, max %.3e (at x, z = %.4g, %.4g m)\n",
                what, count, rms, max, b.peak(), rms / b.peak(), max / b.peak(), maxX, maxZ);
  }
};

// The whole map, and its part within 3.5 sigma on both axes: the outer half
// sigma holds the box faces, where the samples end and each reconstruction
// has its own boundary closure.
struct Scores {
  Score all, inner;
  void add(double ex, double ez, double x, double z, const Bump& b) {
    all.add(ex, ez, x, z, b);
    if (std::fabs(x) <= 3.5 * kSigma && std::fabs(z) <= 3.5 * kSigma) inner.add(ex, ez, x, z, b);
  }
  void print(const Bump& b) const {
    all.print("whole map", b);
    inner.print("within 3.5 sigma", b);
  }
};

// Fortran unformatted sequential records: a 4-byte length either side.
void record(std::ofstream& f, const void* data, std::uint32_t bytes) {
  f.write(reinterpret_cast<const char*>(&bytes), 4);
  f.write(static_cast<const char*>(data), bytes);
  f.write(reinterpret_cast<const char*>(&bytes), 4);
}

std::vector<char> readRecord(std::ifstream& f) {
  std::uint32_t n = 0, m = 0;
  if (!f.read(reinterpret_cast<char*>(&n), 4)) throw std::runtime_error("short file");
  std::vector<char> data(n);
  f.read(data.data(), n);
  f.read(reinterpret_cast<char*>(&m), 4);
  if (!f || m != n) throw std::runtime_error("bad record");
  return data;
}

int writeFiles(const std::string& dir, int points, const Bump& b, double K) {
  const bench::GaussianScene g = scene(points, b);
  const UniformGrid grid = g.grid();
  const std::vector<double> n = g.samples();
  const std::size_t count = n.size();
  std::vector<double> xyz(3 * count), rho(count);
  for (int k = 0; k < grid.dims[2]; ++k)
    for (int j = 0; j < grid.dims[1]; ++j)
      for (int i = 0; i < grid.dims[0]; ++i) {
        const std::size_t q = grid.linearIndex(i, j, k);
        const Vec3 p = grid.worldFromIndex({double(i), double(j), double(k)});
        xyz[q] = p.x;
        xyz[count + q] = p.y;
        xyz[2 * count + q] = p.z;
        rho[q] = (n[q] - 1.0) / K;
      }
  const std::int32_t one = 1, dims[4] = {grid.dims[0], grid.dims[1], grid.dims[2], 1};
  std::ofstream gf(dir + "/gaussian.gu", std::ios::binary),
      ff(dir + "/gaussian.fu", std::ios::binary);
  record(gf, &one, 4);
  record(gf, dims, 12);
  record(gf, xyz.data(), std::uint32_t(xyz.size() * 8));
  record(ff, &one, 4);
  record(ff, dims, 16);
  record(ff, rho.data(), std::uint32_t(rho.size() * 8));
  std::printf("wrote %s/gaussian.gu, gaussian.fu: %d^3 points over +-%g m, K = %.6g m^3/kg\n",
              dir.c_str(), points, 4 * kSigma, K);
  return gf && ff ? 0 : 1;
}

int score(const std::string& gridFile, const std::string& funcFile, const Bump& b) {
  std::ifstream gf(gridFile, std::ios::binary), ff(funcFile, std::ios::binary);
  readRecord(gf);
  const std::vector<char> gd = readRecord(gf), xz = readRecord(gf);
  readRecord(ff);
  const std::vector<char> fd = readRecord(ff), q = readRecord(ff);
  const std::int32_t* d = reinterpret_cast<const std::int32_t*>(gd.data());
  const std::int32_t* e = reinterpret_cast<const std::int32_t*>(fd.data());
  const std::size_t m = std::size_t(d[0]) * std::size_t(d[1]);
  if (e[0] != d[0] || e[1] != d[1] || e[2] < 3 || xz.size() != 16 * m || q.size() < 24 * m)
    throw std::runtime_error("grid and function files disagree");
  const double* x = reinterpret_cast<const double*>(xz.data());
  const double* f = reinterpret_cast<const double*>(q.data());
  Scores s;
  for (std::size_t k = 0; k < m; ++k)
    s.add(f[m + k], f[2 * m + k], x[k], x[m + k], b);
  std::printf("%d x %d map from %s\n", d[0], d[1], funcFile.c_str());
  s.print(b);
  return 0;
}

template <class M>
void render(const M& medium, double cell, int pixels, Accuracy preset, double stepCells,
            double longestCells, const Bump& b, double buildSeconds) {
  ShadowgraphConfig c;
  c.axis = 1; // along +y: image u = z, v = x
  c.width = c.height = pixels;
  c.window = {-4 * kSigma, -4 * kSigma, 4 * kSigma, 4 * kSigma};
  c.screenDistance = 0.1;
  c.execution = {1, false, 64};
  c.sourceMap = true;
  applyAccuracy(preset, cell, c);
  if (stepCells > 0) c.trace.stepSize = stepCells * cell;
  if (longestCells >= 0) c.trace.longestStep = longestCells * cell;
  if (c.trace.longestStep > 0 && c.trace.longestStep < c.trace.stepSize)
    c.trace.longestStep = c.trace.stepSize;
  const std::clock_t t0 = std::clock();
  const ShadowgraphImage img = renderShadowgraph(medium, c);
  const double seconds = double(std::clock() - t0) / CLOCKS_PER_SEC;
  Scores s;
  std::size_t missing = 0;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      const std::size_t k = std::size_t(j) * std::size_t(img.width) + std::size_t(i);
      const double eu = img.deflection[2 * k], ev = img.deflection[2 * k + 1];
      if (!std::isfinite(eu) || !std::isfinite(ev)) {
        ++missing;
        continue;
      }
      const double u = img.origin[0] + i * img.spacing[0], v = img.origin[1] + j * img.spacing[1];
      s.add(ev, eu, v, u, b); // (x, z) = (v, u)
    }
  std::printf("CPU s: build %.3f, render %.3f, total %.3f; %zu vertex rays, %llu steps, "
              "%d refinement levels, %zu pixels without a map value\n",
              buildSeconds, seconds, buildSeconds + seconds, img.tracedRays,
              static_cast<unsigned long long>(img.vertexRays.steps), img.refinementLevels, missing);
  s.print(b);
}

// presetSpec: Draft, Standard or Reference, optionally ",C": the first step
// (and the largest where the medium has no step bounds) C cells instead of
// the preset's, then ",L": the largest step where the bricks allow, L cells
// (0: C caps every step).
int ours(int points, int pixels, const Bump& b, const std::string& presetSpec, bool exact) {
  const bench::GaussianScene g = scene(points, b);
  const UniformGrid grid = g.grid();
  const double cell = grid.spacing.x;
  const std::string presetName = presetSpec.substr(0, presetSpec.find(','));
  double stepCells = 0, longestCells = -1;
  if (presetName.size() < presetSpec.size())
    std::sscanf(presetSpec.c_str() + presetName.size() + 1, "%lf,%lf", &stepCells, &longestCells);
  const Accuracy preset = presetName == "Reference"  ? Accuracy::Reference
                          : presetName == "Standard" ? Accuracy::Standard
                                                     : Accuracy::Draft;
  std::printf("%d^3 points (cell %.4g m), %d^2 pixels, preset %s, %s\n", points, cell, pixels,
              presetSpec.c_str(), exact ? "exact analytic medium" : "float spline medium");
  if (exact) {
    render(g.exact(), cell, pixels, preset, stepCells, longestCells, b, 0.0);
    return 0;
  }
  const std::clock_t t0 = std::clock();
  const std::vector<double> n = g.samples();
  const SplineMedium<float> medium(grid, n.data(), n.size(), 1.0, GradientMethod::SplineDerivative,
                                   {1, false, 64});
  render(medium, cell, pixels, preset, stepCells, longestCells, b,
         double(std::clock() - t0) / CLOCKS_PER_SEC);
  return 0;
}

ShadowgraphConfig mapConfig(int pixels, double cell, Accuracy preset) {
  ShadowgraphConfig c;
  c.axis = 1; // along +y: image u = z, v = x
  c.width = c.height = pixels;
  c.window = {-4 * kSigma, -4 * kSigma, 4 * kSigma, 4 * kSigma};
  c.screenDistance = 0.1;
  c.execution = {1, false, 64};
  applyAccuracy(preset, cell, c);
  return c;
}

template <class M>
double bestSeconds(const M& medium, const ShadowgraphConfig& c, int repeats,
                   ShadowgraphImage* out = nullptr) {
  double best = INFINITY;
  for (int r = 0; r < repeats; ++r) {
    const std::clock_t t0 = std::clock();
    ShadowgraphImage img = renderShadowgraph(medium, c);
    best = std::min(best, double(std::clock() - t0) / CLOCKS_PER_SEC);
    if (out) *out = std::move(img);
  }
  return best;
}

// Max and RMS of a map's deflection error (|eps - eps_ref|, of the peak
// deflection) and OPD error (of Phi0) against the reference's, over the map.
void scoreAgainst(const char* what, const ShadowgraphImage& img, const ShadowgraphImage& ref,
                  const Bump& b, double seconds, double filmSeconds) {
  struct Sums {
    double d2 = 0, dMax = 0, o2 = 0, oMax = 0;
    std::size_t n = 0;
    void add(double e, double o) {
      d2 += e * e, dMax = std::max(dMax, e), o2 += o * o, oMax = std::max(oMax, o), ++n;
    }
  } all, inner;
  for (int j = 0; j < ref.height; ++j)
    for (int i = 0; i < ref.width; ++i) {
      const std::size_t k = std::size_t(j) * std::size_t(ref.width) + std::size_t(i);
      const double e = std::hypot(img.deflection[2 * k] - ref.deflection[2 * k],
                                  img.deflection[2 * k + 1] - ref.deflection[2 * k + 1]);
      const double o = std::fabs(img.opticalPathDifference[k] - ref.opticalPathDifference[k]);
      if (!std::isfinite(e) || !std::isfinite(o)) continue;
      all.add(e, o);
      const double u = ref.origin[0] + i * ref.spacing[0], v = ref.origin[1] + j * ref.spacing[1];
      if (std::fabs(u) <= 3.5 * kSigma && std::fabs(v) <= 3.5 * kSigma) inner.add(e, o);
    }
  const double peak = b.peak(), phi = b.linePhi();
  std::printf("  %-11s CPU %.3f s, %.2f x the film's\n", what, seconds, seconds / filmSeconds);
  for (const Sums* s : {&all, &inner})
    std::printf("    %-16s deflection max %.3e RMS %.3e, OPD max %.3e RMS %.3e (%zu pixels)\n",
                s == &all ? "whole map" : "within 3.5 sigma", s->dMax / peak,
                std::sqrt(s->d2 / double(s->n)) / peak, s->oMax / phi,
                std::sqrt(s->o2 / double(s->n)) / phi, s->n);
}

int mapErrors(int points, const std::string& pixelList, const Bump& b, const std::string& preset,
              int repeats) {
  const bench::GaussianScene g = scene(points, b);
  const UniformGrid grid = g.grid();
  const double cell = grid.spacing.x;
  const Accuracy a = preset == "Reference"  ? Accuracy::Reference
                     : preset == "Standard" ? Accuracy::Standard
                                            : Accuracy::Draft;
  const std::vector<double> n = g.samples();
  const SplineMedium<float> medium(grid, n.data(), n.size(), 1.0, GradientMethod::SplineDerivative,
                                   {1, false, 64});
  const bench::GaussianBump exact = g.exact();
  std::printf("%d^3 points (cell %.4g m), preset %s, Phi0 %g m; errors of the peak deflection "
              "%.4g rad and of Phi0\n",
              points, cell, preset.c_str(), b.phi0, b.peak());
  for (std::size_t at = 0; at < pixelList.size();) {
    const std::size_t comma = std::min(pixelList.find(',', at), pixelList.size());
    const int pixels = std::stoi(pixelList.substr(at, comma - at));
    at = comma + 1;
    ShadowgraphConfig r = mapConfig(pixels, cell, Accuracy::Custom);
    r.trace.stepSize = kSigma / 50; // fixed steps: sigma / 200 changes no digit shown
    r.sourceMap = r.sourceMapTraced = true;
    r.execution = {0, false, 64};
    const ShadowgraphImage ref = renderShadowgraph(exact, r);
    ShadowgraphConfig c = mapConfig(pixels, cell, a);
    c.sourceMap = false;
    const double film = bestSeconds(medium, c, repeats);
    c.sourceMap = true;
    ShadowgraphImage vertices, traced;
    const double fromVertices = bestSeconds(medium, c, repeats, &vertices);
    c.sourceMapTraced = true;
    const double fromTrace = bestSeconds(medium, c, repeats, &traced);
    std::printf("%d^2 pixels: film alone %.3f s CPU\n", pixels, film);
    scoreAgainst("vertex rays", vertices, ref, b, fromVertices, film);
    scoreAgainst("traced", traced, ref, b, fromTrace, film);
    std::fflush(stdout);
  }
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  auto arg = [&](int k, const char* fallback) {
    return std::string(argc > k ? argv[k] : fallback);
  };
  try {
    Bump b;
    if (mode == "write") {
      b.phi0 = std::stod(arg(4, "2e-6"));
      const double K = std::stod(arg(5, "0"));
      return writeFiles(arg(2, "."), std::stoi(arg(3, "121")), b, K > 0 ? K : 0.000292 / 1.293);
    }
    if (mode == "ours") {
      b.phi0 = std::stod(arg(4, "2e-6"));
      return ours(std::stoi(arg(2, "121")), std::stoi(arg(3, "1000")), b, arg(5, "Draft"),
                  arg(6, "") == "exact");
    }
    if (mode == "map") {
      b.phi0 = std::stod(arg(4, "2e-6"));
      return mapErrors(std::stoi(arg(2, "61")), arg(3, "100,200,1000"), b, arg(5, "Draft"),
                       std::stoi(arg(6, "3")));
    }
    if (mode == "score" && argc > 3) {
      b.phi0 = std::stod(arg(4, "2e-6"));
      return score(argv[2], argv[3], b);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr,
               "usage: %s write DIR [N] [PHI0] [K] | ours [N] [PIXELS] [PHI0] [PRESET] "
               "[exact] | map [N] [PIXELS,...] [PHI0] [PRESET] [REPEATS] | score PIXELS.gu "
               "FUNCTIONS.fu [PHI0]\n",
               argv[0]);
  return 2;
}
