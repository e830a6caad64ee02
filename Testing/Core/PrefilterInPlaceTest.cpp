// The in-place direct prefilter of padded float or double volumes and the
// slab-built spline medium against the whole-volume recursive prefilter; a
// piece's coefficients against the whole's.
#include "schlieren/medium/PrefilterInPlace.h"
#include "schlieren/medium/Ambient.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/support/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace schlieren;

namespace {

std::vector<double> wavy(const std::array<int, 3>& d) {
  const std::size_t count = std::size_t(d[0]) * std::size_t(d[1]) * std::size_t(d[2]);
  std::vector<double> f(count);
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i)
        f[(std::size_t(k) * std::size_t(d[1]) + std::size_t(j)) * std::size_t(d[0]) +
          std::size_t(i)] = std::sin(0.7 * i + 0.3 * j * j) * std::cos(0.45 * k) + 0.01 * (i % 3);
  return f;
}

// The padded volume holding f in its interior.
template <class Scalar>
std::vector<Scalar> padded(const std::vector<double>& f, const std::array<int, 3>& d, int pad) {
  const std::size_t px = std::size_t(d[0] + 2 * pad), py = std::size_t(d[1] + 2 * pad);
  std::vector<Scalar> out(px * py * std::size_t(d[2] + 2 * pad), Scalar(0));
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i)
        out[(std::size_t(k + pad) * py + std::size_t(j + pad)) * px + std::size_t(i + pad)] =
            Scalar(f[(std::size_t(k) * std::size_t(d[1]) + std::size_t(j)) * std::size_t(d[0]) +
                     std::size_t(i)]);
  return out;
}

// Largest |padded - reference| over the whole padded volume, the reference's
// pad being its mirror image.
template <class Scalar>
double worstAgainst(const std::vector<Scalar>& got, const std::vector<double>& ref,
                    const std::array<int, 3>& d, int pad, Mirror m) {
  const long px = d[0] + 2 * pad, py = d[1] + 2 * pad, pz = d[2] + 2 * pad;
  double worst = 0;
  for (long k = 0; k < pz; ++k)
    for (long j = 0; j < py; ++j)
      for (long i = 0; i < px; ++i) {
        const long si = mirrorIndex(i - pad, d[0], m), sj = mirrorIndex(j - pad, d[1], m),
                   sk = mirrorIndex(k - pad, d[2], m);
        const double r = ref[std::size_t((sk * d[1] + sj) * d[0] + si)];
        worst = std::max(worst, std::fabs(double(got[std::size_t((k * py + j) * px + i)]) - r));
      }
  return worst;
}

} // namespace

TEST(PrefilterInPlace, MatchesTheDoubleVolumePrefilterOnOddSizesAndBothMirrors) {
  // 13 and 11 are not multiples of the 8 lines filtered together.
  const std::array<int, 3> d{13, 11, 9};
  for (Mirror m : {Mirror::WholeSample, Mirror::HalfSample}) {
    std::vector<double> ref = wavy(d);
    std::vector<double> dbl = padded<double>(ref, d, 2);
    std::vector<float> flt = padded<float>(ref, d, 2);
    prefilterVolume(ref.data(), d, m, {1, false, 64});
    prefilterPadded(dbl.data(), d, 2, m, {1, false, 64});
    prefilterPadded(flt.data(), d, 2, m, {1, false, 64});
    EXPECT_LT(worstAgainst(dbl, ref, d, 2, m), 1e-14);
    // Float storage between the passes: a few float roundings of values ~1.
    EXPECT_LT(worstAgainst(flt, ref, d, 2, m), 1e-6);
    EXPECT_GT(worstAgainst(flt, ref, d, 2, m), 0.0); // it is the float path
  }
}

TEST(PrefilterInPlace, IdenticalForAnyThreadCount) {
  const std::array<int, 3> d{37, 21, 18};
  const std::vector<double> f = wavy(d);
  std::vector<float> a = padded<float>(f, d, 2), b = a;
  prefilterPadded(a.data(), d, 2, Mirror::WholeSample, {1, false, 64});
  prefilterPadded(b.data(), d, 2, Mirror::WholeSample, {2, false, 1});
  EXPECT_EQ(a, b);
}

// The direct form at the double reach is the recursive prefilter to
// round-off; at the float reach, to its dropped tail.
TEST(PrefilterInPlace, InterleavedLinesMatchTheRecursiveFilter) {
  const std::size_t n = 37, lines = 11;
  std::vector<double> c(n * lines), single(n * lines);
  for (std::size_t q = 0; q < c.size(); ++q)
    c[q] = std::sin(0.37 * double(q)) + 0.1 * double(q % 5);
  single = c;
  std::vector<double> near = c;
  prefilterLines(c.data(), n, lines, Mirror::HalfSample, kPrefilterReachDouble);
  prefilterLines(near.data(), n, lines, Mirror::HalfSample, kPrefilterReach);
  double worst = 0;
  for (std::size_t l = 0; l < lines; ++l) {
    prefilterLine(single.data() + l, n, std::ptrdiff_t(lines), Mirror::HalfSample);
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_NEAR(c[k * lines + l], single[k * lines + l], 1e-14);
      worst = std::max(worst, std::fabs(near[k * lines + l] - single[k * lines + l]));
    }
  }
  // |samples| <= 1.4: the tail 2 sqrt(3) |z|^14 / (1 - |z|) of that.
  EXPECT_LT(worst, 1.4 * 4.7e-8);
  EXPECT_GT(worst, 1e-12); // it is the truncated form
}

// The taps are the inverse of the [1 4 1] / 6 kernel: applied to the
// coefficients, the kernel gives the samples back, to the tail.
TEST(PrefilterInPlace, FloatReachInvertsTheInterpolationKernel) {
  const std::array<double, kPrefilterReachDouble + 1>& h = prefilterTaps();
  EXPECT_NEAR(h[0], std::sqrt(3.0), 1e-15);
  for (Mirror m : {Mirror::WholeSample, Mirror::HalfSample}) {
    const std::size_t n = 50;
    std::vector<double> f(n);
    std::mt19937 random(3);
    for (double& v : f)
      v = std::uniform_real_distribution<double>(-1, 1)(random);
    std::vector<double> c = f;
    prefilterLines(c.data(), n, 1, m, kPrefilterReach);
    double worst = 0;
    for (long k = 0; k < long(n); ++k) {
      const double back = (c[std::size_t(mirrorIndex(k - 1, long(n), m))] + 4 * c[std::size_t(k)] +
                           c[std::size_t(mirrorIndex(k + 1, long(n), m))]) /
                          6;
      worst = std::max(worst, std::fabs(back - f[std::size_t(k)]));
    }
    EXPECT_LT(worst, 6e-8);
  }
}

// A piece of the volume with 16 ghost layers, prefiltered on its own, holds
// the whole volume's float coefficients bit for bit from the prefilter's
// reach inside its cut faces (3 samples past its own), at any cut; one
// sample farther out they differ (the test can fail).
TEST(PrefilterInPlace, APieceWithSixteenGhostsHasTheWholeCoefficients) {
  const std::array<int, 3> d{45, 38, 41};
  std::vector<double> f(Lattice(d).count());
  std::mt19937 random(11);
  for (double& v : f)
    v = std::uniform_real_distribution<double>(-1e-3, 1e-3)(random);
  const int pad = 2, ghosts = 16, exact = ghosts - kPrefilterReach;
  std::vector<float> whole = padded<float>(f, d, pad);
  prefilterPadded(whole.data(), d, pad, Mirror::WholeSample, {2, false, 1});
  const std::size_t wx = std::size_t(d[0] + 2 * pad), wy = std::size_t(d[1] + 2 * pad);
  // Owned samples [lo, hi) per axis: cuts along each axis, and a corner block.
  std::vector<std::array<int, 6>> owned;
  for (int a = 0; a < 3; ++a)
    for (int cut : {8, 16, 24, 32}) {
      std::array<int, 6> lower{0, d[0], 0, d[1], 0, d[2]}, upper = lower;
      lower[2 * a + 1] = cut;
      upper[2 * a] = cut;
      owned.push_back(lower);
      owned.push_back(upper);
    }
  owned.push_back({8, 24, 16, 32, 8, 32});
  int farther = 0;
  for (const std::array<int, 6>& o : owned) {
    std::array<int, 3> lo, pd, elo, ehi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(0, o[2 * a] - ghosts);
      pd[a] = std::min(d[a], o[2 * a + 1] + ghosts) - lo[a];
      elo[a] = std::max(0, o[2 * a] - exact);
      ehi[a] = std::min(d[a], o[2 * a + 1] + exact);
    }
    std::vector<double> pf(Lattice(pd).count());
    for (int k = 0; k < pd[2]; ++k)
      for (int j = 0; j < pd[1]; ++j)
        for (int i = 0; i < pd[0]; ++i)
          pf[(std::size_t(k) * std::size_t(pd[1]) + std::size_t(j)) * std::size_t(pd[0]) +
             std::size_t(i)] =
              f[(std::size_t(k + lo[2]) * std::size_t(d[1]) + std::size_t(j + lo[1])) *
                    std::size_t(d[0]) +
                std::size_t(i + lo[0])];
    std::vector<float> piece = padded<float>(pf, pd, pad);
    prefilterPadded(piece.data(), pd, pad, Mirror::WholeSample, {1, false, 64});
    const std::size_t px = std::size_t(pd[0] + 2 * pad), py = std::size_t(pd[1] + 2 * pad);
    auto at = [&](const std::vector<float>& v, std::size_t sx, std::size_t sy, int i, int j,
                  int k) {
      return v[(std::size_t(k + pad) * sy + std::size_t(j + pad)) * sx + std::size_t(i + pad)];
    };
    std::size_t unequal = 0;
    for (int k = elo[2]; k < ehi[2]; ++k)
      for (int j = elo[1]; j < ehi[1]; ++j)
        for (int i = elo[0]; i < ehi[0]; ++i)
          unequal +=
              at(whole, wx, wy, i, j, k) != at(piece, px, py, i - lo[0], j - lo[1], k - lo[2]);
    EXPECT_EQ(unequal, 0u) << "owned " << o[0] << ".." << o[1] << " x " << o[2] << ".." << o[3]
                           << " x " << o[4] << ".." << o[5];
    // One sample farther out than the reach allows, below a cut along x.
    if (o[0] > ghosts) {
      const int i = o[0] - exact - 1;
      for (int k = elo[2]; k < ehi[2]; ++k)
        for (int j = elo[1]; j < ehi[1]; ++j)
          farther +=
              at(whole, wx, wy, i, j, k) != at(piece, px, py, i - lo[0], j - lo[1], k - lo[2]);
    }
  }
  EXPECT_GT(farther, 0);
}

TEST(SplineMediumSlabs, SlabsEqualTheArrayAndFindTheBoundaryMean) {
  UniformGrid g;
  g.dims = {12, 10, 9};
  g.spacing = {1e-3, 1e-3, 1e-3};
  std::vector<double> n = wavy(g.dims);
  for (double& v : n)
    v = 1.0003 + 1e-4 * v;
  const std::size_t slab = 12 * 10;
  int rims = 0;
  auto source = [&](int k, double* out, bool rim) {
    rims += rim;
    std::copy_n(n.data() + std::size_t(k) * slab, slab, out);
  };
  const double ambient = boundaryMeanIndex(n.data(), g.dims);
  const SplineMedium<float> fromArray(g, n.data(), n.size(), ambient);
  const SplineMedium<float> fromSlabs(g, source, std::nan(""));
  EXPECT_EQ(fromSlabs.ambientIndex(), ambient);
  EXPECT_EQ(rims, 9); // one first pass over the slabs' rims
  double worst = 0;
  for (double x = 0.5e-3; x < 11e-3; x += 0.73e-3)
    for (double z = 0.2e-3; z < 8e-3; z += 0.61e-3) {
      const MediumSample a = fromArray.sample({x, 4.3e-3, z}), b = fromSlabs.sample({x, 4.3e-3, z});
      worst = std::max({worst, std::fabs(a.n - b.n), 1e-3 * std::fabs(a.grad.x - b.grad.x)});
    }
  EXPECT_EQ(worst, 0.0);
  const SplineMedium<float> given(g, source, ambient);
  EXPECT_EQ(rims, 9); // none with the ambient given
  EXPECT_EQ(given.sample({3.3e-3, 4.1e-3, 5.2e-3}).n, fromArray.sample({3.3e-3, 4.1e-3, 5.2e-3}).n);
}

TEST(SplineMediumSlabs, ABadSampleIsNamedWithItsSlab) {
  UniformGrid g;
  g.dims = {6, 5, 4};
  g.spacing = {1, 1, 1};
  auto source = [](int k, double* out, bool) {
    std::fill_n(out, 30, 1.0);
    if (k == 2) out[7] = -1.0;
  };
  try {
    const SplineMedium<float> m(g, source, std::nan(""));
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("(i, j, k = 1, 1, 2)"), std::string::npos) << e.what();
  }
}
