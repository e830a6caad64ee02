#include "NaiveKernel.h"

#include "schlieren/medium/BSpline.h"

#include <algorithm>
#include <cmath>

using namespace schlieren;

namespace bench {

NaiveMedium makeNaiveMedium(const UniformGrid& g, const std::vector<double>& n) {
  NaiveMedium m;
  m.grid = g;
  const std::size_t count = g.sampleCount();
  m.coeff.assign(count * 4, 0.0f);
  std::vector<double> c(count);
  for (std::size_t q = 0; q < count; ++q)
    c[q] = n[q] - 1.0;
  std::vector<double> d(count);
  const Mirror mirror = mirrorFor(g.centering);
  for (int ch = 0; ch < 4; ++ch) {
    if (ch == 0) {
      d = c;
    } else {
      const int a = ch - 1;
      for (int k = 0; k < g.dims[2]; ++k)
        for (int j = 0; j < g.dims[1]; ++j)
          for (int i = 0; i < g.dims[0]; ++i) {
            int lo[3] = {i, j, k}, hi[3] = {i, j, k};
            lo[a] = int(mirrorIndex(lo[a] - 1, g.dims[a], mirror));
            hi[a] = int(mirrorIndex(hi[a] + 1, g.dims[a], mirror));
            d[g.linearIndex(i, j, k)] =
                (c[g.linearIndex(hi[0], hi[1], hi[2])] - c[g.linearIndex(lo[0], lo[1], lo[2])]) /
                (2.0 * g.spacing[a]);
          }
    }
    prefilterVolume(d.data(), g.dims, mirror, {}, ch - 1);
    for (std::size_t q = 0; q < count; ++q)
      m.coeff[q * 4 + std::size_t(ch)] = float(d[q]);
  }
  return m;
}

namespace {

void sample(const NaiveMedium& m, const Vec3& p, float out[4]) {
  const Vec3 u = m.grid.indexFromWorld(p);
  const float ux = float(u.x), uy = float(u.y), uz = float(u.z);
  const int ix = int(std::floor(ux)), iy = int(std::floor(uy)), iz = int(std::floor(uz));
  float wx[4], wy[4], wz[4];
  bsplineWeights(ux - float(ix), wx);
  bsplineWeights(uy - float(iy), wy);
  bsplineWeights(uz - float(iz), wz);
  out[0] = out[1] = out[2] = out[3] = 0.0f;
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a) {
        const int i = std::clamp(ix - 1 + a, 0, m.grid.dims[0] - 1);
        const int j = std::clamp(iy - 1 + b, 0, m.grid.dims[1] - 1);
        const int k = std::clamp(iz - 1 + c, 0, m.grid.dims[2] - 1);
        const float w = wx[a] * wy[b] * wz[c];
        const float* q = &m.coeff[m.grid.linearIndex(i, j, k) * 4];
        for (int ch = 0; ch < 4; ++ch)
          out[ch] += w * q[ch];
      }
  out[0] += float(m.ambient);
}

void rate(const NaiveMedium& m, const Vec3& r, const Vec3& w, Vec3& dr, Vec3& dw) {
  float s[4];
  sample(m, r, s);
  const Vec3 g{s[1], s[2], s[3]};
  dr = w;
  dw = (g - dot(g, w) * w) * (1.0 / s[0]);
}

} // namespace

std::uint32_t naiveTrace(const NaiveMedium& m, Vec3 r, Vec3 w, double h) {
  const Box box = m.grid.bounds();
  std::uint32_t steps = 0;
  while (box.contains(r + h * w) && steps < (1u << 24)) {
    Vec3 r1, w1, r2, w2, r3, w3, r4, w4;
    rate(m, r, w, r1, w1);
    rate(m, r + 0.5 * h * r1, w + 0.5 * h * w1, r2, w2);
    rate(m, r + 0.5 * h * r2, w + 0.5 * h * w2, r3, w3);
    rate(m, r + h * r3, w + h * w3, r4, w4);
    r += (h / 6.0) * (r1 + 2.0 * (r2 + r3) + r4);
    w = normalize(w + (h / 6.0) * (w1 + 2.0 * (w2 + w3) + w4));
    ++steps;
  }
  return steps;
}

} // namespace bench
