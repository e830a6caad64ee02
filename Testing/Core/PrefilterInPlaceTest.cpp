// The in-place prefilter of padded float or double volumes and the slab-built
// spline medium against the whole-volume double prefilter they replace.
#include "schlieren/medium/PrefilterInPlace.h"
#include "schlieren/medium/Ambient.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/support/Error.h"

#include <gtest/gtest.h>

#include <cmath>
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

// To round-off: the compiler may contract differently across lanes.
TEST(PrefilterInPlace, InterleavedLinesMatchOneLineAtATime) {
  const std::size_t n = 17, lines = 11;
  std::vector<double> c(n * lines), single(n * lines);
  for (std::size_t q = 0; q < c.size(); ++q)
    c[q] = std::sin(0.37 * double(q)) + 0.1 * double(q % 5);
  single = c;
  prefilterLines(c.data(), n, lines, Mirror::HalfSample);
  for (std::size_t l = 0; l < lines; ++l) {
    prefilterLine(single.data() + l, n, std::ptrdiff_t(lines), Mirror::HalfSample);
    for (std::size_t k = 0; k < n; ++k)
      EXPECT_NEAR(c[k * lines + l], single[k * lines + l], 1e-14); // FMA contraction
  }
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
