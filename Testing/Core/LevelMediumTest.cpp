// Nested levels of refinement as one medium (LevelMedium.h): the line solve
// interpolates and is exact for cubics, a cubic is reproduced across every
// level, n and grad n are C2 and C1 across the blend band (a step blend is
// told apart), and bumps on 2 and 3 levels render as on the finest grid.
#include "schlieren/medium/LevelMedium.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/render/RenderLevels.h"

#include "LevelFields.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

using namespace schlieren;
using schlieren::testing::BoxSpec;
using schlieren::testing::levelsOf;

namespace {

constexpr double kAmbient = 1.0003;

TEST(LevelMedium, LineSolveInterpolatesAndIsExactForCubics) {
  for (long n : {4L, 5L, 6L, 11L}) {
    std::vector<double> f(static_cast<std::size_t>(n)), c(static_cast<std::size_t>(n + 4));
    for (long i = 0; i < n; ++i)
      f[std::size_t(i)] = std::sin(1.3 * double(i)) + 0.1 * double(i * i);
    exactCubicCoefficients(f.data(), n, c.data());
    for (long i = 0; i < n; ++i) // a knot's value: (c[i - 1] + 4 c[i] + c[i + 1]) / 6
      EXPECT_NEAR((c[std::size_t(i + 1)] + 4 * c[std::size_t(i + 2)] + c[std::size_t(i + 3)]) / 6,
                  f[std::size_t(i)], 1e-12)
          << n << " " << i;
    // A cubic's coefficients are p - p'' / 6 on every knot, the pads included.
    const auto p = [](double x) { return 0.3 - 0.2 * x + 0.05 * x * x - 0.01 * x * x * x; };
    const auto p2 = [](double x) { return 0.1 - 0.06 * x; };
    for (long i = 0; i < n; ++i)
      f[std::size_t(i)] = p(double(i));
    exactCubicCoefficients(f.data(), n, c.data());
    for (long k = -2; k <= n + 1; ++k)
      EXPECT_NEAR(c[std::size_t(k + 2)], p(double(k)) - p2(double(k)) / 6, 1e-12) << n << " " << k;
  }
}

// Mirrored and linear ends interpolate as well: a mirrored end's pads mirror
// the coefficients about the face (c[-1] = c[0], c[-2] = c[1]), a linear
// end's continue them as a line (and a line's samples are reproduced to the
// end), on either end or both, beside any other end.
TEST(LevelMedium, LineSolveWithMirroredAndLinearEnds) {
  const LineEnd exact = LineEnd::ExactCubic, mirror = LineEnd::MirrorHalfSample,
                line = LineEnd::Linear;
  const std::pair<LineEnd, LineEnd> ends[] = {{mirror, exact}, {exact, mirror}, {mirror, mirror},
                                              {line, exact},   {exact, line},   {line, line},
                                              {line, mirror},  {mirror, line}};
  for (long n : {4L, 5L, 6L, 11L})
    for (const auto& [lo, hi] : ends) {
      std::vector<double> f(static_cast<std::size_t>(n)), c(static_cast<std::size_t>(n + 4));
      for (long i = 0; i < n; ++i)
        f[std::size_t(i)] = std::sin(1.3 * double(i)) + 0.1 * double(i * i);
      exactCubicCoefficients(f.data(), n, c.data(), lo, hi);
      const auto at = [&](long k) { return c[std::size_t(k + 2)]; };
      for (long i = 0; i < n; ++i)
        EXPECT_NEAR((at(i - 1) + 4 * at(i) + at(i + 1)) / 6, f[std::size_t(i)], 1e-12) << n << i;
      if (lo == mirror) {
        EXPECT_EQ(at(-1), at(0));
        EXPECT_EQ(at(-2), at(1));
      }
      if (hi == mirror) {
        EXPECT_EQ(at(n), at(n - 1));
        EXPECT_EQ(at(n + 1), at(n - 2));
      }
      if (lo == line) {
        EXPECT_EQ(at(0), f[0]);
        EXPECT_NEAR(at(-1) - 2 * at(0) + at(1), 0, 1e-12);
        EXPECT_NEAR(at(-2) - 2 * at(-1) + at(0), 0, 1e-12);
      }
      if (hi == line) {
        EXPECT_EQ(at(n - 1), f[std::size_t(n - 1)]);
        EXPECT_NEAR(at(n) - 2 * at(n - 1) + at(n - 2), 0, 1e-12);
        EXPECT_NEAR(at(n + 1) - 2 * at(n) + at(n - 1), 0, 1e-12);
      }
      if (lo != mirror && hi != mirror) { // a line's coefficients are the line, pads too
        for (long i = 0; i < n; ++i)
          f[std::size_t(i)] = 0.4 - 0.3 * double(i);
        exactCubicCoefficients(f.data(), n, c.data(), lo, hi);
        for (long q = -2; q <= n + 1; ++q)
          EXPECT_NEAR(at(q), 0.4 - 0.3 * double(q), 1e-12) << n << " " << q;
      }
    }
}

// A piece of a line, cut kLevelCoefficientCells samples past the knots it
// looks up (its cut closed as any end), gives the whole line's coefficients
// there to the bit, beside every kind of end; and so do a volume's pieces,
// cut along every axis (the levels traced in pieces rely on it).
TEST(LevelMedium, PieceOfALineHasTheWholeLinesCoefficients) {
  // Random lines: the recursive solve's rounding differs in a few of them
  // this far from the cut (about 1 line in 80).
  const LineEnd ends[] = {LineEnd::ExactCubic, LineEnd::MirrorHalfSample, LineEnd::Linear};
  const long n = 100, cut = kLevelCoefficientCells;
  std::mt19937_64 random(7);
  std::vector<double> f(static_cast<std::size_t>(n)), whole(std::size_t(n + 4));
  std::size_t compared = 0;
  for (int line = 0; line < 1800; ++line) {
    for (double& v : f)
      v = 1e-4 * (double(random() >> 11) * 0x1p-53 - 0.5);
    const LineEnd lo = ends[line % 3], hi = ends[(line / 3) % 3],
                  atCut = line % 2 ? LineEnd::ExactCubic : LineEnd::MirrorHalfSample;
    exactCubicCoefficients(f.data(), n, whole.data(), lo, hi);
    // [0, 70) keeps the low end: knots -2 .. 70 - cut - 1 are the whole's.
    std::vector<double> part(std::size_t(70 + 4));
    exactCubicCoefficients(f.data(), 70, part.data(), lo, atCut);
    for (long k = -2; k < 70 - cut; ++k, ++compared)
      ASSERT_EQ(part[std::size_t(k + 2)], whole[std::size_t(k + 2)]) << line << " " << k;
    // [30, 100) keeps the high end.
    exactCubicCoefficients(f.data() + 30, 70, part.data(), atCut, hi);
    for (long k = cut; k <= 71; ++k, ++compared)
      ASSERT_EQ(part[std::size_t(k + 2)], whole[std::size_t(k + 30 + 2)]) << line << " " << k;
  }
  EXPECT_EQ(compared, 1800u * (70 - cut + 2 + 72 - cut));
  // A volume cut along every axis.
  const std::array<long, 3> dims{90, 80, 76}, lo{12, 0, 5}, hi{90, 79, 70};
  std::vector<double> v(std::size_t(dims[0] * dims[1] * dims[2]));
  for (std::size_t q = 0; q < v.size(); ++q)
    v[q] = std::sin(0.61 * double(q)) * 1e-4;
  const std::array<LineEnd, 3> face{LineEnd::MirrorHalfSample, LineEnd::ExactCubic,
                                    LineEnd::Linear};
  const std::vector<double> all = exactCubicVolume(v, dims, face, face);
  std::array<long, 3> pd;
  std::array<LineEnd, 3> plo = face, phi = face;
  for (int a = 0; a < 3; ++a) {
    pd[std::size_t(a)] = hi[std::size_t(a)] - lo[std::size_t(a)];
    if (lo[std::size_t(a)] > 0) plo[std::size_t(a)] = LineEnd::ExactCubic;
    if (hi[std::size_t(a)] < dims[std::size_t(a)]) phi[std::size_t(a)] = LineEnd::ExactCubic;
  }
  std::vector<double> pv(std::size_t(pd[0] * pd[1] * pd[2]));
  for (long k = 0; k < pd[2]; ++k)
    for (long j = 0; j < pd[1]; ++j)
      for (long i = 0; i < pd[0]; ++i)
        pv[std::size_t((k * pd[1] + j) * pd[0] + i)] =
            v[std::size_t(((k + lo[2]) * dims[1] + j + lo[1]) * dims[0] + i + lo[0])];
  const std::vector<double> piece = exactCubicVolume(pv, pd, plo, phi);
  // Knots of the piece at least `cut` from a cut, in the whole's index.
  std::array<long, 3> k0, k1;
  for (int a = 0; a < 3; ++a) {
    k0[std::size_t(a)] = lo[std::size_t(a)] > 0 ? lo[std::size_t(a)] + cut : -2;
    k1[std::size_t(a)] = hi[std::size_t(a)] < dims[std::size_t(a)] ? hi[std::size_t(a)] - cut
                                                                   : dims[std::size_t(a)] + 2;
  }
  std::size_t same = 0;
  for (long k = k0[2]; k < k1[2]; ++k)
    for (long j = k0[1]; j < k1[1]; ++j)
      for (long i = k0[0]; i < k1[0]; ++i) {
        const double w =
            all[std::size_t(((k + 2) * (dims[1] + 4) + j + 2) * (dims[0] + 4) + i + 2)];
        const double p = piece[std::size_t(
            ((k - lo[2] + 2) * (pd[1] + 4) + j - lo[1] + 2) * (pd[0] + 4) + i - lo[0] + 2)];
        ASSERT_EQ(p, w) << i << " " << j << " " << k;
        ++same;
      }
  EXPECT_GT(same, 1000u);
}

// 16^3 coarse cells over a unit cube; level 1 over x, y, z in 0.125 .. 0.875,
// level 2 over 0.1875 .. 0.8125 (with `split`, as two adjacent boxes).
LevelHierarchy threeLevels(const schlieren::testing::Field& f, bool split = false) {
  std::vector<BoxSpec> two{{{12, 12, 12}, {40, 40, 40}}};
  if (split) two = {{{12, 12, 12}, {17, 40, 40}}, {{29, 12, 12}, {23, 40, 40}}};
  return levelsOf(f, 1.0, 16, {{{{4, 4, 4}, {24, 24, 24}}}, two});
}

TEST(LevelMedium, ReproducesACubicAcrossLevels) {
  const auto n = [](double x, double y, double z) {
    return kAmbient + 1e-4 * (1 + x - 2 * y + 0.5 * z + x * y - z * z + x * x * x - y * y * z +
                              0.7 * x * y * z);
  };
  const auto grad = [](double x, double y, double z) {
    return Vec3{1e-4 * (1 + y + 3 * x * x + 0.7 * y * z), 1e-4 * (-2 + x - 2 * y * z + 0.7 * x * z),
                1e-4 * (0.5 - 2 * z - y * y + 0.7 * x * y)};
  };
  for (bool split : {false, true}) {
    // The faces closed as a cubic too, so that the cubic holds to them.
    LevelHierarchy h = threeLevels(n, split);
    h.faces = LineEnd::ExactCubic;
    const LevelMedium m(h, kAmbient);
    ASSERT_EQ(m.levelCount(), 3);
    double worstN = 0, worstG = 0;
    int blended = 0;
    for (int s = 0; s <= 400; ++s) {
      // A diagonal through all three levels and their bands, and past the faces.
      const double t = s / 400.0;
      const Vec3 p{t, 0.13 + 0.74 * t, 0.9 - 0.8 * t};
      const MediumSample got = m.sample(p);
      worstN = std::max(worstN, std::fabs(got.n - n(p.x, p.y, p.z)));
      worstG = std::max(worstG, length(got.grad - grad(p.x, p.y, p.z)));
      const double w1 = m.weight(1, p), w2 = m.weight(2, p);
      blended += (w1 > 0 && w1 < 1) || (w2 > 0 && w2 < 1);
    }
    EXPECT_GT(blended, 20) << "the line crosses the blend bands";
    // Float coefficients of a perturbation of 1e-4: n to 1e-11, grad to 1e-9 /m.
    EXPECT_LT(worstN, 1e-10) << split;
    EXPECT_LT(worstG, 1e-8) << split;
  }
}

// At the domain's faces the levels end as the uniform route's cell data do
// (mirrored), so one level is the uniform route's medium: n and grad n agree
// to float storage everywhere, within half a cell of the faces too. A narrow
// bump next to one face of a level of 5 cells (ParaView's AMR pulse source is
// such a level) then puts nothing on the far face, where closing the lines
// as cubics extrapolates the bump's coefficients into a gradient of the
// bump's own order there.
TEST(LevelMedium, FacesEndAsTheUniformRoutesCells) {
  const auto pulse = [](double x, double y, double z) {
    const double dx = x - 0.5, dy = y - 0.45, dz = z - 0.5;
    return kAmbient + 1e-4 * std::exp(-(dx * dx + dy * dy + dz * dz) / 0.01);
  };
  const int cells = 5;
  const LevelHierarchy one = levelsOf(pulse, 0.5, cells, {});
  LevelHierarchy asCubic = one;
  asCubic.faces = LineEnd::ExactCubic;
  const LevelMedium mirrored(one, kAmbient), cubic(asCubic, kAmbient);
  const UniformGrid grid = schlieren::testing::uniformCells(0.5, cells);
  const std::vector<double> values = schlieren::testing::uniformValues(pulse, grid);
  const SplineMedium<float> uniform(grid, values.data(), values.size(), kAmbient);
  double worstN = 0, worstG = 0, peakG = 0, farMirrored = 0, farCubic = 0;
  for (int s = 0; s <= 200; ++s)
    for (int r = 0; r <= 20; ++r) {
      const Vec3 p{0.5 * r / 20.0, 0.5 * s / 200.0, 0.45};
      const MediumSample a = mirrored.sample(p), b = uniform.sample(p), c = cubic.sample(p);
      worstN = std::max(worstN, std::fabs(a.n - b.n));
      worstG = std::max(worstG, length(a.grad - b.grad));
      peakG = std::max(peakG, length(b.grad));
      if (p.y < 0.05) { // the half cell at the far face
        farMirrored = std::max(farMirrored, length(a.grad));
        farCubic = std::max(farCubic, length(c.grad));
      }
    }
  EXPECT_GT(peakG, 1e-4); // the bump bends light
  EXPECT_LT(worstN, 1e-10);
  EXPECT_LT(worstG, 1e-6 * peakG) << worstG;
  std::cout << "[faces] n " << worstN << ", grad " << worstG << " of " << peakG
            << "; far face: mirrored " << farMirrored << ", cubic " << farCubic << "\n";
  EXPECT_LT(farMirrored, 0.05 * peakG) << farMirrored << " of " << peakG;
  EXPECT_GT(farCubic, 0.2 * peakG) << farCubic << " of " << peakG; // what the mirror avoids
}

TEST(LevelMedium, WeightsAreOneInsideZeroOutside) {
  const LevelMedium m(threeLevels([](double, double, double) { return kAmbient; }));
  EXPECT_EQ(m.weight(2, {0.5, 0.5, 0.5}), 1.0);
  EXPECT_EQ(m.weight(1, {0.5, 0.5, 0.5}), 1.0);
  EXPECT_EQ(m.weight(1, {0.1, 0.5, 0.5}), 0.0);
  EXPECT_EQ(m.weight(2, {0.1, 0.5, 0.5}), 0.0);
  // Level 2's data start at x = 0.1875; its weight rises over 3 of its cells
  // from half a cell outside them.
  const double h2 = 1.0 / 64;
  EXPECT_EQ(m.weight(2, {0.1875 - 0.51 * h2, 0.5, 0.5}), 0.0);
  EXPECT_GT(m.weight(2, {0.1875 - 0.49 * h2, 0.5, 0.5}), 0.0);
  EXPECT_NEAR(m.weight(2, {0.1875 + 1.0 * h2, 0.5, 0.5}), 0.5, 1e-12);
  EXPECT_LT(m.weight(2, {0.1875 + 2.49 * h2, 0.5, 0.5}), 1.0);
  EXPECT_EQ(m.weight(2, {0.1875 + 2.51 * h2, 0.5, 0.5}), 1.0);
}

// Largest |k-th difference| of v over the line, k = 2 or 3.
double largestDifference(const std::vector<double>& v, int order) {
  double worst = 0;
  for (std::size_t i = 0; i + 3 < v.size(); ++i) {
    const double d =
        order == 2 ? v[i] - 2 * v[i + 1] + v[i + 2] : v[i + 3] - 3 * v[i + 2] + 3 * v[i + 1] - v[i];
    worst = std::max(worst, std::fabs(d));
  }
  return worst;
}

// A bump narrower than two coarse cells on 2 levels: the coarse and fine
// splines differ by much across the band. Along x through the level
// boundary: third differences of n shrink as the step cubed (C2), second
// differences of dn/dx as its square (C1), and dn/dx is n's derivative.
struct Continuity {
  double nOrder, gOrder, gradError;
};
Continuity continuity(bool step) {
  const auto bump = [](double x, double y, double z) {
    const double r2 = (x - 0.2) * (x - 0.2) + (y - 0.52) * (y - 0.52) + (z - 0.5) * (z - 0.5);
    return kAmbient + 1e-3 * std::exp(-r2 / (2 * 0.08 * 0.08));
  };
  LevelMedium m(levelsOf(bump, 1.0, 16, {{{{4, 4, 4}, {24, 24, 24}}}}), kAmbient);
  m.setStepBlendForTesting(step);
  const auto line = [&](double delta, std::vector<double>& n, std::vector<double>& g) {
    n.clear(), g.clear();
    for (double x = 0.05; x <= 0.45; x += delta) { // level 1's data start at 0.125
      const MediumSample s = m.sample({x, 0.52, 0.5});
      n.push_back(s.n - kAmbient);
      g.push_back(s.grad.x);
    }
  };
  const double h1 = 1.0 / 32;
  std::vector<double> n1, g1, n2, g2;
  line(h1 / 16, n1, g1);
  line(h1 / 32, n2, g2);
  Continuity c;
  c.nOrder = std::log2(largestDifference(n1, 3) / largestDifference(n2, 3));
  c.gOrder = std::log2(largestDifference(g1, 2) / largestDifference(g2, 2));
  double worst = 0, largest = 0;
  for (std::size_t i = 1; i + 1 < n2.size(); ++i) {
    worst = std::max(worst, std::fabs((n2[i + 1] - n2[i - 1]) / (2 * h1 / 32) - g2[i]));
    largest = std::max(largest, std::fabs(g2[i]));
  }
  c.gradError = worst / largest;
  return c;
}

TEST(LevelMedium, SmoothAcrossTheBlendBand) {
  const Continuity c = continuity(false);
  EXPECT_GT(c.nOrder, 2.7) << "third differences of n fall as the step cubed";
  EXPECT_GT(c.gOrder, 1.7) << "second differences of dn/dx fall as the step squared";
  EXPECT_LT(c.gradError, 1e-3) << "grad n is n's derivative, the weight's term included";
}

TEST(LevelMedium, AStepBlendIsSeen) {
  const Continuity c = continuity(true);
  EXPECT_LT(c.nOrder, 0.5) << "a jump in n: third differences do not shrink";
  EXPECT_GT(c.gradError, 1e-2);
}

TEST(LevelMedium, RefusesFaultyHierarchies) {
  const auto flat = [](double, double, double) { return kAmbient; };
  LevelHierarchy h = threeLevels(flat);
  h.levels[2][0].lo = {2, 2, 2}; // outside level 1's boxes
  schlieren::testing::expectMentions(schlieren::testing::errorOf([&] { LevelMedium m(h); }),
                                     {"level 2 box 0", "does not nest in level 1"});
  h = threeLevels(flat, true);
  h.levels[2][1].lo[0] = 27;
  schlieren::testing::expectMentions(schlieren::testing::errorOf([&] { LevelMedium m(h); }),
                                     {"level 2 box 1", "overlaps box 0"});
  h = threeLevels(flat);
  h.levels[1][0].n[5] = -1;
  schlieren::testing::expectMentions(schlieren::testing::errorOf([&] { LevelMedium m(h); }),
                                     {"level 1 box 0", "finite and > 0"});
  h = threeLevels(flat);
  h.levels[0][0].n.pop_back();
  schlieren::testing::expectMentions(schlieren::testing::errorOf([&] { LevelMedium m(h); }),
                                     {"level 0 box 0", "one per cell"});
}

// The benchmark's bump, scaled down: 16^3 coarse cells over 0.1 m, level 1
// over the middle half, level 2 over the middle quarter; a shadowgraph at
// 0.5 m on 64 x 64 pixels, against the same field on the finest cells: the
// films' RMS difference within 1 % of the film's largest contrast.
double bump(double x, double y, double z) {
  const double r2 = (x - 0.05) * (x - 0.05) + (y - 0.05) * (y - 0.05) + (z - 0.05) * (z - 0.05);
  return 1 + 2.27e-4 * (1.2 + 0.6 * std::exp(-r2 / (2 * 0.012 * 0.012)));
}

struct FilmDifference {
  double rms, contrast;
};
FilmDifference againstUniform(int levels) {
  Scene scene;
  scene.mode = ImagingMode::Shadowgraph;
  scene.screenDistance = 0.5;
  scene.imageResolution = {64, 64};
  std::vector<std::vector<BoxSpec>> boxes{{{{8, 8, 8}, {16, 16, 16}}}};
  if (levels == 3) boxes.push_back({{{24, 24, 24}, {16, 16, 16}}});
  const RenderOutputs got = renderLevels(scene, levelsOf(bump, 0.1, 16, boxes), RenderOptions{});
  schlieren::testing::UniformField uniform(bump, 0.1, levels == 3 ? 64 : 32);
  const RenderOutputs ref = renderScene(scene, uniform, RenderOptions{});
  const auto& a = got.image.irradiance;
  const auto& b = ref.image.irradiance;
  EXPECT_EQ(a.size(), b.size());
  double sum = 0, contrast = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sum += (a[i] - b[i]) * (a[i] - b[i]);
    contrast = std::max(contrast, std::fabs(b[i] - 1));
  }
  return {std::sqrt(sum / double(a.size())), contrast};
}

TEST(LevelMedium, BumpOnTwoLevelsRendersAsTheFinestGrid) {
  const FilmDifference d = againstUniform(2);
  EXPECT_GT(d.contrast, 0.01); // the bump shows
  // Measured 1.3e-4 (0.46 % of the contrast), the coarse level's share.
  EXPECT_LT(d.rms, 0.01 * d.contrast) << d.rms;
}

TEST(LevelMedium, BumpOnThreeLevelsRendersAsTheFinestGrid) {
  const FilmDifference d = againstUniform(3);
  EXPECT_GT(d.contrast, 0.01);
  EXPECT_LT(d.rms, 0.01 * d.contrast) << d.rms; // measured 1.3e-4
}

} // namespace
