#include "schlieren/medium/ScatteredFit.h"

#include "schlieren/support/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <vector>

namespace {

using schlieren::ScatteredSamples;
using schlieren::UniformGrid;
using schlieren::Vec3;

// Samples at the cell centres of an n^3 lattice over [-1, 1]^3 (cells of side
// h), each moved by up to `jitter` h per axis, with f's value.
ScatteredSamples jitteredSamples(int n, double jitter, const std::function<double(Vec3)>& f,
                                 unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  const double h = 2.0 / n;
  ScatteredSamples s;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 p{-1 + (i + 0.5 + u(rng)) * h, -1 + (j + 0.5 + u(rng)) * h,
                     -1 + (k + 0.5 + u(rng)) * h};
        s.position.insert(s.position.end(), {p.x, p.y, p.z});
        s.extent.insert(s.extent.end(), {h, h, h});
        s.volume.push_back(h * h * h);
        s.value.push_back(f(p));
      }
  return s;
}

UniformGrid lattice(int n, double lo = -1, double hi = 1) {
  UniformGrid g;
  g.dims = {n, n, n};
  const double h = (hi - lo) / (n - 1);
  g.spacing = {h, h, h};
  g.origin = {lo, lo, lo};
  return g;
}

double quadratic(const Vec3& p) {
  return 1.0003 + 1e-4 * (0.3 + p.x - 2 * p.y + 0.5 * p.z + p.x * p.x - 0.7 * p.y * p.z +
                          0.25 * p.z * p.z + 0.4 * p.x * p.y);
}

double linear(const Vec3& p) {
  return 1.0003 + 1e-4 * (0.3 + p.x - 2 * p.y + 0.5 * p.z);
}

// The largest |fit - f| over the nodes at least `margin` nodes inside the lattice.
double worstError(const schlieren::LatticeFit& fit, const UniformGrid& g,
                  const std::function<double(Vec3)>& f, int margin) {
  double worst = 0;
  for (int k = margin; k < g.dims[2] - margin; ++k)
    for (int j = margin; j < g.dims[1] - margin; ++j)
      for (int i = margin; i < g.dims[0] - margin; ++i) {
        const Vec3 x = g.worldFromIndex({double(i), double(j), double(k)});
        worst = std::max(worst, std::fabs(fit.values[g.linearIndex(i, j, k)] - f(x)));
      }
  return worst;
}

// The largest |fit - f(x, y)| over the nodes at least `margin` nodes in from
// the lattice's x and y edges, on every z layer: a field of the plane.
double worstInPlaneError(const schlieren::LatticeFit& fit, const UniformGrid& g,
                         const std::function<double(double, double)>& f, int margin) {
  double worst = 0;
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = margin; j < g.dims[1] - margin; ++j)
      for (int i = margin; i < g.dims[0] - margin; ++i) {
        const Vec3 x = g.worldFromIndex({double(i), double(j), double(k)});
        worst = std::max(worst, std::fabs(fit.values[g.linearIndex(i, j, k)] - f(x.x, x.y)));
      }
  return worst;
}

// The samples' thickness and flat axes from the data's bounds lo .. hi, as
// the filter sets them.
void withShape(ScatteredSamples& s, const Vec3& lo, const Vec3& hi) {
  double least[3], most[3];
  schlieren::positionExtremes(s, least, most);
  s.setShape(schlieren::Box{lo, hi}, least, most);
}

} // namespace

// Second-order consistency: a quadratic field is reproduced to round-off at
// the nodes whose neighbourhood holds the quadratic terms (3 cells in from
// the data's faces), and a linear one at every node but the lattice's rim
// (whose corners lie outside the samples' hull), from jittered samples.
TEST(ScatteredFit, ReproducesQuadraticsInsideAndLinearFieldsEverywhere) {
  const UniformGrid g = lattice(13, -0.95, 0.95);
  const schlieren::LatticeFit q = schlieren::fitOnLattice(jitteredSamples(12, 0.3, quadratic), g);
  ASSERT_EQ(q.unreached, 0u);
  EXPECT_LT(worstError(q, g, quadratic, 3), 1e-12);
  const schlieren::LatticeFit l = schlieren::fitOnLattice(jitteredSamples(12, 0.3, linear), g);
  EXPECT_LT(worstError(l, g, linear, 1), 1e-12);
}

// Samples on one plane (a 2D mesh one cell thick): the fit is the in-plane
// quadratic, constant across the plane, at nodes off it (2 cells in from the
// data's edges).
TEST(ScatteredFit, PlanarSamplesGiveAFieldConstantAcrossThePlane) {
  ScatteredSamples s;
  const int n = 16;
  const double h = 2.0 / n;
  auto f = [](double x, double y) { return 1.0 + 1e-4 * (x - 0.5 * y + x * y + 0.3 * y * y); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -1 + (i + 0.5) * h, y = -1 + (j + 0.5) * h;
      s.position.insert(s.position.end(), {x, y, 0.0});
      s.extent.insert(s.extent.end(), {h, h, 0.2});
      s.volume.push_back(h * h * 0.2);
      s.value.push_back(f(x, y));
    }
  UniformGrid g;
  g.dims = {9, 9, 4};
  g.spacing = {0.2, 0.2, 0.2 / 3};
  g.origin = {-0.8, -0.8, -0.1};
  // Supports sized for a volume, then widened across the plane as the data's
  // thickness (one cell) and its flat axis (z) ask.
  for (const double thickness : {ScatteredSamples::kUnbounded, 0.2}) {
    withShape(s, {-1.0, -1.0, -0.5 * thickness}, {1.0, 1.0, 0.5 * thickness});
    if (std::isfinite(thickness)) {
      EXPECT_TRUE(s.flat[2]) << "the centres lie on one plane";
    }
    const schlieren::LatticeFit fit = schlieren::fitOnLattice(s, g);
    ASSERT_EQ(fit.unreached, 0u);
    EXPECT_LT(worstInPlaneError(fit, g, f, 2), 1e-12) << "thickness " << thickness;
  }
}

// A Gaussian from jittered samples: the nodes' error falls at least as h^2.5
// when the samples and the lattice are refined together (second order or
// better), and one thread gives the same bits as two.
TEST(ScatteredFit, ConvergesOnASmoothFieldAndIsDeterministic) {
  auto gauss = [](const Vec3& p) {
    return 1.0 + 1e-3 * std::exp(-(p.x * p.x + p.y * p.y + p.z * p.z) / (2 * 0.3 * 0.3));
  };
  double error[2];
  for (int level = 0; level < 2; ++level) {
    const int n = level == 0 ? 16 : 32;
    const ScatteredSamples s = jitteredSamples(n, 0.25, gauss, 11);
    const UniformGrid g = lattice(n + 1);
    schlieren::ExecutionSettings one;
    one.threads = 1;
    const schlieren::LatticeFit a = schlieren::fitOnLattice(s, g, one);
    double worst = 0;
    for (int k = 0; k <= n; ++k)
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          const Vec3 x = g.worldFromIndex({double(i), double(j), double(k)});
          worst = std::max(worst, std::fabs(a.values[g.linearIndex(i, j, k)] - gauss(x)));
        }
    error[level] = worst;
    if (level == 1) {
      schlieren::ExecutionSettings two;
      two.threads = 2;
      const schlieren::LatticeFit b = schlieren::fitOnLattice(s, g, two);
      ASSERT_EQ(a.values.size(), b.values.size());
      for (std::size_t q = 0; q < a.values.size(); ++q)
        ASSERT_EQ(a.values[q], b.values[q]) << q;
    }
  }
  const double order = std::log2(error[0] / error[1]);
  std::cout << "max node error " << error[0] << " -> " << error[1] << ": order " << order << "\n";
  EXPECT_GT(order, 2.5);
  EXPECT_LT(error[1], 2e-5);
}

double cubic(const Vec3& p) {
  return quadratic(p) + 1e-4 * (0.6 * p.x * p.x * p.x - 0.3 * p.x * p.y * p.z +
                                0.8 * p.y * p.y * p.z - 0.5 * p.z * p.z * p.z);
}

// Degree 3: a cubic field is reproduced to round-off where the cubic terms
// hold in full (4 cells in from the faces, where the effective count of
// samples passes 26), which the quadratic fit misses; one thread gives two's
// bits. (Its gain is in the film: the node errors vary smoothly from node to
// node, so the spline's second derivatives carry less noise; see
// docs/guide/input-unstructured.md.)
TEST(ScatteredFit, DegreeThreeReproducesCubics) {
  const UniformGrid g = lattice(21, -0.95, 0.95);
  ScatteredSamples s = jitteredSamples(20, 0.3, cubic);
  const double quadraticError = worstError(schlieren::fitOnLattice(s, g), g, cubic, 4);
  s.degree = 3;
  schlieren::ExecutionSettings one, both;
  one.threads = 1;
  both.threads = 2;
  const schlieren::LatticeFit a = schlieren::fitOnLattice(s, g, one);
  const schlieren::LatticeFit b = schlieren::fitOnLattice(s, g, both);
  ASSERT_EQ(a.unreached, 0u);
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t q = 0; q < a.values.size(); ++q)
    ASSERT_EQ(a.values[q], b.values[q]) << q;
  EXPECT_LT(worstError(a, g, cubic, 4), 1e-12);
  EXPECT_GT(quadraticError, 1e-8);
}

TEST(ScatteredFit, RefusesDegenerateSamples) {
  ScatteredSamples s = jitteredSamples(4, 0.0, quadratic);
  s.volume[5] = 0;
  EXPECT_THROW(schlieren::fitOnLattice(s, lattice(5)), schlieren::InvalidInput);
  s = jitteredSamples(4, 0.0, quadratic);
  s.value[3] = NAN;
  EXPECT_THROW(schlieren::fitOnLattice(s, lattice(5)), schlieren::InvalidInput);
  s.value.clear();
  EXPECT_THROW(s.validate(), schlieren::InvalidInput);
}

// A piece of the lattice fitted from only the samples that reach it (as a
// rank holding its piece fits it) is the whole fit's, bit for bit, and the
// reference is the same whatever the samples' order.
TEST(ScatteredFit, APieceFromTheSamplesReachingItIsTheWholeFit) {
  auto gauss = [](const Vec3& p) {
    return 1.0 + 1e-3 * std::exp(-(p.x * p.x + p.y * p.y + p.z * p.z) / (2 * 0.3 * 0.3));
  };
  const ScatteredSamples s = jitteredSamples(16, 0.25, gauss, 5);
  const UniformGrid g = lattice(19);
  const schlieren::LatticeFit whole = schlieren::fitOnLattice(s, g);
  const schlieren::NodeBox box{{3, 0, 7}, {9, 19, 6}};
  ScatteredSamples near;
  for (std::size_t i = 0; i < s.size(); ++i) {
    long lo[3], hi[3];
    if (!schlieren::sampleCoversNodes(s, i, g, lo, hi)) continue;
    bool meets = true;
    for (std::size_t a = 0; a < 3; ++a)
      meets = meets && hi[a] >= box.lo[a] && lo[a] < box.lo[a] + box.dims[a];
    if (!meets) continue;
    near.position.insert(near.position.end(), &s.position[3 * i], &s.position[3 * i] + 3);
    near.extent.insert(near.extent.end(), &s.extent[3 * i], &s.extent[3 * i] + 3);
    near.volume.push_back(s.volume[i]);
    near.value.push_back(s.value[i]);
  }
  ASSERT_LT(near.size(), s.size());
  ScatteredSamples reversed = s;
  std::reverse(reversed.value.begin(), reversed.value.end());
  const double reference = schlieren::fitReference(s);
  EXPECT_EQ(reference, schlieren::fitReference(reversed));
  const schlieren::LatticeFit piece = schlieren::fitLatticePiece(near, g, box, reference);
  ASSERT_EQ(piece.values.size(), std::size_t(9 * 19 * 6));
  EXPECT_EQ(piece.unreached, 0u);
  std::size_t q = 0;
  for (int k = 0; k < box.dims[2]; ++k)
    for (int j = 0; j < box.dims[1]; ++j)
      for (int i = 0; i < box.dims[0]; ++i, ++q)
        ASSERT_EQ(piece.values[q],
                  whole.values[g.linearIndex(i + box.lo[0], j + box.lo[1], k + box.lo[2])])
            << i << " " << j << " " << k;
  const schlieren::NodeBox outside{{12, 0, 0}, {9, 19, 19}};
  EXPECT_THROW(schlieren::fitLatticePiece(near, g, outside, reference), schlieren::InvalidInput);
}

namespace {

// Point data of a 2D mesh extruded one cell thick (two planes of points,
// each standing for half its cells' volume), of a field quadratic in the plane.
ScatteredSamples twoPlanes(int n, double depth, const std::function<double(double, double)>& f) {
  ScatteredSamples s;
  const double h = 2.0 / n;
  for (double z : {0.0, depth})
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const double x = -1 + i * h, y = -1 + j * h;
        const double edges = (i == 0 || i == n ? 0.5 : 1.0) * (j == 0 || j == n ? 0.5 : 1.0);
        s.position.insert(s.position.end(), {x, y, z});
        s.extent.insert(s.extent.end(), {h, h, depth});
        s.volume.push_back(edges * h * h * depth / 2);
        s.value.push_back(f(x, y));
      }
  return s;
}

} // namespace

// The two planes of points: with the data's thickness known, each support
// widens across the plane to hold the quadratic terms, and the in-plane
// quadratic is reproduced at every node 2 in from the edges, on the planes
// and between them (where a fit that dropped the constant for z^2, which the
// two planes cannot tell apart from it, would miss it). With supports sized
// for a volume the fit holds only the linear terms, everywhere, and says so;
// from jittered samples filling a volume only nodes on its faces do.
TEST(ScatteredFit, CountsTheNodesWhereTooFewSamplesHoldTheQuadratics) {
  const double depth = 0.2;
  const auto f = [](double x, double y) {
    return 1.0 + 1e-4 * (x * x - y + 0.5 * x * y - 0.3 * y * y);
  };
  ScatteredSamples s = twoPlanes(24, depth, f);
  UniformGrid g;
  g.dims = {11, 11, 5};
  g.spacing = {0.2, 0.2, depth / 4};
  g.origin = {-1.0, -1.0, 0.0};
  const schlieren::LatticeFit volumeSized = schlieren::fitOnLattice(s, g);
  ASSERT_EQ(volumeSized.unreached, 0u);
  EXPECT_EQ(volumeSized.reduced, volumeSized.values.size());

  withShape(s, {-1.0, -1.0, 0.0}, {1.0, 1.0, depth});
  EXPECT_FALSE(s.flat[2]) << "two planes of points spread across the slab";
  const schlieren::LatticeFit slab = schlieren::fitOnLattice(s, g);
  ASSERT_EQ(slab.unreached, 0u);
  EXPECT_LE(slab.reduced, std::size_t(5 * (11 * 11 - 7 * 7))); // the edges' nodes at most
  EXPECT_LT(worstInPlaneError(slab, g, f, 2), 1e-12);

  const UniformGrid cube = lattice(13);
  const schlieren::LatticeFit volume =
      schlieren::fitOnLattice(jitteredSamples(12, 0.3, quadratic), cube);
  EXPECT_GT(volume.reduced, 0u);
  EXPECT_LE(volume.reduced, std::size_t(13 * 13 * 13 - 11 * 11 * 11)); // the faces' nodes at most
  // The quadratic itself is reproduced where the basis held it.
  EXPECT_LT(worstError(volume, cube, quadratic, 3), 1e-12);
}

// The memory estimate counts the bins each support covers, as the fit lays
// them: supports widened across thin data cover more of them than supports
// sized for a volume, and the estimate rises with them.
TEST(ScatteredFit, TheMemoryEstimateCountsTheSupportsWidenedAcrossThinData) {
  const double depth = 0.2;
  ScatteredSamples s = twoPlanes(24, depth, [](double x, double) { return 1.0 + 1e-4 * x; });
  UniformGrid g;
  g.dims = {41, 41, 9};
  g.spacing = {0.05, 0.05, depth / 8};
  g.origin = {-1.0, -1.0, 0.0};
  const schlieren::NodeBox all{{0, 0, 0}, {41, 41, 9}};
  // The bins each support covers, counted from the nodes it covers.
  const auto references = [&] {
    double count = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      long lo[3], hi[3];
      if (!schlieren::sampleCoversNodes(s, i, g, lo, hi)) continue;
      double bins = 1;
      for (int a = 0; a < 3; ++a)
        bins *= double(hi[a] / 4 - lo[a] / 4 + 1);
      count += bins;
    }
    return count;
  };
  const double fixed = 41.0 * 41.0 * 9.0 * 9.0 + 48.0 * double(s.size()) + 8.0 * (11 * 11 * 3 + 1);
  const double volumeSized = references();
  EXPECT_DOUBLE_EQ(schlieren::estimatedFitBytes(s, g, all), fixed + 8.0 * volumeSized);
  withShape(s, {-1.0, -1.0, 0.0}, {1.0, 1.0, depth});
  const double widened = references();
  EXPECT_DOUBLE_EQ(schlieren::estimatedFitBytes(s, g, all), fixed + 8.0 * widened);
  std::cout << "bins a support covers: " << volumeSized / double(s.size())
            << " sized for a volume, " << widened / double(s.size())
            << " widened across the slab\n";
  EXPECT_GT(widened, 1.5 * volumeSized); // 34 and 21 bins a sample
}
