// Schlieren (docs/numerics.md 2.3): knife-edge contrast on a calibration lens (S6)
// for both source models and several edge angles, dark field, the thick lens,
// power bookkeeping with blocked and lost light, and the boundary-layer pattern.
#include "schlieren/modes/Schlieren.h"
#include "PhaseObjects.h"
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/support/Constants.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

using namespace schlieren;

namespace {

// The weak spherical calibration lens (PhaseObjects.h): eps = -g (x, y).
using CalibrationLens = schlieren::testing::CalibrationSlab;

// Density rising across a layer at y = 0 (tanh), with streamwise waves in it.
struct BoundaryLayer {
  Box box{{-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01}};
  double n(const Vec3& p) const {
    const double layer = std::tanh(p.y / 2e-3), bump = std::exp(-p.y * p.y / (2 * 2e-3 * 2e-3));
    return 1.0 + 1e-5 * layer + 3e-6 * bump * std::sin(2 * kPi * p.x / 5e-3);
  }
  MediumSample sample(const Vec3& p) const {
    const double e = 1e-7;
    return {n(p),
            {(n(p + Vec3{e, 0, 0}) - n(p - Vec3{e, 0, 0})) / (2 * e),
             (n(p + Vec3{0, e, 0}) - n(p - Vec3{0, e, 0})) / (2 * e), 0.0}};
  }
  Box bounds() const { return box; }
  double ambientIndex() const { return 1.0; }
};

// The film window stays inside the calibration slab's box, whose side faces are
// an artificial index jump, by more than the mesh margin.
ShadowgraphConfig imageConfig(int n) {
  ShadowgraphConfig c;
  c.window = {-0.009, -0.009, 0.009, 0.009};
  c.width = c.height = n;
  c.trace.stepSize = 5e-4;
  c.sourceMap = false;
  return c;
}

SchlierenSetup knife(double angleDeg, SourceModel model, int samples = 200) {
  SchlierenSetup s;
  s.lens.focalLength = 1.0;
  s.cutoff.shape = CutoffShape::KnifeEdge;
  s.cutoff.angle = angleDeg * kPi / 180;
  s.cutoff.blockedFraction = 0.5;
  s.source.shape = SourceShape::Slit;
  s.source.size = 1e-3;
  s.source.model = model;
  s.source.samples = samples;
  return s;
}

double relClosure(const PowerBudget& p) {
  return (p.sensed + p.outside + p.blocked + p.failed + p.lost) / p.source - 1.0;
}

} // namespace

TEST(Optics, CutoffGeometry) {
  // Disc overlap and rectangle-disc areas against brute-force counts.
  EXPECT_NEAR(diskLensArea(1.0, 1.0, 0.0), kPi, 1e-14);
  EXPECT_EQ(diskLensArea(1.0, 0.5, 1.6), 0.0);
  EXPECT_NEAR(diskLensArea(1.0, 1.0, 1.0), 2 * kPi / 3 - std::sqrt(3.0) / 2, 1e-14);
  EXPECT_NEAR(rectDiskArea(-2, -2, 2, 2, 1.0), kPi, 1e-14);
  EXPECT_NEAR(rectDiskArea(0, 0, 2, 2, 1.0), kPi / 4, 1e-14);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int trial = 0; trial < 10; ++trial) {
    double x0 = u(gen), x1 = u(gen), y0 = u(gen), y1 = u(gen);
    if (x0 > x1) std::swap(x0, x1);
    if (y0 > y1) std::swap(y0, y1);
    const int S = 1500;
    long hits = 0;
    for (int j = 0; j < S; ++j)
      for (int i = 0; i < S; ++i) {
        const double x = x0 + (i + 0.5) * (x1 - x0) / S, y = y0 + (j + 0.5) * (y1 - y0) / S;
        hits += x * x + y * y <= 1.0;
      }
    const double brute = double(hits) / (double(S) * S) * (x1 - x0) * (y1 - y0);
    EXPECT_NEAR(rectDiskArea(x0, y0, x1, y1, 1.0), brute, 3e-3 * (x1 - x0) * (y1 - y0) + 1e-9);
  }
  // A circle source behind a knife at cutoff c passes 1 - c undisturbed.
  SchlierenSetup s = knife(30, SourceModel::Analytic);
  s.source.shape = SourceShape::Circle;
  s.cutoff.blockedFraction = 0.3;
  EXPECT_NEAR(transmittedFraction(s, {0, 0}), 0.7, 1e-12);
  s.source.shape = SourceShape::Slit;
  EXPECT_NEAR(transmittedFraction(s, {0, 0}), 0.7, 1e-15);
}

TEST(Schlieren, UndisturbedBackgroundIsOneMinusCutoff) {
  LinearGradientMedium m;
  m.box = {{-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01}};
  for (SourceModel model : {SourceModel::Analytic, SourceModel::Sampled}) {
    SchlierenSetup s = knife(0, model, 16);
    s.cutoff.blockedFraction = 0.25;
    const ShadowgraphImage img = renderSchlieren(m, imageConfig(16), s);
    double worst = 0;
    for (double e : img.irradiance)
      worst = std::max(worst, std::fabs(e - 0.75));
    EXPECT_LT(worst, 1e-12);
    EXPECT_NEAR(relClosure(img.power), 0.0, 1e-12);
  }
}

// S6: C = f2 eps . normal / a, a linear ramp across the calibration lens, with
// saturation at -1 and (h - a)/a.
TEST(Schlieren, S6_KnifeEdgeContrastOnCalibrationLens) {
  const CalibrationLens lens;
  const double g = lens.gain(), f2 = 1.0, h = 1e-3, a = 0.5 * h;
  std::cout << "[S6] calibration lens focal length " << -1 / g
            << " m (k d / n0 = " << lens.k * lens.d / lens.n0 << " 1/m)\n";
  for (SourceModel model : {SourceModel::Analytic, SourceModel::Sampled})
    for (double angle : {0.0, 90.0, 30.0}) {
      const SchlierenSetup s = knife(angle, model, 200);
      const auto t0 = std::chrono::steady_clock::now();
      const ShadowgraphImage img = renderSchlieren(lens, imageConfig(48), s);
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double nu = -std::sin(s.cutoff.angle), nv = std::cos(s.cutoff.angle);
      const double slope = -f2 * g / a; // dC / d(position along the normal)
      // Least-squares slope of C against position along the normal, in the linear range.
      double sxx = 0, sxc = 0, worstSat = 0;
      for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i) {
          const double x = img.origin[0] + i * img.spacing[0],
                       y = img.origin[1] + j * img.spacing[1];
          const double q = x * nu + y * nv, predicted = slope * q;
          const double C = img.irradiance[std::size_t(j * img.width + i)] / 0.5 - 1.0;
          if (std::fabs(predicted) < 0.8) {
            sxx += q * q;
            sxc += q * C;
          } else if (predicted < -1.2) {
            worstSat = std::max(worstSat, std::fabs(C + 1.0));
          } else if (predicted > (h - a) / a + 0.2) {
            worstSat = std::max(worstSat, std::fabs(C - (h - a) / a));
          }
        }
      const double measured = sxc / sxx, err = measured / slope - 1.0;
      std::cout << "[S6] " << (model == SourceModel::Analytic ? "analytic" : "sampled(200)")
                << " knife " << angle << " deg: slope " << measured << " 1/m, expected " << slope
                << ", relative error " << err << "; worst saturated |C - C_sat| " << worstSat
                << "; render " << secs << " s\n";
      EXPECT_LT(std::fabs(err), model == SourceModel::Analytic ? 1e-3 : 1e-2);
      // Saturated: no light, or all of it, up to the slab's own faint shadow effect.
      EXPECT_LT(worstSat, 1e-6);
      EXPECT_NEAR(relClosure(img.power), 0.0, 1e-12);
    }
}

TEST(Schlieren, SampledSourceConvergesToAnalytic) {
  const CalibrationLens lens;
  const ShadowgraphImage ref =
      renderSchlieren(lens, imageConfig(40), knife(30, SourceModel::Analytic));
  for (int n : {50, 200, 800}) {
    const auto t0 = std::chrono::steady_clock::now();
    const ShadowgraphImage img =
        renderSchlieren(lens, imageConfig(40), knife(30, SourceModel::Sampled, n));
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double sq = 0;
    for (std::size_t k = 0; k < img.irradiance.size(); ++k)
      sq += std::pow(img.irradiance[k] - ref.irradiance[k], 2);
    const double rms = std::sqrt(sq / double(img.irradiance.size()));
    std::cout << "[S6] sampled source, " << n << " directions: RMS difference to analytic " << rms
              << " (background 0.5), " << secs << " s\n";
    // What remains is not sampling noise but the analytic model's evaluation of
    // each beam at its centroid, which differs from the beam mean at the kinks
    // where the knife saturates.
    EXPECT_LT(rms, 2e-4);
  }
  // The method paper's rule, dropping every beam with a blocked vertex, darkens
  // the image by about the beam size times the source-image gradient.
  SchlierenSetup paper = knife(30, SourceModel::Sampled, 200);
  paper.source.excludePartialBeams = true;
  const ShadowgraphImage dropped = renderSchlieren(lens, imageConfig(40), paper);
  double bias = 0;
  for (std::size_t k = 0; k < dropped.irradiance.size(); ++k)
    bias += (dropped.irradiance[k] - ref.irradiance[k]) / double(dropped.irradiance.size());
  std::cout << "[S6] sampled source, 200 directions, beams with a blocked vertex dropped: mean "
               "irradiance bias "
            << bias << "\n";
  EXPECT_LT(bias, -1e-3);
}

TEST(Schlieren, DarkFieldCircularStop) {
  const CalibrationLens lens;
  const double g = lens.gain(), f2 = 1.0, h = 1e-3, D = 1.1e-3;
  LinearGradientMedium calm;
  calm.box = lens.box;
  for (SourceModel model : {SourceModel::Analytic, SourceModel::Sampled}) {
    SchlierenSetup s;
    s.lens.focalLength = f2;
    s.cutoff.shape = CutoffShape::CircularStop;
    s.cutoff.outerDiameter = D;
    s.source.shape = SourceShape::Circle;
    s.source.size = h;
    s.source.model = model;
    s.source.samples = 300;
    const ShadowgraphImage dark = renderSchlieren(calm, imageConfig(24), s);
    double brightest = 0;
    for (double e : dark.irradiance)
      brightest = std::max(brightest, e);
    EXPECT_EQ(brightest, 0.0); // undisturbed light is stopped completely
    const ShadowgraphImage img = renderSchlieren(lens, imageConfig(48), s);
    double inner = 0, worst = 0;
    for (int j = 0; j < img.height; ++j)
      for (int i = 0; i < img.width; ++i) {
        const double x = img.origin[0] + i * img.spacing[0], y = img.origin[1] + j * img.spacing[1];
        const double e = img.irradiance[std::size_t(j * img.width + i)];
        const double reach = std::hypot(x, y) + 0.5 * std::hypot(img.spacing[0], img.spacing[1]);
        if (f2 * g * reach < 0.5 * (D - h))
          inner = std::max(inner, e); // whole pixel inside the stop
        // Elsewhere: the passing fraction of the shifted source image, averaged
        // over the pixel (4 x 4 points).
        double expected = 0;
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) {
            const double px = x + ((a + 0.5) / 4 - 0.5) * img.spacing[0],
                         py = y + ((b + 0.5) / 4 - 0.5) * img.spacing[1];
            expected += (1.0 - diskLensArea(0.5 * h, 0.5 * D, f2 * g * std::hypot(px, py)) /
                                   (kPi * 0.25 * h * h)) /
                        16;
          }
        worst = std::max(worst, std::fabs(e - expected));
      }
    std::cout << "[dark field] " << (model == SourceModel::Analytic ? "analytic" : "sampled(300)")
              << ": light inside the stop radius " << inner << ", max |I - passing fraction| "
              << worst << "\n";
    EXPECT_EQ(inner, 0.0);
    EXPECT_LT(worst, model == SourceModel::Analytic ? 0.02 : 0.05);
  }
}

TEST(Schlieren, ThickLensAxisCrossingAberrationAndAperture) {
  SchlierenLens thick;
  thick.model = LensModel::Thick;
  thick.focalLength = 0.5;
  thick.distance = 0.3;
  thick.thickness = 0.02;
  thick.aperture = 0.1;
  const double n = thick.glassIndex, R1 = thick.frontRadius(), R2 = thick.backRadius();
  for (double hgt : {1e-4, 0.01, 0.03, 0.045}) {
    Point2 c;
    ASSERT_TRUE(toCutoffPlane(thick, {hgt, 0, 0}, {0, 0, 1}, c));
    // Independent 2D trace in angles: surface 1 (centre at zL + R1), then 2.
    const double zL = thick.distance;
    const double ti = std::asin(hgt / R1), tt = std::asin(std::sin(ti) / n);
    const double z1 = zL + R1 - R1 * std::cos(ti), slope1 = std::tan(ti - tt); // towards the axis
    // Inside: y = hgt - slope1 (z - z1); meets the back sphere (centre zc2, radius |R2|).
    const double zc2 = zL + thick.thickness + R2, r2 = std::fabs(R2);
    double z = z1;
    for (int it = 0; it < 100; ++it) { // Newton on (z - zc2)^2 + y^2 = r2^2, near side
      const double y = hgt - slope1 * (z - z1);
      const double F = (z - zc2) * (z - zc2) + y * y - r2 * r2, dF = 2 * (z - zc2) - 2 * y * slope1;
      z -= F / dF;
    }
    const double y2 = hgt - slope1 * (z - z1);
    const double normalAngle = std::atan2(y2, z - zc2); // outward normal, from +z
    const double rayAngle = -std::atan(slope1);
    const double out = normalAngle + std::asin(n * std::sin(rayAngle - normalAngle));
    const double zc = zL + thick.cutoffDistance();
    const double yc = y2 + (zc - z) * std::tan(out);
    std::cout << "[thick lens] h=" << hgt << " cutoff-plane height " << c.u << " (2D trace " << yc
              << ")\n";
    EXPECT_NEAR(c.u, yc, 1e-12 + 1e-10 * std::fabs(yc));
    if (hgt < 1e-3) {
      EXPECT_LT(std::fabs(c.u), 1e-9); // paraxial rays meet at the focal point
    } else {
      EXPECT_GT(std::fabs(c.u), 1e-7); // spherical aberration
    }
    SchlierenLens ideal = thick;
    ideal.model = LensModel::Ideal;
    ASSERT_TRUE(toCutoffPlane(ideal, {hgt, 0, 0}, {0, 0, 1}, c));
    EXPECT_EQ(c.u, 0.0); // the ideal lens has none
  }
  Point2 c;
  EXPECT_FALSE(toCutoffPlane(thick, {0.051, 0, 0}, {0, 0, 1}, c)); // outside the aperture
  SchlierenLens idealAp = thick;
  idealAp.model = LensModel::Ideal;
  EXPECT_FALSE(toCutoffPlane(idealAp, {0.0, 0.0, 0.0}, normalize({0.2, 0, 1}), c));
}

TEST(Schlieren, PowerClosesWithBlockedAndLostLight) {
  const CalibrationLens lens;
  SchlierenSetup s = knife(0, SourceModel::Analytic);
  s.lens.aperture = 0.016; // clips the corners of the 20 mm field
  for (SourceModel model : {SourceModel::Analytic, SourceModel::Sampled}) {
    s.source.model = model;
    s.source.samples = 32;
    const ShadowgraphImage img = renderSchlieren(lens, imageConfig(32), s);
    std::cout << "[schlieren power] lost " << img.power.lost / img.power.source << ", blocked "
              << img.power.blocked / img.power.source << ", closure " << relClosure(img.power)
              << "\n";
    EXPECT_GT(img.power.lost, 0.1 * img.power.source);
    EXPECT_GT(img.power.blocked, 0.1 * img.power.source);
    EXPECT_NEAR(relClosure(img.power), 0.0, 1e-12);
  }
}

// The method paper's Figure 9: a horizontal knife edge shows the layer; vertical
// knife edges blocking from opposite sides show the streamwise waves with
// opposite signs.
TEST(Schlieren, BoundaryLayerKnifeOrientations) {
  const BoundaryLayer layer;
  auto contrast = [&](double angle) {
    SchlierenSetup s = knife(angle, SourceModel::Analytic);
    s.source.size = 2e-4;
    const ShadowgraphImage img = renderSchlieren(layer, imageConfig(40), s);
    std::vector<double> C(img.irradiance.size());
    for (std::size_t k = 0; k < C.size(); ++k)
      C[k] = img.irradiance[k] / 0.5 - 1.0;
    return C;
  };
  const auto horizontal = contrast(0), blockRight = contrast(90), blockLeft = contrast(270);
  double inLayer = 0, outside = 0, dot = 0, nl = 0, nr = 0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      const std::size_t k = std::size_t(j * 40 + i);
      const double y = -0.01 + (j + 0.5) * 5e-4;
      if (std::fabs(y) < 1e-3) inLayer += std::fabs(horizontal[k]);
      if (std::fabs(y) > 6e-3) outside += std::fabs(horizontal[k]);
      dot += blockRight[k] * blockLeft[k];
      nl += blockLeft[k] * blockLeft[k];
      nr += blockRight[k] * blockRight[k];
    }
  const double correlation = dot / std::sqrt(nl * nr);
  std::cout << "[boundary layer] horizontal knife mean |C| in the layer " << inLayer / (4 * 40)
            << " vs beyond 6 mm " << outside / (16 * 40) << "; vertical knives correlation "
            << correlation << "\n";
  EXPECT_GT(inLayer / (4 * 40), 10 * outside / (16 * 40));
  EXPECT_LT(correlation, -0.99);
  EXPECT_GT(std::sqrt(nl / 1600), 0.05); // the waves are visible
}
