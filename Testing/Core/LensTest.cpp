// The schlieren lens's limits: a thick lens's clear diameter (where its
// surfaces meet) and the refusal of light it cannot cover, and of a lens placed
// inside the volume.
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/modes/Schlieren.h"
#include "schlieren/support/Error.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace schlieren;
using schlieren::testing::errorOf;
using schlieren::testing::expectMentions;

namespace {

SchlierenLens thickLens() {
  SchlierenLens l;
  l.model = LensModel::Thick;
  return l;
}

// The largest height at which an axis-parallel ray gets through the glass,
// by bisection on the tracer itself.
double tracedClearRadius(const SchlierenLens& l) {
  double lo = 0, hi = 10;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    Point2 c;
    (toCutoffPlane(l, {mid, 0, 0}, {0, 0, 1}, c) ? lo : hi) = mid;
  }
  return lo;
}

} // namespace

TEST(Lens, ThickLensClearDiameterIsWhereTheSurfacesMeet) {
  // Default: symmetric biconvex, R = 2 (n - 1) f = 1 m, t = 1 cm: the surfaces
  // meet where 2 (R - sqrt(R^2 - y^2)) = t.
  const SchlierenLens def = thickLens();
  const double y = std::sqrt(1.0 - std::pow(1.0 - 0.005, 2));
  EXPECT_NEAR(def.clearDiameter(), 2 * y, 1e-12);
  EXPECT_LT(def.clearDiameter(), 0.2);
  // Against the tracer, for biconvex, nearly plano-convex and meniscus lenses.
  struct Case {
    double R1, R2, t;
  };
  // (Mild curvatures: no total reflection inside the glass before its rim.)
  for (const Case& c : {Case{0.5, -0.8, 0.02}, Case{0.3, -50, 0.01}, Case{0.2, 0.5, 0.01}}) {
    SchlierenLens l = thickLens();
    l.radius1 = c.R1;
    l.radius2 = c.R2;
    l.thickness = c.t;
    l.focalLength = 1.0;
    if (!(l.effectiveFocalLength() > 0)) continue; // the tracer still traces it
    EXPECT_NEAR(l.clearDiameter(), 2 * tracedClearRadius(l), 1e-6 * l.clearDiameter())
        << "R1 " << c.R1 << " R2 " << c.R2;
  }
  // Concentric surfaces never meet: the glass ends with the smaller hemisphere.
  SchlierenLens concentric = thickLens();
  concentric.radius1 = 0.2;
  concentric.radius2 = 0.19;
  concentric.thickness = 0.01;
  EXPECT_NEAR(concentric.clearDiameter(), 0.38, 1e-15);
  SchlierenLens ideal;
  EXPECT_TRUE(std::isinf(ideal.clearDiameter()));
}

TEST(Lens, LightWiderThanTheGlassIsRefused) {
  const SchlierenLens def = thickLens();
  const double clear = def.clearDiameter();
  EXPECT_NO_THROW(def.checkCoverage(0.9 * clear));
  const std::string m = errorOf([&] { def.checkCoverage(0.3); });
  expectMentions(m,
                 {"LensThickness", "LensRadius1", "LensRadius2", "LensAperture", "0.3 m", "0.199"});
  // Its advice holds as printed: the thickness covers the light, the aperture clips it.
  const std::size_t at = m.find("at least "), most = m.find("at most ");
  ASSERT_NE(at, std::string::npos);
  ASSERT_NE(most, std::string::npos);
  SchlierenLens advised = def;
  advised.thickness = std::stod(m.substr(at + 9));
  EXPECT_NO_THROW(advised.checkCoverage(0.3));
  advised = def;
  advised.aperture = std::stod(m.substr(most + 8));
  EXPECT_NO_THROW(advised.checkCoverage(0.3));
  // An aperture inside the glass clips the light on purpose; one beyond it does not help.
  SchlierenLens clipped = def;
  clipped.aperture = 0.15;
  EXPECT_NO_THROW(clipped.checkCoverage(0.3));
  clipped.aperture = 0.25;
  EXPECT_THROW(clipped.checkCoverage(0.3), InvalidInput);
  SchlierenLens ideal;
  EXPECT_NO_THROW(ideal.checkCoverage(1e6));
}

TEST(Lens, LensInsideTheVolumeIsRefused) {
  SchlierenLens l;
  l.distance = 0.05;
  EXPECT_NO_THROW(l.checkPlacement(0.04));
  expectMentions(errorOf([&] { l.checkPlacement(0.05); }),
                 {"LensDistance", "> 0.05 m", "got 0.05 m", "inside the volume"});
  // Through the renderer: a 0.2 m deep volume puts a lens 0.05 m away inside it,
  // and a 0.4 m wide window is wider than the default thick lens.
  LinearGradientMedium m;
  m.box = {{-0.2, -0.2, -0.1}, {0.2, 0.2, 0.1}};
  ShadowgraphConfig cfg;
  cfg.width = cfg.height = 8;
  cfg.trace.stepSize = 0.02;
  cfg.sourceMap = false;
  SchlierenSetup s;
  s.lens.distance = 0.05;
  expectMentions(errorOf([&] { renderSchlieren(m, cfg, s); }), {"LensDistance", "> 0.1 m"});
  s.lens.distance = 1.0;
  s.lens.model = LensModel::Thick;
  expectMentions(errorOf([&] { renderSchlieren(m, cfg, s); }), {"LensThickness", "thick lens"});
  s.lens.aperture = 0.1;
  const ShadowgraphImage img = renderSchlieren(m, cfg, s);
  EXPECT_GT(img.power.lost, 0.5 * img.power.source); // clipped on purpose, and counted
}
