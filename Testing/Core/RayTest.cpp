// R1-R10 and T1 of docs/numerics.md section 6: the ray equation against closed-form
// paths in graded-index media, vector Snell's law, and BFEC orders.
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/optics/Snell.h"
#include "schlieren/rays/Trace.h"
#include "schlieren/support/Constants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>

using namespace schlieren;

namespace {

const double kDeg = kPi / 180.0;

TraceSettings settings(double h, std::uint32_t maxSteps = 1u << 24,
                       RaySystem sys = RaySystem::UnitDirection, StepScheme sch = StepScheme::RK4,
                       bool bfec = false) {
  TraceSettings ts;
  ts.system = sys;
  ts.scheme = sch;
  ts.bfec = bfec;
  ts.stepSize = h;
  ts.maxSteps = maxSteps;
  return ts;
}

// Advances one step at a time through the trace loop, calling visit(before,
// after) for each, until the ray exits or maxSteps is reached.
template <class M>
TraceResult march(const M& m, TraceSettings ts, Ray ray, std::uint32_t maxSteps,
                  const std::function<void(const Ray&, const Ray&)>& visit) {
  ts.maxSteps = 1;
  TraceResult r;
  r.ray = ray;
  for (std::uint32_t i = 0; i < maxSteps; ++i) {
    r = traceRay(m, ts, ray);
    visit(ray, r.ray);
    ray = r.ray;
    if (r.status != RayStatus::StepLimit) break;
  }
  return r;
}

double segmentDistance(const Vec3& a, const Vec3& b, const Vec3& p) {
  const Vec3 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::min(1.0, std::max(0.0, t));
  return length(a + t * ab - p);
}

// Exact catenary of n = n0 + g y (docs/numerics.md 1.2) at arc length s from the origin.
Vec3 catenary(double n0, double g, double theta, double s) {
  const double C = n0 * std::cos(theta), Ty0 = n0 * std::sin(theta);
  const double n = std::sqrt(C * C + (Ty0 + g * s) * (Ty0 + g * s));
  return {(C / g) * (std::asinh((Ty0 + g * s) / C) - std::asinh(Ty0 / C)), (n - n0) / g, 0.0};
}

double linearGradientError(RaySystem sys, StepScheme sch, bool bfec, int N) {
  LinearGradientMedium m;
  m.n0 = 1.0;
  m.g = {0, 0.5, 0};
  const double theta = 20 * kDeg, s = 2.0;
  const Ray start{{0, 0, 0}, {std::cos(theta), std::sin(theta), 0}, 0};
  const TraceResult r = traceRay(m, settings(s / N, std::uint32_t(N), sys, sch, bfec), start);
  EXPECT_EQ(r.status, RayStatus::StepLimit);
  return length(r.ray.r - catenary(1.0, 0.5, theta, s));
}

} // namespace

TEST(Rays, R1_LinearGradientOrder) {
  const Vec3 ref = catenary(1.0, 0.5, 20 * kDeg, 2.0);
  EXPECT_NEAR(ref.x, 1.49947888, 1e-8);
  EXPECT_NEAR(ref.y, 1.27660818, 1e-8);
  for (RaySystem sys : {RaySystem::UnitDirection, RaySystem::OpticalVector}) {
    const char* name = sys == RaySystem::UnitDirection ? "unit" : "optical-vector";
    double prev = 0;
    for (int N : {10, 20, 40, 80, 160}) {
      const double err = linearGradientError(sys, StepScheme::RK4, false, N);
      if (N == 80) {
        EXPECT_LT(err, 1e-9) << name;
      }
      if (prev > 0) {
        const double order = std::log2(prev / err);
        std::cout << "[R1] " << name << " N=" << N << " err " << err << " order " << order << "\n";
        EXPECT_GE(order, 3.8) << name << " N = " << N;
        EXPECT_LE(order, 4.2) << name << " N = " << N;
      }
      prev = err;
    }
  }
}

TEST(Rays, R2_SelfocPeriodAndHelix) {
  RadialGrinMedium m; // n0 = 1.5, a = 2
  for (double h : {1e-2, 1e-3})
    for (double r0 : {0.05, 0.2, 0.35}) {
      const double period = 2 * kPi * std::sqrt(1 - m.a * m.a * r0 * r0) / m.a;
      RadialGrinMedium slab = m;
      slab.box.lo.z = 0;
      slab.box.hi.z = period; // the ray lands on z = period
      const TraceResult r = traceRay(slab, settings(h), Ray{{r0, 0, 0}, {0, 0, 1}, 0});
      ASSERT_EQ(r.status, RayStatus::Exited);
      const double err = std::fabs(r.ray.r.x - r0) / r0;
      std::cout << "[R2] h=" << h << " r0=" << r0 << " period " << period
                << " |x(period) - r0|/r0 = " << err << "\n";
      EXPECT_NEAR(r.ray.r.z, period, 1e-12);
      EXPECT_LT(err, h > 5e-3 ? 1e-9 : 1e-12);
    }
  // Helix: T_y0 = n0 a r0, T_z = n0 sqrt(1 - 2 a^2 r0^2): |r_perp| stays r0.
  const double r0 = 0.2, n0 = m.n0, a = m.a;
  const double n = n0 * std::sqrt(1 - a * a * r0 * r0);
  const Vec3 w = normalize({0, n0 * a * r0 / n, n0 * std::sqrt(1 - 2 * a * a * r0 * r0) / n});
  double worst = 0;
  march(m, settings(1e-3), Ray{{r0, 0, 0}, w, 0}, 5000, [&](const Ray&, const Ray& b) {
    worst = std::max(worst, std::fabs(std::hypot(b.r.x, b.r.y) - r0));
  });
  std::cout << "[R2] helix max ||r_perp| - r0| = " << worst << "\n";
  EXPECT_LT(worst / r0, 1e-12);
}

TEST(Rays, R3_SechSlabRefocus) {
  SechSlabMedium m; // n0 = 1.5, alpha = 3
  m.box.hi.x = kPi / m.alpha;
  const double ymaxRef[3] = {0.058475, 0.183102, 0.336894};
  int q = 0;
  for (double theta : {10.0, 30.0, 50.0}) {
    double ymax = 0;
    const TraceResult r = march(
        m, settings(1e-3), Ray{{0, 0, 0}, {std::cos(theta * kDeg), std::sin(theta * kDeg), 0}, 0},
        100000, [&](const Ray&, const Ray& b) { ymax = std::max(ymax, b.r.y); });
    ASSERT_EQ(r.status, RayStatus::Exited);
    std::cout << "[R3] theta=" << theta << " |y(pi/alpha)| = " << std::fabs(r.ray.r.y) << " y_max "
              << ymax << " (exact " << std::asinh(std::tan(theta * kDeg)) / m.alpha << ")\n";
    EXPECT_NEAR(r.ray.r.x, kPi / m.alpha, 1e-12);
    EXPECT_LT(std::fabs(r.ray.r.y), 1e-9);
    EXPECT_NEAR(ymax, ymaxRef[q++], 2e-6); // polyline maximum, within h^2 of the apex
  }
}

// The same Luneburg lens without its declared rim: steps straddle the kink.
struct LuneburgWithoutRim {
  LuneburgMedium lens;
  MediumSample sample(const Vec3& p) const { return lens.sample(p); }
  Box bounds() const { return lens.bounds(); }
  double ambientIndex() const { return 1.0; }
};

template <class M> double luneburgFocusDistance(const M& m, double h, double b) {
  double dmin = 1e9;
  const Vec3 focus{1, 0, 0};
  march(m, settings(h), Ray{{-2, b, 0}, {1, 0, 0}, 0}, 1000000, [&](const Ray& a, const Ray& c) {
    dmin = std::min(dmin, segmentDistance(a.r, c.r, focus));
  });
  return dmin;
}

TEST(Rays, R4_LuneburgRimFocus) {
  const LuneburgMedium m; // R = 1
  for (double b : {0.1, 0.5, 0.9}) {
    double coarse = 0, fine = 0, kinkCoarse = 0, kinkFine = 0;
    for (double h : {1e-2, 1e-3}) {
      const double d = luneburgFocusDistance(m, h, b);
      const double k = luneburgFocusDistance(LuneburgWithoutRim{m}, h, b);
      std::cout << "[R4] h=" << h << " b=" << b << " distance to rim focus " << d
                << " (landing on the rim), " << k << " (straddling it)\n";
      EXPECT_LT(d, 0.1 * h);
      (h > 5e-3 ? coarse : fine) = d;
      (h > 5e-3 ? kinkCoarse : kinkFine) = k;
    }
    // Landing on the rim restores RK4's order; straddling it is first order.
    EXPECT_LT(coarse, 1e-9);
    EXPECT_LT(fine, 5e-12);
    const double kinkOrder = std::log10(kinkCoarse / kinkFine);
    std::cout << "[R4] b=" << b << " order without rim landing " << kinkOrder << "\n";
    EXPECT_GT(kinkOrder, 0.7);
    EXPECT_LT(kinkOrder, 1.6);
  }
}

TEST(Rays, R5_FishEyeImagingAndInvariant) {
  MaxwellFishEyeMedium m; // n0 = 2, R = 1
  const Vec3 source{0.5, 0, 0}, image{-2, 0, 0};
  for (double h : {1e-2, 1e-3})
    for (double angle : {30.0, 80.0, 140.0}) {
      const Ray start{source, {std::cos(angle * kDeg), std::sin(angle * kDeg), 0}, 0};
      const Vec3 L0 = m.sample(source).n * cross(source, start.w);
      double dmin = 1e9, inv = 0;
      bool near = false;
      march(m, settings(h), start, 200000, [&](const Ray& a, const Ray& c) {
        const double d = segmentDistance(a.r, c.r, image);
        dmin = std::min(dmin, d);
        if (d < 0.1) near = true;
        inv = std::max(inv, length(m.sample(c.r).n * cross(c.r, c.w) - L0));
      });
      std::cout << "[R5] h=" << h << " angle=" << angle << " distance to image " << dmin
                << " max |dL| " << inv << "\n";
      EXPECT_TRUE(near);
      EXPECT_LT(dmin, h > 5e-3 ? 1e-5 : 1e-7);
      if (h < 5e-3) {
        EXPECT_LT(inv, 1e-12);
      }
    }
}

TEST(Rays, R6_EatonRetroReflection) {
  EatonMedium m; // R = 1
  for (double b : {0.3, 0.6, 0.9}) {
    const TraceResult r = traceRay(m, settings(1e-4), Ray{{-2, b, 0}, {1, 0, 0}, 0});
    ASSERT_EQ(r.status, RayStatus::Exited);
    const double dirErr = length(r.ray.w - Vec3{-1, 0, 0});
    std::cout << "[R6] b=" << b << " exit direction error " << dirErr << " exit y " << r.ray.r.y
              << "\n";
    EXPECT_LT(dirErr, 1e-4);  // docs/numerics.md R6
    EXPECT_LT(dirErr, 1e-10); // what landing on the rim achieves
    EXPECT_NEAR(r.ray.r.x, -1.0, 1e-12);
    EXPECT_NEAR(r.ray.r.y, -b, 1e-8);
  }
}

// The method paper's verification (section 4): a sigmoid step at normal incidence.
TEST(Rays, R7_SigmoidNormalIncidence) {
  SigmoidStepMedium m; // 1.5 -> 1.0 at x = 0.4, k = 5000
  for (double y0 : {-0.6, 0.0, 0.6}) {
    const Ray start{{0.26, y0, 0}, {1, 0, 0}, 0};
    const TraceResult unit = traceRay(m, settings(0.01, 40), start);
    EXPECT_EQ(unit.status, RayStatus::StepLimit);
    EXPECT_NEAR(unit.ray.r.x, 0.66, 1e-12);
    EXPECT_LT(length(unit.ray.w - Vec3{1, 0, 0}), 1e-14);
    // The classic optical-vector form reverses at the step.
    const TraceResult euler = traceRay(m, settings(0.01, 40, RaySystem::OpticalVector), start);
    EXPECT_EQ(euler.status, RayStatus::Reversed);
    TraceSettings free = settings(0.01, 40, RaySystem::OpticalVector);
    free.stopOnReversal = false;
    const TraceResult walked = traceRay(m, free, start);
    std::cout << "[R7] y0=" << y0 << " unit x=" << unit.ray.r.x << " w=(" << unit.ray.w.x << ","
              << unit.ray.w.y << "); optical-vector x=" << walked.ray.r.x
              << " w_x=" << walked.ray.w.x << "\n";
    EXPECT_LT(walked.ray.w.x, 0.5);
    EXPECT_LT(walked.ray.r.x, 0.66 - 0.1);
  }
}

TEST(Rays, R8_SigmoidOblique) {
  SigmoidStepMedium m;
  m.box = {{0, -2, -1}, {1, 2, 1}};
  for (double h : {1e-4, 1e-5})
    for (double theta : {30.0, 45.0}) {
      const Ray start{{0.26, -0.5, 0}, {std::cos(theta * kDeg), std::sin(theta * kDeg), 0}, 0};
      const TraceResult r = traceRay(m, settings(h), start);
      ASSERT_EQ(r.status, RayStatus::Exited);
      const double out = std::atan2(r.ray.w.y, r.ray.w.x) / kDeg;
      const double expected = theta == 30.0 ? std::asin(1.5 * std::sin(30 * kDeg)) / kDeg : 135.0;
      std::cout << "[R8] h=" << h << " theta=" << theta << " exit " << out << " deg (expected "
                << expected << ")\n";
      EXPECT_NEAR(out, expected, 1e-3);
      if (theta == 45.0) {
        EXPECT_NEAR(r.ray.r.x, 0.0, 1e-12); // reflected back out
      }
    }
}

TEST(Rays, R9_VectorSnellAndTilted) {
  const double n1 = 1.5, n2 = 1.0;
  for (double tilt : {0.0, 17.0})
    for (double theta : {30.0, 41.0, 42.0, 60.0}) {
      const Vec3 N{std::cos(tilt * kDeg), std::sin(tilt * kDeg), 0}; // from n1 towards n2
      const Vec3 T{-N.y, N.x, 0};
      const Vec3 w = std::cos(theta * kDeg) * N + std::sin(theta * kDeg) * T;
      Vec3 out;
      const bool transmitted = refract(w, -N, n1, n2, out);
      const double sint = n1 / n2 * std::sin(theta * kDeg);
      EXPECT_EQ(transmitted, sint <= 1.0);
      const Vec3 expected = transmitted ? std::sqrt(1 - sint * sint) * N + sint * T
                                        : -std::cos(theta * kDeg) * N + std::sin(theta * kDeg) * T;
      EXPECT_LT(length(out - expected), 1e-12) << "tilt " << tilt << " theta " << theta;
      EXPECT_NEAR(length(out), 1.0, 1e-14);

      // The same through a smooth tilted interface, traced with h = 0.5 / k.
      SigmoidStepMedium m;
      m.normal = N;
      m.box = {{-1, -1, -1}, {2, 2, 1}};
      const TraceResult r = traceRay(m, settings(1e-4), Ray{0.26 * N, w, 0});
      ASSERT_EQ(r.status, RayStatus::Exited);
      const double angle = std::acos(std::min(1.0, dot(r.ray.w, expected))) / kDeg;
      std::cout << "[R9] tilt=" << tilt << " theta=" << theta
                << (transmitted ? " transmitted" : " TIR") << " traced vs Snell " << angle
                << " deg\n";
      EXPECT_LT(angle, 1e-4);
    }
}

TEST(Rays, R10_SphericalSurfaceAxisCrossing) {
  const double R = 0.1, n2 = 1.5;
  const Vec3 centre{0, 0, R}; // vertex at the origin, convex towards the beam
  for (double rel : {1e-4, 0.1, 0.5, 0.9}) {
    const double h = rel * R;
    const Vec3 p{0, h, -1}, d{0, 0, 1};
    double t;
    ASSERT_TRUE(intersectSphere(centre, R, p, d, t));
    const Vec3 hit = p + t * d;
    Vec3 wt;
    ASSERT_TRUE(refract(d, (hit - centre) * (1.0 / R), 1.0, n2, wt));
    const double zCross = hit.z - hit.y * wt.z / wt.y;
    const double ti = std::asin(h / R), tt = std::asin(std::sin(ti) / n2);
    const double expected = R + R * std::sin(tt) / std::sin(ti - tt);
    std::cout << "[R10] h/R=" << rel << " axis crossing " << zCross << " expected " << expected
              << "\n";
    EXPECT_NEAR(zCross / expected, 1.0, 1e-10);
    if (rel < 1e-3) {
      EXPECT_NEAR(zCross / (3 * R), 1.0, 1e-6); // paraxial n2 R / (n2 - n1)
    }
  }
}

// T1: BFEC raises forward Euler to order 2 and leaves RK4 at order 4.
TEST(Rays, T1_BfecOrders) {
  const int Ns[] = {40, 80, 160, 320};
  double eEuler[4], eEulerB[4], eRk[4], eRkB[4];
  for (int i = 0; i < 4; ++i) {
    eEuler[i] =
        linearGradientError(RaySystem::UnitDirection, StepScheme::ForwardEuler, false, Ns[i]);
    eEulerB[i] =
        linearGradientError(RaySystem::UnitDirection, StepScheme::ForwardEuler, true, Ns[i]);
    eRk[i] = linearGradientError(RaySystem::UnitDirection, StepScheme::RK4, false, Ns[i]);
    eRkB[i] = linearGradientError(RaySystem::UnitDirection, StepScheme::RK4, true, Ns[i]);
  }
  for (int i = 1; i < 4; ++i) {
    const double pE = std::log2(eEuler[i - 1] / eEuler[i]),
                 pEB = std::log2(eEulerB[i - 1] / eEulerB[i]), pR = std::log2(eRk[i - 1] / eRk[i]),
                 pRB = std::log2(eRkB[i - 1] / eRkB[i]);
    std::cout << "[T1] N=" << Ns[i] << " Euler " << eEuler[i] << " (order " << pE
              << "), Euler+BFEC " << eEulerB[i] << " (" << pEB << "), RK4 " << eRk[i] << " (" << pR
              << "), RK4+BFEC " << eRkB[i] << " (" << pRB << ")\n";
    EXPECT_NEAR(pE, 1.0, 0.1);
    EXPECT_GE(pEB, 1.9);
    EXPECT_LE(pEB, 2.1);
    EXPECT_GE(pRB, 3.8);
    EXPECT_LE(pRB, 4.2);
  }
  EXPECT_LT(std::fabs(eRkB[3] / eRk[3] - 1.0), 0.1);
}

// Adaptive steps: the sigmoid interface is found and resolved from a coarse
// first step, with a fraction of the fixed-step work at the same accuracy.
TEST(Rays, AdaptiveStepsResolveTheInterface) {
  SigmoidStepMedium m;
  m.box = {{0, -2, -1}, {1, 2, 1}};
  const Ray start{{0.26, -0.5, 0}, {std::cos(30 * kDeg), std::sin(30 * kDeg), 0}, 0};
  const double expected = std::asin(1.5 * std::sin(30 * kDeg)) / kDeg;
  const TraceResult fixed = traceRay(m, settings(1e-4), start);
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    TraceSettings ts = settings(0.01);
    ts.tolerance = tol;
    const TraceResult r = traceRay(m, ts, start);
    ASSERT_EQ(r.status, RayStatus::Exited);
    const double angle = std::atan2(r.ray.w.y, r.ray.w.x) / kDeg;
    std::cout << "[adaptive] tolerance " << tol << " rad: exit angle error "
              << std::fabs(angle - expected) << " deg in " << r.steps << " steps (fixed h = 1e-4: "
              << std::fabs(std::atan2(fixed.ray.w.y, fixed.ray.w.x) / kDeg - expected) << " deg in "
              << fixed.steps << ")\n";
    EXPECT_LT(std::fabs(angle - expected) * kDeg, std::max(100 * tol, 1e-8));
    if (tol >= 1e-8) {
      EXPECT_LT(r.steps * 4, fixed.steps); // rejected steps included
    }
  }
  TraceSettings bad = settings(0.01);
  bad.tolerance = 1e-6;
  bad.bfec = true;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(Rays, AdaptiveStepsOnSmoothPaths) {
  RadialGrinMedium m; // Selfoc period, as R2
  const double r0 = 0.35, period = 2 * kPi * std::sqrt(1 - m.a * m.a * r0 * r0) / m.a;
  m.box.lo.z = 0;
  m.box.hi.z = period;
  double previous = 1;
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    TraceSettings ts = settings(0.1);
    ts.tolerance = tol;
    const TraceResult r = traceRay(m, ts, Ray{{r0, 0, 0}, {0, 0, 1}, 0});
    ASSERT_EQ(r.status, RayStatus::Exited);
    const double err = std::fabs(r.ray.r.x - r0) / r0;
    std::cout << "[adaptive] Selfoc period, tolerance " << tol << ": |x - r0|/r0 = " << err
              << " in " << r.steps << " steps\n";
    EXPECT_LT(err, previous);
    EXPECT_LT(err, 100 * tol);
    previous = err;
  }
}
