// B1-B4 of docs/numerics.md section 6: the cubic B-spline prefilter and evaluation,
// for both mirror conventions.
#include "schlieren/medium/BSpline.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/support/Constants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <vector>

using namespace schlieren;

namespace {

std::vector<double> randomData(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  std::vector<double> f(n);
  for (auto& v : f)
    v = dist(gen);
  return f;
}

// Dense Gaussian elimination of (c[k-1] + 4 c[k] + c[k+1]) / 6 = f[k] with the
// mirror folded into the first and last rows.
std::vector<double> directSolve(const std::vector<double>& f, Mirror mirror,
                                Parity parity = Parity::Even) {
  const std::size_t n = f.size();
  std::vector<std::vector<double>> a(n, std::vector<double>(n + 1, 0.0));
  for (std::size_t k = 0; k < n; ++k) {
    a[k][k] += 4.0 / 6.0;
    for (long off : {-1L, 1L}) {
      const long q = long(k) + off;
      a[k][mirrorIndex(q, long(n), mirror)] += mirrorSign(q, long(n), mirror, parity) / 6.0;
    }
    a[k][n] = f[k];
  }
  for (std::size_t p = 0; p < n; ++p) {
    std::size_t piv = p;
    for (std::size_t r = p + 1; r < n; ++r)
      if (std::fabs(a[r][p]) > std::fabs(a[piv][p])) piv = r;
    std::swap(a[p], a[piv]);
    for (std::size_t r = 0; r < n; ++r) {
      if (r == p) continue;
      const double m = a[r][p] / a[p][p];
      for (std::size_t c = p; c <= n; ++c)
        a[r][c] -= m * a[p][c];
    }
  }
  std::vector<double> c(n);
  for (std::size_t k = 0; k < n; ++k)
    c[k] = a[k][n] / a[k][k];
  return c;
}

struct Case {
  Mirror mirror;
  Parity parity;
  const char* name;
};
// Odd data (derivative channels) vanish on a whole-sample mirror plane.
const Case kCases[] = {{Mirror::WholeSample, Parity::Even, "whole-sample"},
                       {Mirror::HalfSample, Parity::Even, "half-sample"},
                       {Mirror::WholeSample, Parity::Odd, "whole-sample odd"},
                       {Mirror::HalfSample, Parity::Odd, "half-sample odd"}};

std::vector<double> caseData(const Case& cs, std::size_t n, unsigned seed) {
  std::vector<double> f = randomData(n, seed);
  if (cs.mirror == Mirror::WholeSample && cs.parity == Parity::Odd) f.front() = f.back() = 0.0;
  return f;
}

// Max error of value and derivative of the 1D spline of cos(3 pi x) on [0, 1]
// with M intervals (point samples) or M cells (cell samples).
void cosineErrors(int M, Mirror mirror, double& errValue, double& errDeriv) {
  const bool cell = mirror == Mirror::HalfSample;
  const long n = cell ? M : M + 1;
  std::vector<double> c(static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k)
    c[std::size_t(k)] = std::cos(3 * kPi * (k + (cell ? 0.5 : 0.0)) / M);
  prefilterLine(c.data(), c.size(), 1, mirror);
  errValue = errDeriv = 0.0;
  for (int q = 0; q <= 4000; ++q) {
    const double x = q / 4000.0;
    const double u = x * M - (cell ? 0.5 : 0.0);
    double v, d;
    evaluateLine(c.data(), n, mirror, u, v, d);
    errValue = std::max(errValue, std::fabs(v - std::cos(3 * kPi * x)));
    errDeriv = std::max(errDeriv, std::fabs(d * M + 3 * kPi * std::sin(3 * kPi * x)));
  }
}

} // namespace

TEST(BSpline, B1_InterpolationCondition) {
  for (const Case& cs : kCases)
    for (std::size_t n : {4u, 15u, 20u, 257u}) {
      const std::vector<double> f = caseData(cs, n, unsigned(n));
      std::vector<double> c = f;
      prefilterLine(c.data(), n, 1, cs.mirror, cs.parity);
      double err = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        double v, d;
        evaluateLine(c.data(), long(n), cs.mirror, double(k), v, d, cs.parity);
        err = std::max(err, std::fabs(v - f[k]));
      }
      EXPECT_LT(err, 1e-14) << cs.name << " n = " << n;
      std::cout << "[B1] " << cs.name << " n=" << n << " max |s(k) - f(k)| = " << err << "\n";
    }
}

TEST(BSpline, B2_OrdersOnCosine1D) {
  for (const Case& cs : kCases) {
    if (cs.parity == Parity::Odd) continue; // cos(3 pi x) is even about both ends
    double ev[4], ed[4];
    const int Ms[4] = {32, 64, 128, 256};
    for (int i = 0; i < 4; ++i)
      cosineErrors(Ms[i], cs.mirror, ev[i], ed[i]);
    for (int i = 1; i < 4; ++i) {
      const double pv = std::log2(ev[i - 1] / ev[i]), pd = std::log2(ed[i - 1] / ed[i]);
      std::cout << "[B2] " << cs.name << " M=" << Ms[i] << " value err " << ev[i] << " order " << pv
                << ", derivative err " << ed[i] << " order " << pd << "\n";
      EXPECT_GE(pv, 3.9) << cs.name;
      EXPECT_LE(pv, 4.1) << cs.name;
      EXPECT_GE(pd, 2.9) << cs.name;
      EXPECT_LE(pd, 3.1) << cs.name;
    }
  }
}

// The same orders in 3D through the gridded medium's own evaluator, for both
// gradient methods; the grid-gradient channels are splined 4th-order
// differences, so their gradient converges at order 4, not 3.
TEST(BSpline, B2_OrdersOnCosine3D) {
  const double amp = 0.01;
  auto f = [&](const Vec3& p) {
    return 1.0 + amp * std::cos(3 * kPi * p.x) * std::cos(3 * kPi * p.y) * std::cos(3 * kPi * p.z);
  };
  auto grad = [&](const Vec3& p) {
    const double cx = std::cos(3 * kPi * p.x), cy = std::cos(3 * kPi * p.y),
                 cz = std::cos(3 * kPi * p.z), sx = std::sin(3 * kPi * p.x),
                 sy = std::sin(3 * kPi * p.y), sz = std::sin(3 * kPi * p.z), k = -3 * kPi * amp;
    return Vec3{k * sx * cy * cz, k * cx * sy * cz, k * cx * cy * sz};
  };
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> probes(20000);
  for (auto& p : probes)
    p = {unit(gen), unit(gen), unit(gen)};
  for (const Centering centering : {Centering::Point, Centering::Cell})
    for (const GradientMethod method :
         {GradientMethod::SplineDerivative, GradientMethod::GridGradient}) {
      const int Ms[3] = {32, 64, 128};
      double ev[3], eg[3];
      for (int i = 0; i < 3; ++i) {
        const int M = Ms[i];
        UniformGrid g;
        g.centering = centering;
        const int n = centering == Centering::Cell ? M : M + 1;
        g.dims = {n, n, n};
        g.spacing = {1.0 / M, 1.0 / M, 1.0 / M};
        std::vector<double> s(g.sampleCount());
        for (int k = 0; k < n; ++k)
          for (int j = 0; j < n; ++j)
            for (int q = 0; q < n; ++q)
              s[g.linearIndex(q, j, k)] = f(g.worldFromIndex({double(q), double(j), double(k)}));
        const SplineMedium<double> m(g, s.data(), s.size(), 1.0, method);
        ev[i] = eg[i] = 0.0;
        for (const Vec3& p : probes) {
          const MediumSample ms = m.sample(p);
          ev[i] = std::max(ev[i], std::fabs(ms.n - f(p)));
          eg[i] = std::max(eg[i], length(ms.grad - grad(p)));
        }
      }
      const bool gridGrad = method == GradientMethod::GridGradient;
      for (int i = 1; i < 3; ++i) {
        const double pv = std::log2(ev[i - 1] / ev[i]), pg = std::log2(eg[i - 1] / eg[i]);
        std::cout << "[B2-3D] " << (centering == Centering::Cell ? "cell" : "point") << " "
                  << (gridGrad ? "grid-gradient" : "spline-derivative") << " M=" << Ms[i]
                  << " value err " << ev[i] << " order " << pv << ", gradient err " << eg[i]
                  << " order " << pg << "\n";
        EXPECT_GE(pv, 3.9);
        EXPECT_LE(pv, 4.1);
        if (gridGrad) {
          EXPECT_GE(pg, 3.8);
        } else {
          EXPECT_GE(pg, 2.9);
          EXPECT_LE(pg, 3.1);
        }
      }
    }
}

// Continuous frequency response of the cardinal spline, from its impulse
// response integrated exactly piecewise (Simpson on each knot interval).
TEST(BSpline, B3_FrequencyResponse) {
  const long n = 241, centre = 120;
  std::vector<double> c(std::size_t(n), 0.0);
  c[std::size_t(centre)] = 1.0;
  prefilterLine(c.data(), c.size(), 1, Mirror::WholeSample);
  auto eta = [&](double u) {
    double v, d;
    evaluateLine(c.data(), n, Mirror::WholeSample, u, v, d);
    return v;
  };
  auto response = [&](double omega) {
    double sum = 0.0;
    const int sub = 32; // even
    for (long k = centre - 80; k < centre + 80; ++k) {
      const double h = 1.0 / sub;
      for (int s = 0; s < sub; s += 2) {
        const double x0 = k + s * h;
        auto g = [&](double x) { return eta(x) * std::cos(omega * (x - centre)); };
        sum += h / 3.0 * (g(x0) + 4.0 * g(x0 + h) + g(x0 + 2 * h));
      }
    }
    return sum;
  };
  auto formula = [](double omega) {
    const double a = omega / 2.0, s = std::sin(a) / a;
    return s * s * s * s * 3.0 / (2.0 + std::cos(omega));
  };
  const double hPi = response(kPi), hHalf = response(kPi / 2);
  std::cout << "[B3] H(pi) = " << hPi << " (0.49277), H(pi/2) = " << hHalf << " (0.98553)\n";
  EXPECT_NEAR(hPi, 0.49277, 1e-4);
  EXPECT_NEAR(hHalf, 0.98553, 1e-4);
  for (double omega : {0.3, 1.0, 2.0, 2.8})
    EXPECT_NEAR(response(omega), formula(omega), 1e-5);
}

TEST(BSpline, B4_PrefilterMatchesDirectSolve) {
  for (const Case& cs : kCases)
    for (std::size_t n : {4u, 15u, 20u}) {
      const std::vector<double> f = caseData(cs, n, 100u + unsigned(n));
      std::vector<double> c = f;
      prefilterLine(c.data(), n, 1, cs.mirror, cs.parity);
      const std::vector<double> ref = directSolve(f, cs.mirror, cs.parity);
      double err = 0.0;
      for (std::size_t k = 0; k < n; ++k)
        err = std::max(err, std::fabs(c[k] - ref[k]));
      std::cout << "[B4] " << cs.name << " n=" << n << " max |c - c_direct| = " << err << "\n";
      EXPECT_LT(err, 1e-14) << cs.name << " n = " << n;
    }
}

TEST(BSpline, VolumePrefilterIsSeparableAndThreadIndependent) {
  const std::array<int, 3> dims{9, 7, 6};
  const std::vector<double> f = randomData(9 * 7 * 6, 3);
  std::vector<double> a = f, b = f, ref = f;
  prefilterVolume(a.data(), dims, Mirror::HalfSample, ExecutionSettings{1, true});
  prefilterVolume(b.data(), dims, Mirror::HalfSample, ExecutionSettings{});
  for (std::size_t q = 0; q < a.size(); ++q)
    ASSERT_EQ(a[q], b[q]);
  // Reference: filter z, then y, then x by hand (separable filters commute).
  for (int j = 0; j < 7; ++j)
    for (int i = 0; i < 9; ++i)
      prefilterLine(ref.data() + i + 9 * j, 6, 63, Mirror::HalfSample);
  for (int k = 0; k < 6; ++k)
    for (int i = 0; i < 9; ++i)
      prefilterLine(ref.data() + i + 63 * k, 7, 9, Mirror::HalfSample);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 7; ++j)
      prefilterLine(ref.data() + 9 * j + 63 * k, 9, 1, Mirror::HalfSample);
  for (std::size_t q = 0; q < a.size(); ++q)
    EXPECT_NEAR(a[q], ref[q], 1e-13);
}
