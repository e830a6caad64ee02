// The curvilinear-grid medium: an affine grid against the equivalent uniform
// SplineMedium, a polar grid against the analytic field (error and order), the
// locator's round trip, and the errors bad grids must raise.
#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/rays/TraceBatch.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <string>

using namespace schlieren;
using schlieren::testing::expectThrowsWith;
using schlieren::testing::sampleOn;

namespace {

// n = 1 + A exp(-|r - c|^2 / (2 s^2)), in world space.
struct Bump : GaussianBumpMedium {
  Bump() {
    A = 0.01;
    s = 0.07;
  }
};

// Points of a grid with `dims` points, X = map(i, j, k) (logical indices).
std::vector<double> gridPoints(const std::array<int, 3>& dims,
                               const std::function<Vec3(double, double, double)>& map) {
  std::vector<double> p;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const Vec3 x = map(i, j, k);
        p.insert(p.end(), {x.x, x.y, x.z});
      }
  return p;
}

template <class F> std::vector<double> samplePoints(const std::vector<double>& pts, const F& f) {
  std::vector<double> s(pts.size() / 3);
  for (std::size_t q = 0; q < s.size(); ++q)
    s[q] = f(Vec3{pts[3 * q], pts[3 * q + 1], pts[3 * q + 2]});
  return s;
}

Box boxOf(const std::vector<double>& pts) {
  Box b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
  for (std::size_t q = 0; q < pts.size(); q += 3) {
    b.lo = {std::min(b.lo.x, pts[q]), std::min(b.lo.y, pts[q + 1]), std::min(b.lo.z, pts[q + 2])};
    b.hi = {std::max(b.hi.x, pts[q]), std::max(b.hi.y, pts[q + 1]), std::max(b.hi.z, pts[q + 2])};
  }
  return b;
}

// An affine map x -> A x + t with rows a[0..2]: a rotation times a shear and a
// stretch, right-handed.
struct Affine {
  Vec3 a[3], t{0.1, -0.2, 0.3};
  Affine() {
    const double S[3][3] = {{1.2, 0.3, 0.0}, {0.0, 0.9, 0.2}, {0.1, 0.0, 1.0}};
    const double c = std::cos(0.5), s = std::sin(0.5); // about (1, 1, 1)/sqrt 3
    const double u[3] = {1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
    double R[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const double eps = (i == j) ? 0 : ((j == (i + 1) % 3) ? -u[3 - i - j] : u[3 - i - j]);
        R[i][j] = (i == j ? c : 0.0) + (1 - c) * u[i] * u[j] + s * eps;
      }
    for (int i = 0; i < 3; ++i) {
      double r[3] = {0, 0, 0};
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          r[j] += R[i][k] * S[k][j];
      a[i] = {r[0], r[1], r[2]};
    }
  }
  Vec3 operator()(const Vec3& x) const {
    return Vec3{dot(a[0], x), dot(a[1], x), dot(a[2], x)} + t;
  }
  double det() const { return dot(a[0], cross(a[1], a[2])); }
  // A^-1 (p - t): columns of A^-1 are the cross products of A's rows / det.
  Vec3 inverse(const Vec3& p) const {
    const Vec3 q = p - t;
    const Vec3 c0 = cross(a[1], a[2]), c1 = cross(a[2], a[0]), c2 = cross(a[0], a[1]);
    return (q.x * c0 + q.y * c1 + q.z * c2) * (1.0 / det());
  }
  // A^-T g.
  Vec3 inverseTranspose(const Vec3& g) const {
    const Vec3 c0 = cross(a[1], a[2]), c1 = cross(a[2], a[0]), c2 = cross(a[0], a[1]);
    return Vec3{dot(c0, g), dot(c1, g), dot(c2, g)} * (1.0 / det());
  }
};

// The uniform SplineMedium in the affine grid's own frame, seen through the map:
// what the curvilinear medium must reproduce for an affine grid.
struct AffineSplineMedium {
  const SplineMedium<double>* spline;
  const Affine* map;
  Box box;
  MediumSample sample(const Vec3& p) const {
    const MediumSample s = spline->sample(map->inverse(p));
    return {s.n, map->inverseTranspose(s.grad)};
  }
  Box bounds() const { return box; }
  double ambientIndex() const { return 1.0; }
};

template <class M1, class M2>
double worstExitDifference(const M1& a, const M2& b, const std::vector<Ray>& rays,
                           const TraceSettings& ts) {
  double worst = 0;
  for (const Ray& r : rays) {
    const TraceResult x = traceRay(a, ts, r), y = traceRay(b, ts, r);
    EXPECT_EQ(x.status, RayStatus::Exited);
    EXPECT_EQ(y.status, RayStatus::Exited);
    worst = std::max(worst, length(x.ray.w - y.ray.w));
  }
  return worst;
}

// Polar (cylindrical) grid: i -> r in [0.1, 1.3], j -> theta in [-1, 1], k -> z in [0, 1.2].
struct Polar {
  int M;
  std::array<int, 3> dims() const { return {M + 1, M + 1, M + 1}; }
  Vec3 operator()(double i, double j, double k) const {
    const double r = 0.1 + 1.2 * i / M, th = -1.0 + 2.0 * j / M, z = 1.2 * k / M;
    return {r * std::cos(th), r * std::sin(th), z};
  }
};

Bump polarBump(const Box& box) {
  Bump b;
  b.s = 0.1;
  b.c = {0.7, 0.0, 0.6};
  b.box = box;
  return b;
}

std::vector<Ray> raysThrough(const Vec3& c, double below) {
  std::vector<Ray> rays;
  for (double ox : {0.0, 0.05, 0.12})
    for (double oy : {0.0, 0.07}) {
      rays.push_back({{c.x + ox, c.y + oy, below}, {0, 0, 1}, 0});
    }
  const Vec3 w = normalize({0.2, 0.1, 1.0});
  rays.push_back({c - w * ((c.z - below) / w.z) + Vec3{0.03, 0, 0}, w, 0});
  return rays;
}

} // namespace

TEST(CurvilinearMedium, AffineGridMatchesUniformSpline) {
  const int M = 24;
  const double h = 1.0 / M;
  const Affine A;
  const std::array<int, 3> dims{M + 1, M + 1, M + 1};
  const std::vector<double> pts = gridPoints(dims, [&](double i, double j, double k) {
    return A({i * h, j * h, k * h});
  });
  Bump bump;
  bump.c = A({0.5, 0.5, 0.5});
  bump.box = boxOf(pts);
  const std::vector<double> n = samplePoints(pts, [&](const Vec3& p) { return bump.sample(p).n; });
  const CurvilinearMedium curv(dims, pts.data(), pts.size(), n.data(), n.size(), 1.0);

  UniformGrid g;
  g.dims = dims;
  g.spacing = {h, h, h};
  const SplineMedium<double> spline(g, n.data(), n.size(), 1.0);
  const AffineSplineMedium ref{&spline, &A, bump.box};

  // Point samples first: n and grad n at random points of the parallelepiped.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double dn = 0, dg = 0;
  for (int q = 0; q < 2000; ++q) {
    const Vec3 p = A({U(rng), U(rng), U(rng)});
    const MediumSample a = curv.sample(p), b = ref.sample(p);
    dn = std::max(dn, std::fabs(a.n - b.n));
    dg = std::max(dg, length(a.grad - b.grad));
  }
  EXPECT_LT(dn, 1e-13);
  EXPECT_LT(dg, 1e-10);

  TraceSettings ts;
  ts.stepSize = 2e-3;
  const std::vector<Ray> rays = raysThrough(bump.c, bump.box.lo.z - 0.1);
  const double eSpline = worstExitDifference(curv, ref, rays, ts);
  const double eAnalytic = worstExitDifference(curv, bump, rays, ts);
  const double refAnalytic = worstExitDifference(ref, bump, rays, ts);
  std::cout << "[curvilinear] affine grid M=" << M << ": max |n - n_spline| " << dn
            << ", max |grad n - grad n_spline| " << dg << " 1/m; exit-direction difference vs "
            << "uniform SplineMedium " << eSpline << ", vs analytic " << eAnalytic
            << " (SplineMedium vs analytic " << refAnalytic << ")\n";
  EXPECT_LT(eSpline, 1e-11);
  EXPECT_NEAR(eAnalytic, refAnalytic, 1e-11);

  // traceBatch: parallel and serial give identical bits (no per-thread state),
  // and agree with traceRay.
  RayBatch par, ser;
  par.resize(rays.size());
  ser.resize(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i)
    par.set(i, rays[i]), ser.set(i, rays[i]);
  ExecutionSettings pe, se;
  pe.blockSize = 1;
  se.serial = true;
  traceBatch(curv, ts, par, pe);
  traceBatch(curv, ts, ser, se);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    EXPECT_EQ(par.wx[i], ser.wx[i]);
    EXPECT_EQ(par.wy[i], ser.wy[i]);
    EXPECT_EQ(par.wz[i], ser.wz[i]);
    EXPECT_EQ(par.opl[i], ser.opl[i]);
    const TraceResult one = traceRay(curv, ts, rays[i]);
    EXPECT_NEAR(one.ray.w.x, par.wx[i], 1e-15);
  }

  // Cost per sample relative to SplineMedium<double> (printed, not asserted).
  std::vector<Vec3> probe(100000);
  for (Vec3& p : probe)
    p = A({0.1 + 0.8 * U(rng), 0.1 + 0.8 * U(rng), 0.1 + 0.8 * U(rng)});
  auto timeOf = [&](const auto& medium, const auto& toPoint) {
    double sink = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const Vec3& p : probe)
      sink += medium.sample(toPoint(p)).n;
    const auto t1 = std::chrono::steady_clock::now();
    EXPECT_GT(sink, 0);
    return std::chrono::duration<double, std::nano>(t1 - t0).count() / double(probe.size());
  };
  const double tc = timeOf(curv, [](const Vec3& p) { return p; });
  const double ts0 = timeOf(spline, [&](const Vec3& p) { return A.inverse(p); });
  Vec3 xi;
  CurvilinearMedium::LocateInfo info;
  double iters = 0;
  for (const Vec3& p : probe) {
    curv.locate(p, xi, info);
    iters += info.iterations;
  }
  std::cout << "[curvilinear] cost per sample: curvilinear " << tc << " ns, SplineMedium<double> "
            << ts0 << " ns (ratio " << tc / ts0 << "); mean Newton steps "
            << iters / double(probe.size()) << "\n";
}

TEST(CurvilinearMedium, PolarGridConvergesToAnalyticTrace) {
  TraceSettings ts;
  ts.stepSize = 2e-3;
  double err[2] = {0, 0}, nerr[2] = {0, 0};
  const int Ms[2] = {20, 40};
  for (int r = 0; r < 2; ++r) {
    const Polar P{Ms[r]};
    const std::vector<double> pts = gridPoints(P.dims(), P);
    const Bump bump = polarBump(boxOf(pts));
    const std::vector<double> n =
        samplePoints(pts, [&](const Vec3& p) { return bump.sample(p).n; });
    const CurvilinearMedium curv(P.dims(), pts.data(), pts.size(), n.data(), n.size(), 1.0);
    err[r] = worstExitDifference(curv, bump, raysThrough(bump.c, -0.1), ts);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (int q = 0; q < 2000; ++q) { // point errors near the bump
      const Vec3 p = bump.c + Vec3{U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5} * 0.4;
      nerr[r] = std::max(nerr[r], std::fabs(curv.sample(p).n - bump.sample(p).n));
    }
  }
  const TraceResult ref =
      traceRay(polarBump({{-1, -1, 0}, {2, 2, 1.2}}), ts, raysThrough(polarBump({}).c, -0.1)[2]);
  const double order = std::log2(err[0] / err[1]), norder = std::log2(nerr[0] / nerr[1]);
  std::cout << "[curvilinear] polar grid (r, theta, z), bump s=0.1 (deflection of one analytic "
            << "ray " << length(ref.ray.w - Vec3{0, 0, 1})
            << "): max exit-direction error M=" << Ms[0] << " " << err[0] << ", M=" << Ms[1] << " "
            << err[1] << " (order " << order << "); max |n error| " << nerr[0] << ", " << nerr[1]
            << " (order " << norder << ")\n";
  EXPECT_GT(order, 3.0);
  EXPECT_GT(norder, 3.0);
  EXPECT_LT(err[1], 5e-5);
}

TEST(CurvilinearMedium, LocateRoundTrips) {
  const Polar P{20};
  const std::vector<double> pts = gridPoints(P.dims(), P);
  const std::vector<double> n(pts.size() / 3, 1.0);
  const CurvilinearMedium curv(P.dims(), pts.data(), pts.size(), n.data(), n.size(), 1.0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double worstX = 0, worstXi = 0;
  int maxSteps = 0;
  for (int q = 0; q < 5000; ++q) {
    const Vec3 xi{U(rng) * P.M, U(rng) * P.M, U(rng) * P.M};
    const Vec3 p = curv.worldFromLogical(xi);
    Vec3 found;
    CurvilinearMedium::LocateInfo info;
    ASSERT_TRUE(curv.locate(p, found, info)) << xi.x << " " << xi.y << " " << xi.z;
    worstX = std::max(worstX, length(curv.worldFromLogical(found) - p));
    worstXi = std::max(worstXi, length(found - xi));
    maxSteps = std::max(maxSteps, info.iterations);
  }
  EXPECT_LT(worstX, 1e-10);
  EXPECT_LT(worstXi, 1e-8);

  // Random world points of the bounding box: inside the sector (away from its
  // faces, where the spline map and the exact polar map differ by ~1e-4) they
  // must be found, round-tripping; well outside they must not.
  const Box b = curv.bounds();
  int inside = 0, outside = 0;
  double worstWorld = 0;
  for (int q = 0; q < 20000; ++q) {
    const Vec3 p{b.lo.x + U(rng) * (b.hi.x - b.lo.x), b.lo.y + U(rng) * (b.hi.y - b.lo.y),
                 b.lo.z + U(rng) * (b.hi.z - b.lo.z)};
    const double r = std::hypot(p.x, p.y), th = std::atan2(p.y, p.x);
    const double margin = std::min({r - 0.1, 1.3 - r, (1.0 - std::fabs(th)) * r, p.z, 1.2 - p.z});
    Vec3 xi;
    const bool found = curv.locate(p, xi);
    if (margin > 1e-3) {
      EXPECT_TRUE(found) << p.x << " " << p.y << " " << p.z;
      ++inside;
    } else if (margin < -1e-3) {
      EXPECT_FALSE(found) << p.x << " " << p.y << " " << p.z;
      EXPECT_EQ(curv.sample(p).n, 1.0);
      ++outside;
    }
    if (found) worstWorld = std::max(worstWorld, length(curv.worldFromLogical(xi) - p));
  }
  EXPECT_LT(worstWorld, 1e-10);
  std::cout << "[curvilinear] locate round trip (polar M=20, 5000 logical points): max |X(xi) - p| "
            << worstX << ", max |xi - xi0| " << worstXi << ", max Newton steps " << maxSteps
            << "; world points: " << inside << " inside found, " << outside
            << " outside rejected, max |X(xi) - p| " << worstWorld << "\n";
}

TEST(CurvilinearMedium, RejectsBadInput) {
  const std::array<int, 3> dims{6, 5, 4};
  auto cube = [](double i, double j, double k) { return Vec3{i * 0.1, j * 0.1, k * 0.1}; };
  const std::vector<double> pts = gridPoints(dims, cube);
  const std::vector<double> n(pts.size() / 3, 1.0);
  auto make = [&](const std::array<int, 3>& d, const std::vector<double>& p,
                  const std::vector<double>& s, double ambient = 1.0) {
    return [=] { CurvilinearMedium m(d, p.data(), p.size(), s.data(), s.size(), ambient); };
  };
  EXPECT_NO_THROW(make(dims, pts, n)());
  expectThrowsWith(make(dims, std::vector<double>(pts.begin(), pts.end() - 3), n),
                   {"point-coordinate", "357", "360"});
  expectThrowsWith(make(dims, pts, std::vector<double>(119, 1.0)),
                   {"refractive-index", "119", "120"});
  expectThrowsWith(make({3, 5, 8}, pts, n), {"at least 4", "axis 0", "3"});
  expectThrowsWith(make(dims, pts, n, 0.0), {"ambient", "0"});
  {
    std::vector<double> p = pts;
    p[3 * 7 + 1] = std::numeric_limits<double>::quiet_NaN();
    expectThrowsWith(make(dims, p, n), {"point 7", "1, 1, 0", "nan", "finite"});
  }
  {
    std::vector<double> s = n;
    s[33] = INFINITY;
    expectThrowsWith(make(dims, pts, s), {"sample 33", "3, 0, 1", "inf"});
    s[33] = -0.5;
    expectThrowsWith(make(dims, pts, s), {"sample 33", "-0.5", "positive"});
    s[33] = 0.0;
    expectThrowsWith(make(dims, pts, s), {"sample 33", "positive"});
  }
  // Plane i = 3 collapsed onto i = 2: zero-volume cells.
  expectThrowsWith(make(dims,
                        gridPoints(dims, [&](double i, double j,
                                             double k) { return cube(i == 3 ? 2 : i, j, k); }),
                        n),
                   {"degenerate", "(i, j, k = 2, 0, 0)", "det"});
  // Mirrored along i: left-handed.
  expectThrowsWith(
      make(dims, gridPoints(dims, [&](double i, double j, double k) { return cube(-i, j, k); }), n),
      {"left-handed", "reverse one axis"});
  // A full 360-degree O-grid: its last j layer is its first.
  const std::array<int, 3> ring{5, 9, 4};
  expectThrowsWith(make(ring,
                        gridPoints(ring,
                                   [](double i, double j, double k) {
                                     const double r = 1.0 + 0.1 * i, th = 2 * kPi * j / 8;
                                     return Vec3{r * std::cos(th), r * std::sin(th), 0.1 * k};
                                   }),
                        std::vector<double>(5 * 9 * 4, 1.0)),
                   {"closes on itself along j", "O-grid"});
}

// A compact blob on the polar grid: with the quiet map the rays that miss it
// cross as straight lines, and no ray's exit changes beyond round-off.
TEST(CurvilinearMedium, QuietBricksSkipWithoutChangingTheResult) {
  const Polar P{40};
  const std::vector<double> pts = gridPoints(P.dims(), P);
  const Vec3 c{0.7, 0.0, 0.6};
  const double R = 0.25;
  const std::vector<double> n = samplePoints(pts, [&](const Vec3& p) {
    const double q = dot(p - c, p - c) / (R * R);
    return q < 1 ? 1.0 + 1e-3 * std::pow(1 - q, 4) : 1.0;
  });
  const CurvilinearMedium plain(P.dims(), pts.data(), pts.size(), n.data(), n.size(), 1.0, {}, 0.0);
  const CurvilinearMedium skipping(P.dims(), pts.data(), pts.size(), n.data(), n.size(), 1.0);
  EXPECT_EQ(plain.quietFraction(), 0.0);
  const Box box = skipping.bounds();
  TraceSettings ts;
  ts.stepSize = 5e-3;
  RayBatch a;
  a.resize(48 * 48);
  for (int j = 0; j < 48; ++j)
    for (int i = 0; i < 48; ++i)
      a.set(std::size_t(j * 48 + i),
            Ray{{box.lo.x + (i + 0.5) / 48 * (box.hi.x - box.lo.x),
                 box.lo.y + (j + 0.5) / 48 * (box.hi.y - box.lo.y), box.lo.z - 0.1},
                normalize(Vec3{0.05, 0.02, 1.0}),
                0});
  RayBatch b = a;
  const BatchStats sa = traceBatch(plain, ts, a), sb = traceBatch(skipping, ts, b);
  const schlieren::testing::RayDifference worst = schlieren::testing::worstDifference(a, b);
  const double worstDir = worst.direction, worstPos = worst.position, worstOpl = worst.opticalPath;
  std::cout << "[curvilinear quiet bricks] " << skipping.quietFraction() * 100
            << " % of bricks quiet; steps " << sa.steps << " -> " << sb.steps << " ("
            << double(sa.steps) / double(sb.steps) << " x fewer); max differences: direction "
            << worstDir << ", position " << worstPos << " m, optical path " << worstOpl << " m\n";
  EXPECT_EQ(sb.exited, b.size());
  EXPECT_GT(double(sa.steps) / double(sb.steps), 1.5);
  EXPECT_LT(worstDir, 1e-9);
  EXPECT_LT(worstPos, 1e-9);
  EXPECT_LT(worstOpl, 1e-9);
}

// Thin cells on a coarse arc (30 degrees per cell, 1 mm thick): between its
// nodes a cell's image bows out by the arc's sagitta, far beyond its corners'
// box. Every point of every loud cell's image (27 per cell) must lie in a brick
// that is not quiet.
TEST(CurvilinearMedium, QuietBricksHoldEveryCellsImage) {
  const std::array<int, 3> dims{401, 6, 20};
  const std::vector<double> pts = gridPoints(dims, [](double i, double j, double k) {
    const double r = 1.0 + 1e-3 * i, th = (j - 2.5) * (30.0 * kPi / 180.0);
    return Vec3{r * std::cos(th), r * std::sin(th), 0.02 * k};
  });
  const std::vector<double> n = samplePoints(pts, [](const Vec3& p) {
    return 1.0 + 1e-4 * std::exp(-(std::hypot(p.x, p.y) - 1.0) / 2e-3);
  });
  const CurvilinearMedium medium(dims, pts.data(), pts.size(), n.data(), n.size(), 1.0);
  long loud = 0, inQuiet = 0;
  for (int k = 0; k + 1 < dims[2]; ++k)
    for (int j = 0; j + 1 < dims[1]; ++j)
      for (int i = 0; i + 1 < dims[0]; ++i)
        for (int s = 0; s < 27; ++s) {
          const Vec3 xi{i + 0.25 * (1 + s % 3), j + 0.25 * (1 + (s / 3) % 3),
                        k + 0.25 * (1 + s / 9)};
          const Vec3 x = medium.worldFromLogical(xi);
          if (std::fabs(medium.sample(x).n - 1.0) <= 1e-10) continue;
          ++loud;
          inQuiet +=
              medium.quietDistance(x, {1, 0, 0}) > 0 || medium.quietDistance(x, {0, 1, 0}) > 0;
        }
  std::cout << "[curvilinear quiet bricks, thin arc cells] " << medium.quietFraction() * 100
            << " % of bricks quiet; " << loud << " image points where n is not ambient, " << inQuiet
            << " of them in quiet bricks\n";
  EXPECT_GT(medium.quietFraction(), 0.1);
  EXPECT_GT(loud, 10000);
  EXPECT_EQ(inQuiet, 0);
}
