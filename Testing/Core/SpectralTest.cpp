// Spectral reconstruction: DCT upsampling and derivatives on their exact basis,
// on smooth data, and the accuracy and cost of the three gradient methods on a
// smooth field and on a sharp front. Also the ideal-gas helpers' inputs.
#include "schlieren/medium/Spectral.h"
#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

using namespace schlieren;
using schlieren::testing::expectThrowsWith;
using schlieren::testing::sampleOn;

namespace {

// A grid whose x axis carries the data (y, z are constant lines of 4 samples).
UniformGrid lineGrid(int n, Centering c, double h) {
  UniformGrid g;
  g.dims = {n, 4, 4};
  g.spacing = {h, 1, 1};
  g.centering = c;
  return g;
}

} // namespace

TEST(Spectral, UpsamplingReproducesTheCosineBasis) {
  for (Centering c : {Centering::Cell, Centering::Point}) {
    const int N = 16;
    const UniformGrid g = lineGrid(N, c, 1.0 / (c == Centering::Cell ? N : N - 1));
    double worst = 0;
    for (int k = 0; k < N; ++k) {
      auto basis = [&](const Vec3& p) { return std::cos(k * kPi * p.x); }; // on [0, 1]
      UniformGrid fine;
      const std::vector<double> up = spectralUpsample(g, sampleOn(g, basis), 3, fine);
      const std::vector<double> exact = sampleOn(fine, basis);
      ASSERT_EQ(up.size(), exact.size());
      for (std::size_t q = 0; q < up.size(); ++q)
        worst = std::max(worst, std::fabs(up[q] - exact[q]));
    }
    std::cout << "[spectral] " << (c == Centering::Cell ? "DCT-II/III" : "DCT-I")
              << " upsampling x3 of the cosine basis: max error " << worst << "\n";
    EXPECT_LT(worst, 1e-13);
  }
}

TEST(Spectral, DerivativeOfBasisAndSmoothData) {
  for (Centering c : {Centering::Cell, Centering::Point}) {
    const int N = 32;
    const double h = 1.0 / (c == Centering::Cell ? N : N - 1);
    const UniformGrid g = lineGrid(N, c, h);
    double worstBasis = 0;
    for (int k = 1; k < N - 1; ++k) {
      const std::vector<double> d = spectralDerivative(
          g, sampleOn(g, [&](const Vec3& p) { return std::cos(k * kPi * p.x); }), 0);
      const std::vector<double> e =
          sampleOn(g, [&](const Vec3& p) { return -k * kPi * std::sin(k * kPi * p.x); });
      for (std::size_t q = 0; q < d.size(); ++q)
        worstBasis = std::max(worstBasis, std::fabs(d[q] - e[q]) / (k * kPi));
    }
    // Smooth data with f' = 0 at both walls (consistent with the even extension).
    auto bump = [](const Vec3& p) { return std::exp(-std::pow((p.x - 0.5) / 0.08, 2)); };
    auto dbump = [](const Vec3& p) {
      return -2 * (p.x - 0.5) / (0.08 * 0.08) * std::exp(-std::pow((p.x - 0.5) / 0.08, 2));
    };
    const std::vector<double> d = spectralDerivative(g, sampleOn(g, bump), 0);
    const std::vector<double> e = sampleOn(g, dbump);
    double worstBump = 0;
    for (std::size_t q = 0; q < d.size(); ++q)
      worstBump = std::max(worstBump, std::fabs(d[q] - e[q]));
    std::cout << "[spectral] " << (c == Centering::Cell ? "cell" : "point")
              << " derivative: basis relative error " << worstBasis << ", Gaussian (N = 32) "
              << worstBump << " (peak slope " << 2 / 0.08 * std::exp(-0.5) * std::sqrt(0.5)
              << ")\n";
    EXPECT_LT(worstBasis, 1e-12);
    EXPECT_LT(worstBump, 1e-3);
  }
}

// Gradient accuracy at random points through the medium and build cost, for
// each method, on a smooth Gaussian and on a tanh front 1.5 cells wide.
TEST(Spectral, GradientMethodsAccuracyAndCost) {
  const int M = 48;
  UniformGrid g;
  g.dims = {M, M, M};
  g.spacing = {1.0 / M, 1.0 / M, 1.0 / M};
  g.centering = Centering::Cell;
  struct Field {
    const char* name;
    double (*n)(const Vec3&);
    Vec3 (*grad)(const Vec3&);
  };
  const Field fields[2] = {
      {"smooth Gaussian",
       [](const Vec3& p) {
         return 1.0 +
                1e-3 * std::exp(-dot(p - Vec3{0.5, 0.5, 0.5}, p - Vec3{0.5, 0.5, 0.5}) / 0.02);
       },
       [](const Vec3& p) {
         const Vec3 d = p - Vec3{0.5, 0.5, 0.5};
         return d * (-2e-3 / 0.02 * std::exp(-dot(d, d) / 0.02));
       }},
      {"tanh front, 1.5 cells",
       [](const Vec3& p) { return 1.0 + 1e-3 * std::tanh((p.x - 0.5) / (1.5 / 48)); },
       [](const Vec3& p) {
         const double c = std::cosh((p.x - 0.5) / (1.5 / 48));
         return Vec3{1e-3 / (1.5 / 48) / (c * c), 0, 0};
       }}};
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(0.2, 0.8);
  std::vector<Vec3> probes(4000);
  for (auto& p : probes)
    p = {u(gen), u(gen), u(gen)};
  double err[2][3];
  for (int f = 0; f < 2; ++f) {
    const std::vector<double> s = sampleOn(g, fields[f].n);
    int m = 0;
    for (GradientMethod method : {GradientMethod::SplineDerivative, GradientMethod::GridGradient,
                                  GradientMethod::Spectral}) {
      const auto t0 = std::chrono::steady_clock::now();
      const SplineMedium<double> medium(g, s.data(), s.size(), 1.0, method,
                                        ExecutionSettings{1, true});
      const double build =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      double sq = 0, ref = 0;
      for (const Vec3& p : probes) {
        sq += std::pow(length(medium.sample(p).grad - fields[f].grad(p)), 2);
        ref += std::pow(length(fields[f].grad(p)), 2);
      }
      err[f][m] = std::sqrt(sq / ref);
      std::cout << "[gradient methods] " << fields[f].name << ", "
                << (m == 0   ? "spline derivative"
                    : m == 1 ? "grid gradient (4th-order FD)"
                             : "spectral")
                << ": relative RMS gradient error " << err[f][m] << ", build " << build
                << " s (48^3, 1 thread), " << medium.storageBytes() / 1e6 << " MB\n";
      ++m;
    }
  }
  // Smooth data: the spectral derivative is the most accurate; at the sharp
  // front it is no better than the others (it rings).
  EXPECT_LT(err[0][2], err[0][1]);
  EXPECT_LT(err[0][2], err[0][0]);
  EXPECT_GT(err[1][2], 0.5 * std::min(err[1][0], err[1][1]));
}

TEST(Spectral, RejectsBadInput) {
  const UniformGrid g = lineGrid(8, Centering::Cell, 0.1);
  std::vector<double> s(g.sampleCount(), 1.0);
  UniformGrid fine;
  EXPECT_THROW(spectralUpsample(g, s, 0, fine), InvalidInput);
  EXPECT_THROW(spectralUpsample(g, s, 9, fine), InvalidInput);
  s.pop_back();
  EXPECT_THROW(spectralUpsample(g, s, 2, fine), InvalidInput);
  EXPECT_THROW(spectralDerivative(g, s, 0), InvalidInput);
  EXPECT_THROW(speciesMolarMass("unobtainium"), InvalidInput);
  EXPECT_NEAR(speciesMolarMass("N2"), 28.0134e-3, 1e-6);
}
