// The spline medium's batched lookup (four rays per vector, SplineMediumBatch.h)
// against its one-ray reference path: samples and a whole shadowgraph agree to
// float round-off, a point's sample does not depend on its batch mates, and the
// image is bitwise the same for any thread count.
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Shadowgraph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <random>

using namespace schlieren;

namespace {

// n = 1 + A exp(-|r|^2 / (2 s^2)) on a 33 x 33 x 41 grid over +-4 s (+-5 s in z).
SplineMedium<float> gaussianGrid() {
  const double A = 1e-3, s = 1e-3;
  UniformGrid g;
  g.dims = {33, 33, 41};
  g.spacing = {8e-3 / 32, 8e-3 / 32, 10e-3 / 40};
  g.origin = {-4e-3, -4e-3, -5e-3};
  std::vector<double> n(g.sampleCount());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const Vec3 p = g.worldFromIndex({double(i), double(j), double(k)});
        n[g.linearIndex(i, j, k)] = 1.0 + A * std::exp(-dot(p, p) / (2 * s * s));
      }
  return SplineMedium<float>(g, n.data(), n.size(), 1.0);
}

// Points over the box and a little past it (outside: ambient, zero gradient).
std::vector<Vec3> randomPoints(const Box& box, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Vec3> p(static_cast<std::size_t>(count));
  for (Vec3& q : p) {
    double c[3];
    for (int a = 0; a < 3; ++a) {
      const double w = box.hi[a] - box.lo[a];
      c[a] =
          std::uniform_real_distribution<double>(box.lo[a] - 0.05 * w, box.hi[a] + 0.05 * w)(rng);
    }
    q = {c[0], c[1], c[2]};
  }
  return p;
}

// sampleMany of points [i, i + count) of p.
void sampleBatch(const SplineMedium<float>& m, const std::vector<Vec3>& p, std::size_t i, int count,
                 MediumSample* out) {
  PointBatch b;
  for (int k = 0; k < count; ++k) {
    const Vec3& q = p[i + std::size_t(k)];
    b.x[k] = q.x, b.y[k] = q.y, b.z[k] = q.z;
  }
  SampleBatch s;
  m.sampleMany(b, count, s);
  for (int k = 0; k < count; ++k)
    out[k] = {s.n[k], {s.gx[k], s.gy[k], s.gz[k]}};
}

bool sameBits(const MediumSample& a, const MediumSample& b) {
  return std::memcmp(&a.n, &b.n, sizeof(double)) == 0 &&
         std::memcmp(&a.grad, &b.grad, sizeof(Vec3)) == 0;
}

ShadowgraphConfig shadowgraph(int side) {
  ShadowgraphConfig c;
  c.width = c.height = side;
  c.screenDistance = 0.1;
  c.trace.stepSize = 0.5 * 8e-3 / 32;
  c.sourceMap = true;
  return c;
}

} // namespace

TEST(BatchedSampling, AgreesWithOneRayPathToRoundOff) {
  SplineMedium<float> m = gaussianGrid();
  ASSERT_TRUE(m.batchedSampling());
  const std::vector<Vec3> p = randomPoints(m.bounds(), 4003, 7);
  std::vector<MediumSample> batched(p.size()), single(p.size());
  for (std::size_t i = 0; i < p.size(); i += 8) {
    const int count = int(std::min<std::size_t>(8, p.size() - i));
    sampleBatch(m, p, i, count, &batched[i]);
  }
  m.setBatchedSampling(false);
  for (std::size_t i = 0; i < p.size(); i += 8) {
    const int count = int(std::min<std::size_t>(8, p.size() - i));
    sampleBatch(m, p, i, count, &single[i]);
  }
  // Float round-off relative to the perturbation's and its gradient's scale.
  double dn = 0, dg = 0, nScale = 0, gScale = 0;
  int outside = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_TRUE(sameBits(single[i], m.sample(p[i])));
    dn = std::max(dn, std::fabs(batched[i].n - single[i].n));
    dg = std::max(dg, length(batched[i].grad - single[i].grad));
    nScale = std::max(nScale, std::fabs(single[i].n - 1.0));
    gScale = std::max(gScale, length(single[i].grad));
    outside += !m.bounds().contains(p[i]);
    if (!m.bounds().contains(p[i])) {
      EXPECT_TRUE(sameBits(batched[i], single[i]));
    }
  }
  std::cout << "[batched] " << p.size() << " points (" << outside << " outside): largest |dn| "
            << dn << " of " << nScale << ", |d grad n| " << dg << " of " << gScale << " 1/m\n";
  EXPECT_GT(outside, 0);
  EXPECT_GT(nScale, 5e-4);
  EXPECT_LT(dn, 1e-6 * nScale);
  EXPECT_LT(dg, 1e-6 * gScale);
}

TEST(BatchedSampling, PointDoesNotDependOnItsBatchMates) {
  const SplineMedium<float> m = gaussianGrid();
  const std::vector<Vec3> p = randomPoints(m.bounds(), 64, 11);
  std::vector<MediumSample> alone(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    sampleBatch(m, p, i, 1, &alone[i]);
  // Every batch size, every offset: the point lands in every lane of a group.
  for (int count = 2; count <= kBatch; ++count)
    for (std::size_t i = 0; i + std::size_t(count) <= p.size(); ++i) {
      MediumSample s[kBatch];
      sampleBatch(m, p, i, count, s);
      for (int k = 0; k < count; ++k)
        ASSERT_TRUE(sameBits(s[k], alone[i + std::size_t(k)])) << count << " " << i << " " << k;
    }
}

TEST(BatchedSampling, ShadowgraphMatchesOneRayPathAndAnyThreadCount) {
  SplineMedium<float> m = gaussianGrid();
  ShadowgraphConfig c = shadowgraph(48);
  c.execution = {1, false, 64};
  const ShadowgraphImage one = renderShadowgraph(m, c);
  c.execution = {2, false, 16};
  const ShadowgraphImage two = renderShadowgraph(m, c);
  m.setBatchedSampling(false);
  const ShadowgraphImage ref = renderShadowgraph(m, c);
  ASSERT_EQ(one.irradiance.size(), ref.irradiance.size());
  double dI = 0, dOpd = 0, contrast = 0;
  for (std::size_t k = 0; k < one.irradiance.size(); ++k) {
    ASSERT_EQ(one.irradiance[k], two.irradiance[k]);
    ASSERT_EQ(one.opticalPathDifference[k], two.opticalPathDifference[k]);
    dI = std::max(dI, std::fabs(one.irradiance[k] - ref.irradiance[k]));
    dOpd = std::max(dOpd, std::fabs(one.opticalPathDifference[k] - ref.opticalPathDifference[k]));
    contrast = std::max(contrast, std::fabs(ref.irradiance[k] - 1.0));
  }
  std::cout << "[batched] 48^2 shadowgraph: largest |dI| " << dI << " (contrast " << contrast
            << "), |dOPD| " << dOpd << " m\n";
  EXPECT_GT(contrast, 0.1);
  EXPECT_LT(dI, 1e-5);
  EXPECT_LT(dOpd, 1e-12);
}
