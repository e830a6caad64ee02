// Quiet-brick skipping against plain stepping, on a scene whose flow fills a
// tenth of the volume: a C3 blob (zero outside radius R, (4/3) pi R^3 = 0.1)
// with a wave on it, 256^3 points over the unit cube, 256^2 shadowgraph at
// L = 0.3, step 0.5 cells, one thread. Prints wall times, steps and the image
// difference between the two.
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/support/Constants.h"

#include <chrono>
#include <cmath>
#include <cstdio>

using namespace schlieren;

int main() {
  const int N = 256;
  UniformGrid g;
  g.dims = {N, N, N};
  g.spacing = {1.0 / (N - 1), 1.0 / (N - 1), 1.0 / (N - 1)};
  const double R = std::cbrt(0.1 * 3 / (4 * kPi));
  std::vector<double> n(g.sampleCount());
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i) {
        const Vec3 p = g.worldFromIndex({double(i), double(j), double(k)}) - Vec3{0.5, 0.5, 0.5};
        const double q = dot(p, p) / (R * R);
        n[g.linearIndex(i, j, k)] =
            q < 1 ? 1.0 + 1e-3 * std::pow(1 - q, 4) * (1 + 0.3 * std::sin(30 * p.x)) : 1.0;
      }
  SplineMedium<float> m(g, n.data(), n.size(), 1.0);
  std::printf("quiet bricks: %.1f %% of 8^3-cell bricks\n", 100 * m.quietFraction());
  ShadowgraphConfig c;
  c.width = c.height = 256;
  c.screenDistance = 0.3;
  c.sourceMap = false;
  c.trace.stepSize = 0.5 / (N - 1);
  c.execution = {1, false, 64};
  std::vector<double> img[2];
  double t[2];
  unsigned long long steps[2];
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) m.buildQuietMap(8, 0.0); // no skipping
    const auto t0 = std::chrono::steady_clock::now();
    const ShadowgraphImage r = renderShadowgraph(m, c);
    t[pass] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    img[pass] = r.irradiance;
    steps[pass] = r.vertexRays.steps;
  }
  double sq = 0, mx = 0;
  for (std::size_t k = 0; k < img[0].size(); ++k) {
    const double d = img[0][k] - img[1][k];
    sq += d * d;
    mx = std::max(mx, std::fabs(d));
  }
  std::printf("with skipping %.2f s (%llu steps), without %.2f s (%llu steps): %.2f x faster; "
              "image difference RMS %.2e, max %.2e\n",
              t[0], steps[0], t[1], steps[1], t[1] / t[0], std::sqrt(sq / double(img[0].size())),
              mx);
}
