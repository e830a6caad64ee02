// A 4 x zoom against the full film, in CPU seconds (best of `repeats`, the
// renders alternating): the demo volume's blast wave (shadowgraph 0.5 m) and
// the view-and-film guide's window (shadowgraph 1 m) through renderScene, and
// the demo volume resampled onto a warped curvilinear grid (each axis shifted
// by up to 2 mm, a sine of another), shadowgraph 0.5 m, its window launched
// over the whole projection (as before curvilinear media had bounds) and by
// the column bounds (the whole projection only once: it is slow). Along +Y,
// Standard accuracy, at 512 x 512 (the curvilinear films at `side`; 0: the
// uniform scenes only).
//   schlieren_zoom_curvilinear [demo_volume.vti] [repeats] [side, 256]
#include "VtiReader.h"

#include "UniformInput.h"
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/Ambient.h"
#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/render/Render.h"
#include "schlieren/support/Constants.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <memory>
#include <string>
#include <vector>

using namespace schlieren;

namespace {

// The warped grid as a front end hands it over (its points are already
// centred on the demo volume's centre, the origin).
class WarpedInput : public SceneInput {
public:
  WarpedInput(const std::array<int, 3>& dims, const std::vector<double>& points,
              const std::vector<double>& n, double cell)
      : dims_(dims), points_(points), n_(n), cell_(cell) {}
  SampleGrid describe(double) override {
    SampleGrid g;
    g.uniform = false;
    g.dims = dims_;
    g.points = points_;
    Box b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (std::size_t q = 0; q < points_.size(); q += 3) {
      const Vec3 p{points_[q], points_[q + 1], points_[q + 2]};
      b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y), std::min(b.lo.z, p.z)};
      b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y), std::max(b.hi.z, p.z)};
    }
    g.bounds = b;
    g.cellSize = cell_;
    g.kind = "warped grid";
    return g;
  }
  bool bySlabs() const override { return false; }
  void slab(int, double*, bool) override {}
  std::vector<double> all(std::string&) override { return n_; }
  double valuesPerSample() const override { return 1.0; }

private:
  std::array<int, 3> dims_;
  const std::vector<double>& points_;
  const std::vector<double>& n_;
  double cell_;
};

double cpuSeconds(const std::function<void()>& f) {
  const std::clock_t c0 = std::clock();
  f();
  return double(std::clock() - c0) / CLOCKS_PER_SEC;
}

} // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "Data/demo_volume.vti";
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const int side = argc > 3 ? std::atoi(argv[3]) : 256;
  const bench::VtiVolume vol = bench::readVti(path, "rho");
  const GladstoneDaleMixture air({}, 532e-9);
  std::vector<double> n(vol.values.size());
  air.refractiveIndex(vol.values.data(), {}, n.size(), n.data(), "rho");
  const double lo = -0.044;
  // The blast wave's 4 x window, on the full film's pixel edges (as ZoomLaunch).
  const std::array<double, 4> blast{lo + 204.0 / 512 * 0.088, lo + 105.0 / 512 * 0.088,
                                    lo + 332.0 / 512 * 0.088, lo + 233.0 / 512 * 0.088};
  Scene scene;
  scene.mode = ImagingMode::Shadowgraph;
  scene.viewAxis = 2; // +Y: u = z, v = x
  scene.imageResolution = {512, 512};

  // The uniform scenes through renderScene.
  struct Case {
    const char* name;
    double screen;
    std::array<double, 4> window;
  };
  const Case cases[] = {{"blast wave 4x, 0.5 m", 0.5, blast},
                        {"guide's window, 1 m", 1.0, {-0.009, -0.017, 0.013, 0.005}}};
  for (const Case& c : cases) {
    double full = INFINITY, zoom = INFINITY;
    std::size_t fullRays = 0, zoomRays = 0;
    std::array<double, 4> launched{};
    for (int r = 0; r < repeats; ++r) {
      Scene s = scene;
      s.screenDistance = c.screen;
      full = std::min(full, cpuSeconds([&] {
                        testing::UniformInput in(n, vol.grid, "demo volume");
                        fullRays = renderScene(s, in, RenderOptions{}).image.tracedRays;
                      }));
      s.imageWindow = c.window;
      zoom = std::min(zoom, cpuSeconds([&] {
                        testing::UniformInput in(n, vol.grid, "demo volume");
                        const RenderOutputs out = renderScene(s, in, RenderOptions{});
                        zoomRays = out.image.tracedRays;
                        launched = out.image.launched;
                      }));
    }
    const std::array<double, 4>& w = c.window;
    std::printf("uniform %-22s full %7.2f s CPU %8zu rays, zoom %7.2f s CPU %8zu rays: %.2f x; "
                "launched beyond the window (left/bottom/right/top) %.2f/%.2f/%.2f/%.2f mm\n",
                c.name, full, fullRays, zoom, zoomRays, zoom / full, 1e3 * (w[0] - launched[0]),
                1e3 * (w[1] - launched[1]), 1e3 * (launched[2] - w[2]), 1e3 * (launched[3] - w[3]));
    std::fflush(stdout);
  }

  if (side < 1) return 0;
  // The warped grid: the demo's spline sampled at its points.
  const SplineMedium<double> demo(vol.grid, n.data(), n.size(),
                                  boundaryMeanIndex(n.data(), vol.grid.dims));
  const std::array<int, 3> dims = vol.grid.dims;
  const double A = 2e-3, L = 0.088, h = vol.grid.spacing.x;
  std::vector<double> points, warpedN;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const Vec3 p0 = vol.grid.worldFromIndex({double(i), double(j), double(k)});
        const Vec3 p{p0.x + A * std::sin(kPi / L * (p0.z - lo)),
                     p0.y + A * std::sin(kPi / L * (p0.x - lo)),
                     p0.z + A * std::sin(kPi / L * (p0.y - lo))};
        points.insert(points.end(), {p.x, p.y, p.z});
        warpedN.push_back(demo.sample(p).n);
      }
  WarpedInput input(dims, points, warpedN, h);
  const SampleGrid grid = input.describe(1.0);
  const double ambient = boundaryMeanIndex(warpedN.data(), dims);
  double build = 0;
  std::unique_ptr<CurvilinearMedium> medium;
  build = cpuSeconds([&] {
    medium = std::make_unique<CurvilinearMedium>(dims, points.data(), points.size(), warpedN.data(),
                                                 warpedN.size(), ambient);
  });
  double columnsTime = cpuSeconds([&] { (void)medium->deflectionColumns(1); });
  Scene s = scene;
  s.imageResolution = {side, side};
  s.screenDistance = 0.5;
  const ShadowgraphConfig fullConfig = planScene(s, grid, input).config;
  s.imageWindow = blast;
  ShadowgraphConfig before = planScene(s, grid, input).config, after = before;
  before.maxDisplacement = INFINITY;
  double tFull = INFINITY, tBefore = INFINITY, tAfter = INFINITY;
  std::size_t rFull = 0, rBefore = 0, rAfter = 0;
  std::array<double, 4> launched{};
  for (int r = 0; r < repeats; ++r) {
    tFull = std::min(
        tFull, cpuSeconds([&] { rFull = renderShadowgraph(*medium, fullConfig).tracedRays; }));
    tBefore = std::min(
        tBefore, cpuSeconds([&] { rBefore = renderShadowgraph(*medium, before).tracedRays; }));
    tAfter = std::min(tAfter, cpuSeconds([&] {
                        const ShadowgraphImage img = renderShadowgraph(*medium, after);
                        rAfter = img.tracedRays;
                        launched = img.launched;
                      }));
  }
  std::printf("curvilinear %dx%dx%d at %d x %d (build %.2f s CPU, columns %.2f s CPU): full %7.2f "
              "s CPU %8zu "
              "rays; blast wave 4x over the whole projection %7.2f s CPU %8zu rays (%.2f x), by "
              "the column bounds %7.2f s CPU %8zu rays (%.2f x), launched %.2f mm beyond the "
              "window\n",
              dims[0], dims[1], dims[2], side, side, build, columnsTime, tFull, rFull, tBefore,
              rBefore, tBefore / tFull, tAfter, rAfter, tAfter / tFull,
              1e3 * std::max({blast[0] - launched[0], launched[2] - blast[2],
                              blast[1] - launched[1], launched[3] - blast[3]}));
  return 0;
}
