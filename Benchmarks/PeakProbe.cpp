// The speed of light on this machine, one core: float FMA throughput of a
// vectorised loop, streaming-read memory bandwidth, and the trace kernel's
// throughput as a fraction of both. Prints key,value lines (CSV) on stdout.
//   schlieren_peak_probe [--mb SIZE]   (streamed array, default 1024 MB: well
//                                       past the last-level cache)
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/rays/TraceBatch.h"

#include "RayGrid.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

using namespace schlieren;

namespace {

// Seconds of this thread's CPU time: steadier than wall time when other work
// shares the core.
double now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Independent multiply-add chains, enough to cover the FMA latency on both
// ports; a < 1 keeps the values bounded. Returns flop/s.
double fmaPeak(int& lanesOut) {
  constexpr int kChains = 12;
  const long iterations = 10'000'000;
  // The widest float vector this build targets, a broadcast and a fused multiply-add.
#if defined(__AVX512F__)
  using V = __m512;
  constexpr int kLanes = 16;
  auto broadcast = [](float x) { return _mm512_set1_ps(x); };
  auto fma = [](V x, V y, V z) { return _mm512_fmadd_ps(x, y, z); };
#elif defined(__FMA__)
  using V = __m256;
  constexpr int kLanes = 8;
  auto broadcast = [](float x) { return _mm256_set1_ps(x); };
  auto fma = [](V x, V y, V z) { return _mm256_fmadd_ps(x, y, z); };
#else
  using V = float;
  constexpr int kLanes = 1;
  auto broadcast = [](float x) { return x; };
  auto fma = [](V x, V y, V z) { return std::fma(x, y, z); };
#endif
  const V a = broadcast(0.999999f), b = broadcast(1e-7f);
  V acc[kChains];
  for (int i = 0; i < kChains; ++i)
    acc[i] = broadcast(0.01f * float(i));
  const double t0 = now();
  for (long it = 0; it < iterations; ++it)
    for (int i = 0; i < kChains; ++i)
      acc[i] = fma(acc[i], a, b);
  const double t = now() - t0;
  float total = 0;
  for (int i = 0; i < kChains; ++i) {
    float f[kLanes];
    std::memcpy(f, &acc[i], sizeof(f));
    for (float x : f)
      total += x;
  }
  if (!std::isfinite(total)) std::fprintf(stderr, "unexpected %g\n", double(total));
  lanesOut = kLanes;
  return 2.0 * kLanes * kChains * double(iterations) / t;
}

// Sum of a large float array with 64-byte vector loads, best of three passes.
double streamRead(std::size_t megabytes) {
  typedef float V __attribute__((vector_size(64)));
  const std::size_t n = megabytes * 1024 * 1024 / sizeof(V);
  std::unique_ptr<V[]> data(new V[n]);
  for (std::size_t i = 0; i < n; ++i)
    data[i] = V{} + float(i & 7);
  double best = 0;
  for (int pass = 0; pass < 3; ++pass) {
    V s0{}, s1{}, s2{}, s3{};
    const double t0 = now();
    for (std::size_t i = 0; i + 3 < n; i += 4) {
      s0 += data[i];
      s1 += data[i + 1];
      s2 += data[i + 2];
      s3 += data[i + 3];
    }
    const double t = now() - t0;
    const V s = s0 + s1 + s2 + s3;
    if (!(s[0] > 0)) std::fprintf(stderr, "unexpected %g\n", double(s[0]));
    best = std::max(best, double(n * sizeof(V)) / t);
  }
  return best;
}

// The scene of TraceThroughput.cpp: n = 1 + 1e-3 f on a 128^3 unit cube,
// 64 x 64 rays along +z, step 0.5 cells, float spline, spline derivative.
struct TraceProbe {
  static constexpr int N = 128;
  SplineMedium<float> medium{grid(), samples().data(), grid().sampleCount(), 1.0};
  RayBatch start = rays();

  static UniformGrid grid() {
    UniformGrid g;
    g.dims = {N, N, N};
    g.spacing = {1.0 / (N - 1), 1.0 / (N - 1), 1.0 / (N - 1)};
    return g;
  }
  static std::vector<double> samples() {
    const UniformGrid g = grid();
    std::vector<double> n(g.sampleCount());
    for (int k = 0; k < N; ++k)
      for (int j = 0; j < N; ++j)
        for (int i = 0; i < N; ++i) {
          const Vec3 p = g.worldFromIndex({double(i), double(j), double(k)});
          n[g.linearIndex(i, j, k)] =
              1.0 + 1e-3 * (std::sin(7 * p.x + 2 * p.z) * std::cos(5 * p.y - 3 * p.z) +
                            0.5 * std::sin(13 * p.x * p.y + 11 * p.z));
        }
    return n;
  }
  static RayBatch rays() {
    constexpr int side = 64;
    return schlierentest::raysAlongZ(side, [](int i, int j) {
      return Vec3{0.02 + 0.96 * i / (side - 1), 0.02 + 0.96 * j / (side - 1), -0.1};
    });
  }
  // One pass over the rays, one thread: steps per second.
  double once() const {
    TraceSettings ts;
    ts.stepSize = 0.5 / (N - 1);
    RayBatch r = start;
    const double t0 = now();
    const std::uint64_t steps = traceBatch(medium, ts, r, {1, false, 64}).steps;
    return double(steps) / (now() - t0);
  }
};

} // namespace

int main(int argc, char** argv) {
  std::size_t mb = 1024;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--mb" && i + 1 < argc) {
      mb = std::size_t(std::stoul(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: %s [--mb SIZE]\n", argv[0]);
      return 2;
    }
  }
  // Work per RK4 step, counted from the kernel's source (SplineMediumBatch.h,
  // LaneBatch.h): ~490 flop per spline lookup with derivatives (a group of
  // four rays: weights on 16 lanes, 16 rows x 2 FMA and 4 slabs x 3 FMA on
  // 16 lanes, the x weights and the reduction), 4 lookups, ~140 for the RK4
  // combination and the unit-direction rate in double; 64 float taps (256
  // bytes) read per lookup.
  const double flopPerStep = 2100, bytesPerStep = 4 * 64 * 4;
  // The machine's speed drifts (shared, virtualised): peak and kernel are
  // measured in alternation, and the fraction is the median of each round's.
  const TraceProbe probe;
  int lanes = 1;
  std::vector<double> peaks, steps, fractions;
  for (int round = 0; round < 9; ++round) {
    peaks.push_back(fmaPeak(lanes));
    steps.push_back(probe.once());
    fractions.push_back(steps.back() * flopPerStep / peaks.back());
  }
  const double bandwidth = streamRead(mb);
  auto best = [](std::vector<double> v) { return *std::max_element(v.begin(), v.end()); };
  auto worst = [](std::vector<double> v) { return *std::min_element(v.begin(), v.end()); };
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double s = median(steps);
  std::printf("key,value\n");
  std::printf("fma_lanes,%d\n", lanes);
  std::printf("peak_gflops_float,%.2f\n", best(peaks) / 1e9);
  std::printf("peak_gflops_float_median,%.2f\n", median(peaks) / 1e9);
  std::printf("peak_gflops_float_min,%.2f\n", worst(peaks) / 1e9);
  std::printf("stream_read_gbs,%.2f\n", bandwidth / 1e9);
  std::printf("stream_read_mb,%zu\n", mb);
  std::printf("trace_msteps_per_s,%.3f\n", s / 1e6);
  std::printf("trace_msteps_per_s_best,%.3f\n", best(steps) / 1e6);
  std::printf("trace_msteps_per_s_min,%.3f\n", worst(steps) / 1e6);
  std::printf("flop_per_step,%.0f\n", flopPerStep);
  std::printf("tap_bytes_per_step,%.0f\n", bytesPerStep);
  std::printf("trace_gflops,%.3f\n", s * flopPerStep / 1e9);
  std::printf("fraction_of_fma_peak,%.4f\n", median(fractions));
  std::printf("tap_gbs,%.3f\n", s * bytesPerStep / 1e9);
  std::printf("tap_traffic_over_stream_bandwidth,%.4f\n", s * bytesPerStep / bandwidth);
  return 0;
}
