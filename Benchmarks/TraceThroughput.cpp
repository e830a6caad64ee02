// Throughput of the trace loop in the gridded spline medium, in RK4 steps per
// second (reported as items_per_second), against a naive scalar kernel.
// Scene: n = 1 + 1e-3 f on an N^3 unit cube, f a sum of smooth waves; 64 x 64
// rays along +z through it, step 0.5 cells, float coefficient storage.
#include "NaiveKernel.h"
#include "RayGrid.h"

#include "schlieren/medium/SplineMedium.h"
#include "schlieren/rays/TraceBatch.h"
#include "schlieren/scene/Accuracy.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>

using namespace schlieren;

namespace {

UniformGrid sceneGrid(int N) {
  UniformGrid g;
  g.dims = {N, N, N};
  g.spacing = {1.0 / (N - 1), 1.0 / (N - 1), 1.0 / (N - 1)};
  return g;
}

std::vector<double> sceneIndex(const UniformGrid& g) {
  std::vector<double> n(g.sampleCount());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const Vec3 p = g.worldFromIndex({double(i), double(j), double(k)});
        const double f = std::sin(7 * p.x + 2 * p.z) * std::cos(5 * p.y - 3 * p.z) +
                         0.5 * std::sin(13 * p.x * p.y + 11 * p.z);
        n[g.linearIndex(i, j, k)] = 1.0 + 1e-3 * f;
      }
  return n;
}

const SplineMedium<float>& medium(int N, GradientMethod method) {
  static std::map<std::pair<int, int>, std::unique_ptr<SplineMedium<float>>> cache;
  auto& slot = cache[{N, int(method)}];
  if (!slot) {
    const UniformGrid g = sceneGrid(N);
    const std::vector<double> n = sceneIndex(g);
    slot = std::make_unique<SplineMedium<float>>(g, n.data(), n.size(), 1.0, method);
  }
  return *slot;
}

RayBatch sceneRays() {
  constexpr int side = 64;
  return schlierentest::raysAlongZ(side, [](int i, int j) {
    return Vec3{0.02 + 0.96 * i / (side - 1), 0.02 + 0.96 * j / (side - 1), -0.1};
  });
}

// Arguments: grid size N, gradient method (0 spline derivative, 1 grid gradient), threads.
void BM_TraceSplineMedium(benchmark::State& state) {
  const int N = int(state.range(0));
  const auto method =
      state.range(1) ? GradientMethod::GridGradient : GradientMethod::SplineDerivative;
  const int threads = int(state.range(2));
  const SplineMedium<float>& m = medium(N, method);
  TraceSettings ts;
  ts.stepSize = 0.5 / (N - 1);
  const RayBatch start = sceneRays();
  std::uint64_t steps = 0;
  for (auto _ : state) {
    RayBatch rays = start;
    steps += traceBatch(m, ts, rays, {threads, false, 16}).steps;
    benchmark::DoNotOptimize(rays.x.data());
  }
  state.SetItemsProcessed(std::int64_t(steps));
  state.counters["storage_MB"] = double(m.storageBytes()) / 1e6;
  state.SetLabel(
      std::string(method == GradientMethod::GridGradient ? "grid-gradient" : "spline-derivative") +
      ", " + std::to_string(threads) + " thread(s)");
}

// The presets' adaptive trace (Accuracy.h) on the same scene: steps per ray
// and per second. Arguments: grid size N, preset (0 Draft, 1 Standard, 2
// Reference), longest step (1: the preset's, 0: the first step caps all).
void BM_TracePreset(benchmark::State& state) {
  const int N = int(state.range(0));
  const AccuracyPreset& p = kAccuracyPresets[state.range(1)];
  const SplineMedium<float>& m = medium(N, GradientMethod::SplineDerivative);
  TraceSettings ts;
  ts.tolerance = p.tolerance;
  ts.stepSize = p.stepCells / (N - 1);
  ts.longestStep = state.range(2) ? p.longestCells / (N - 1) : 0.0;
  const RayBatch start = sceneRays();
  std::uint64_t steps = 0, traces = 0;
  for (auto _ : state) {
    RayBatch rays = start;
    steps += traceBatch(m, ts, rays, {1, false, 16}).steps;
    ++traces;
    benchmark::DoNotOptimize(rays.x.data());
  }
  state.SetItemsProcessed(std::int64_t(steps));
  state.counters["steps_per_ray"] = double(steps) / double(traces * start.size());
  state.counters["rays_per_s"] =
      benchmark::Counter(double(traces * start.size()), benchmark::Counter::kIsRate);
  const char* names[] = {"Draft", "Standard", "Reference"};
  state.SetLabel(std::string(names[state.range(1)]) +
                 (state.range(2) ? ", longest step the preset's" : ", first step caps all"));
}

void BM_TraceNaiveScalar(benchmark::State& state) {
  const int N = int(state.range(0));
  const UniformGrid g = sceneGrid(N);
  static std::map<int, std::unique_ptr<bench::NaiveMedium>> cache;
  auto& slot = cache[N];
  if (!slot) slot = std::make_unique<bench::NaiveMedium>(bench::makeNaiveMedium(g, sceneIndex(g)));
  const RayBatch rays = sceneRays();
  const double h = 0.5 / (N - 1);
  std::uint64_t steps = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < rays.size(); i += 4) { // a quarter of the rays: it is slow
      const Ray r = rays.get(i);
      steps += bench::naiveTrace(*slot, r.r + 0.1 * r.w, r.w, h);
    }
  }
  state.SetItemsProcessed(std::int64_t(steps));
  state.SetLabel("naive scalar float, 4 channels, 1 thread");
}

} // namespace

BENCHMARK(BM_TraceSplineMedium)
    ->ArgsProduct({{128, 256}, {0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);
BENCHMARK(BM_TracePreset)
    ->ArgsProduct({{128}, {0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);
BENCHMARK(BM_TraceNaiveScalar)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->MinTime(1.0);

BENCHMARK_MAIN();
