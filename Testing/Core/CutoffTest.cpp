// Cutoff types (Cutoff.h): names, checks, transmission in [0, 1], each shape's
// exact passing fraction against a brute-force sum over the source image, the
// sampled model's beam share, and resolution once before tracing.
#include "schlieren/optics/Optics.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

using namespace schlieren;
using schlieren::testing::errorOf;
using schlieren::testing::expectMentions;
using schlieren::testing::triangleMean;

namespace {

using schlieren::kPi;

SchlierenSetup bench(CutoffShape shape, SourceShape source, double angleDeg = 30) {
  SchlierenSetup s;
  s.cutoff.shape = shape;
  s.cutoff.angle = angleDeg * kPi / 180;
  s.cutoff.blockedFraction = 0.3;
  s.cutoff.outerDiameter = 1.1e-3;
  s.cutoff.innerDiameter = 0.4e-3;
  s.source.shape = source;
  s.source.size = 1e-3;
  return s;
}

const CutoffShape kShapes[] = {CutoffShape::None, CutoffShape::KnifeEdge, CutoffShape::CircularStop,
                               CutoffShape::AnnularStop};

// Mean transmission over a fine midpoint grid of the source image centred at
// `shift`: n cells across the slit (10 n along it) or across the circle's box.
double bruteShare(const ResolvedCutoff& c, const Point2& shift, int n) {
  const SourceImage& s = c.source();
  double sum = 0;
  long count = 0;
  if (s.shape == SourceShape::Circle) {
    const double rho = 0.5 * s.size;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = -rho + (i + 0.5) * s.size / n, y = -rho + (j + 0.5) * s.size / n;
        if (x * x + y * y > rho * rho) continue;
        sum += c.transmission({shift.u + x, shift.v + y});
        ++count;
      }
    return sum / double(count);
  }
  const int m = 10 * n;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) {
      const double a = ((i + 0.5) / m - 0.5) * s.length, b = ((j + 0.5) / n - 0.5) * s.size;
      sum += c.transmission({shift.u + a * s.frame.along.u + b * s.frame.normal.u,
                             shift.v + a * s.frame.along.v + b * s.frame.normal.v});
      ++count;
    }
  return sum / double(count);
}

} // namespace

TEST(Cutoff, NamesByEnumValue) {
  ASSERT_EQ(kCutoffShapeCount, 6);
  const char* gui[] = {"None",         "Knife Edge",    "Circular Stop",
                       "Annular Stop", "Graded Filter", "Colour Wheel"};
  for (int k = 0; k < kCutoffShapeCount; ++k) {
    EXPECT_STREQ(cutoffName(k), gui[k]);
    EXPECT_STREQ(cutoffName(static_cast<CutoffShape>(k)), gui[k]);
  }
  EXPECT_STREQ(cutoffName(-1), "unknown");
  EXPECT_STREQ(cutoffName(kCutoffShapeCount), "unknown");
}

TEST(Cutoff, ChecksNamePropertyRangeAndValue) {
  Cutoff c;
  c.blockedFraction = 1.5;
  expectMentions(errorOf([&] { c.validate(); }), {"Cutoff", "cutoff", "[0, 1]", "1.5"});
  c.blockedFraction = std::nan("");
  expectMentions(errorOf([&] { c.validate(); }), {"Cutoff", "[0, 1]", "nan"});
  c.blockedFraction = 0.5;
  c.angle = INFINITY;
  expectMentions(errorOf([&] { c.validate(); }), {"KnifeEdgeAngle", "finite", "inf"});
  c.angle = 0;
  c.shape = static_cast<CutoffShape>(7);
  expectMentions(errorOf([&] { c.validate(); }),
                 {"CutoffShape", "0 None", "3 Annular Stop", "got 7"});
  c.shape = CutoffShape::CircularStop;
  c.outerDiameter = 0;
  expectMentions(errorOf([&] { c.validate(); }), {"StopDiameter", "> 0", "got 0 m"});
  c.shape = CutoffShape::AnnularStop;
  c.outerDiameter = 2e-3;
  c.innerDiameter = 3e-3;
  expectMentions(errorOf([&] { c.validate(); }),
                 {"StopInnerDiameter", "annular stop", "outer diameter > inner diameter", "0.002",
                  "got 0.003 m"});
  c.innerDiameter = -1e-3;
  expectMentions(errorOf([&] { c.validate(); }), {"StopInnerDiameter", "got -0.001 m"});
  // Each shape checks only its own properties.
  c = Cutoff{};
  c.shape = CutoffShape::None;
  c.blockedFraction = 2;
  c.outerDiameter = -1;
  EXPECT_EQ(errorOf([&] { c.validate(); }), "");
  c.shape = CutoffShape::KnifeEdge;
  c.blockedFraction = 1;
  EXPECT_EQ(errorOf([&] { c.validate(); }), "");
  // Resolution checks too.
  c.blockedFraction = -0.1;
  SchlierenSetup s;
  s.cutoff = c;
  EXPECT_THROW(resolveCutoff(s), InvalidInput);
}

TEST(Cutoff, ResolvedOnceIntoTheShapesType) {
  for (SourceShape src : {SourceShape::Slit, SourceShape::Circle})
    for (CutoffShape shape : kShapes) {
      SchlierenSetup s = bench(shape, src);
      const ResolvedCutoff r = resolveCutoff(s);
      EXPECT_EQ(r.shape(), shape);
      const CutoffShape typeShape =
          r.visit([](const auto& t) { return std::decay_t<decltype(t)>::kShape; });
      EXPECT_EQ(typeShape, shape);
      EXPECT_EQ(r.acrossOnly(), shape == CutoffShape::KnifeEdge);
      // The resolved cutoff holds its own copy: later edits do not reach it.
      const double before = r.passing({2e-4, -1e-4});
      s.cutoff.blockedFraction = 0.9;
      s.cutoff.outerDiameter = s.cutoff.innerDiameter = 5e-3;
      EXPECT_EQ(r.passing({2e-4, -1e-4}), before);
    }
  // The knife edge's offset is solved at resolution: it covers blockedFraction
  // of the undisturbed image, for both sources.
  for (SourceShape src : {SourceShape::Slit, SourceShape::Circle}) {
    const SchlierenSetup s = bench(CutoffShape::KnifeEdge, src);
    const ResolvedCutoff r = resolveCutoff(s);
    const double offset = r.visit([](const auto& t) -> double {
      if constexpr (std::is_same_v<std::decay_t<decltype(t)>, cutoffs::KnifeEdge>)
        return t.offset();
      else
        return NAN;
    });
    EXPECT_TRUE(offset < 0); // 30 % covered: the edge sits below the centre
    EXPECT_NEAR(r.passing({0, 0}), 0.7, 1e-12);
    EXPECT_NEAR(transmittedFraction(s, {0, 0}), r.passing({0, 0}), 0.0);
  }
}

TEST(Cutoff, KnifeEdgeCoversTheSideTowardsMinusNormal) {
  // Angle 0 blocks from -v; 90 degrees (normal -u) blocks from +u.
  SchlierenSetup s = bench(CutoffShape::KnifeEdge, SourceShape::Slit, 0);
  s.cutoff.blockedFraction = 0.5;
  ResolvedCutoff r = resolveCutoff(s);
  EXPECT_EQ(r.transmission({0, 1e-4}), 1.0);
  EXPECT_EQ(r.transmission({0, -1e-4}), 0.0);
  EXPECT_EQ(r.passing({0, 1e-3}), 1.0); // image shifted wholly to the open side
  EXPECT_EQ(r.passing({0, -1e-3}), 0.0);
  s.cutoff.angle = 0.5 * kPi;
  r = resolveCutoff(s);
  EXPECT_EQ(r.transmission({-1e-4, 0}), 1.0);
  EXPECT_EQ(r.transmission({1e-4, 0}), 0.0);
}

TEST(Cutoff, TransmissionIsAShareInZeroToOne) {
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-2e-3, 2e-3);
  for (CutoffShape shape : kShapes) {
    const ResolvedCutoff r = resolveCutoff(bench(shape, SourceShape::Circle));
    int open = 0, shut = 0;
    for (int k = 0; k < 2000; ++k) {
      const double t = r.transmission({u(gen), u(gen)});
      EXPECT_TRUE(t >= 0.0 && t <= 1.0) << cutoffName(shape) << ": " << t;
      open += t == 1.0;
      shut += t == 0.0;
    }
    EXPECT_GT(open, 0) << cutoffName(shape);
    if (shape != CutoffShape::None) {
      EXPECT_GT(shut, 0) << cutoffName(shape);
    }
  }
}

TEST(Cutoff, PassingFractionMatchesBruteForceOverTheSourceImage) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1.2e-3, 1.2e-3);
  for (SourceShape src : {SourceShape::Slit, SourceShape::Circle})
    for (CutoffShape shape : kShapes)
      for (double angle : {0.0, 30.0, 200.0}) {
        const ResolvedCutoff r = resolveCutoff(bench(shape, src, angle));
        double worst = 0;
        for (int k = 0; k < 12; ++k) {
          // The slit is 10 sizes long: shift it further along the edge too.
          const Point2 shift{u(gen) * (src == SourceShape::Slit ? 4 : 1), u(gen)};
          const double exact = r.passing(shift), brute = bruteShare(r, shift, 400);
          EXPECT_TRUE(exact >= 0.0 && exact <= 1.0);
          worst = std::max(worst, std::fabs(exact - brute));
        }
        std::cout << "[cutoff] " << cutoffName(shape)
                  << (src == SourceShape::Slit ? ", slit" : ", circle") << ", " << angle
                  << " deg: max |exact - brute force| " << worst << "\n";
        EXPECT_LT(worst, 2e-3) << cutoffName(shape); // midpoint rule: 0.5 / 400 at an edge
      }
}

// The sampled model: the knife edge's closed form and the stops' 15-point share
// against a brute-force sum over the triangle; the method paper's rule.
TEST(Cutoff, BeamShareMatchesBruteForceOverTheTriangle) {
  std::mt19937 gen(9);
  std::uniform_real_distribution<double> u(-8e-4, 8e-4);
  auto brute = [](const ResolvedCutoff& r, const Point2& a, const Point2& b, const Point2& c) {
    return triangleMean(300, [&](double wa, double wb, double wc) {
      return r.transmission({wa * a.u + wb * b.u + wc * c.u, wa * a.v + wb * b.v + wc * c.v});
    });
  };
  for (CutoffShape shape : kShapes) {
    const ResolvedCutoff r = resolveCutoff(bench(shape, SourceShape::Slit));
    double worst = 0;
    for (int k = 0; k < 40; ++k) {
      const Point2 a{u(gen), u(gen)}, b{u(gen), u(gen)}, c{u(gen), u(gen)};
      const double share = r.beam(a, b, c);
      EXPECT_TRUE(share >= 0.0 && share <= 1.0);
      worst = std::max(worst, std::fabs(share - brute(r, a, b, c)));
      const double rule = r.visit([&](const auto& t) { return beamShare(t, a, b, c, true); });
      const double least = std::min({r.transmission(a), r.transmission(b), r.transmission(c)});
      EXPECT_EQ(rule, least);
    }
    std::cout << "[cutoff] " << cutoffName(shape) << " beam share: max |share - brute force| "
              << worst << "\n";
    // Exact for the knife edge; the stops' 15 points resolve a straddled edge coarsely.
    EXPECT_LT(worst, shape == CutoffShape::KnifeEdge || shape == CutoffShape::None ? 1e-2 : 0.2);
  }
}

TEST(Cutoff, SlitSamplesInRowsOnlyForAnEdge) {
  for (CutoffShape shape : kShapes) {
    SchlierenSetup s = bench(shape, SourceShape::Slit);
    s.source.samples = 100;
    const ResolvedCutoff r = resolveCutoff(s);
    const std::vector<Point2> pts = sourceSamples(s.source, r);
    double along = 0;
    for (const Point2& p : pts)
      along = std::max(along, std::fabs(r.source().frame.alongEdge(p)));
    if (shape == CutoffShape::KnifeEdge) {
      EXPECT_EQ(pts.size(), 100u);
      EXPECT_LT(along, 1e-15);
    } else {
      EXPECT_GT(along, 0.3 * s.source.slitLength());
    }
  }
}
