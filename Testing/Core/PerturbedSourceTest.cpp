// The sampled source's directions predicted from a few traces
// (imager/PerturbedPasses.h) against every direction traced: the films, the
// error the render reports for its check direction, and the rays it traces.
#include "PhaseObjects.h"
#include "schlieren/imager/Imager.h"
#include "schlieren/modes/Schlieren.h"
#include "schlieren/support/Constants.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

using namespace schlieren;

namespace {

ShadowgraphConfig filmConfig(int n) {
  ShadowgraphConfig c;
  c.window = {-0.008, -0.008, 0.008, 0.008};
  c.width = c.height = n;
  c.trace.stepSize = 2e-4;
  c.sourceMap = false;
  return c;
}

SchlierenSetup bench(SourceShape shape, double size, bool perturbed) {
  SchlierenSetup s;
  s.lens.focalLength = 1.0;
  s.cutoff.shape = CutoffShape::KnifeEdge;
  s.cutoff.angle = 30 * kPi / 180;
  s.cutoff.blockedFraction = 0.5;
  s.source.shape = shape;
  s.source.size = size;
  s.source.model = SourceModel::Sampled;
  s.source.samples = 64;
  s.source.directions = perturbed ? SourceDirections::Perturbed : SourceDirections::Traced;
  return s;
}

struct Difference {
  double rms = 0, max = 0;
};

Difference difference(const ShadowgraphImage& a, const ShadowgraphImage& b) {
  Difference d;
  for (std::size_t k = 0; k < a.irradiance.size(); ++k) {
    const double e = std::fabs(a.irradiance[k] - b.irradiance[k]);
    d.rms += e * e;
    d.max = std::max(d.max, e);
  }
  d.rms = std::sqrt(d.rms / double(a.irradiance.size()));
  return d;
}

} // namespace

TEST(PerturbedSource, MatchesEveryDirectionTraced) {
  // A strong Gaussian ball (peak deflection about 6 mrad, six times the
  // source's 1 mrad half-size) seen through 64 directions of a circular
  // source: the cross term the prediction leaves out is there.
  schlieren::testing::GaussianBall ball;
  ball.A = 3e-3;
  for (SourceShape shape : {SourceShape::Slit, SourceShape::Circle}) {
    const ShadowgraphConfig cfg = filmConfig(48);
    const ShadowgraphImage traced = renderSchlieren(ball, cfg, bench(shape, 2e-3, false));
    const ShadowgraphImage predicted = renderSchlieren(ball, cfg, bench(shape, 2e-3, true));
    const Difference d = difference(predicted, traced);
    std::cout << (shape == SourceShape::Slit ? "slit" : "circle")
              << ": predicted against traced, RMS " << d.rms << ", max " << d.max
              << " (background 0.5); reported check error " << predicted.perturbationFilmError
              << " pixels, " << predicted.perturbationCutoffError << " of the source image; rays "
              << predicted.tracedRays << " against " << traced.tracedRays
              << "; vertices traced per direction " << predicted.perturbationTracedVertices << "\n";
    EXPECT_TRUE(std::isnan(traced.perturbationFilmError));
    EXPECT_LT(d.rms, 2e-3);
    EXPECT_LT(d.max, 2e-2);
    // The check direction's error is measured and small beside a pixel and
    // the source image.
    EXPECT_TRUE(predicted.perturbationFilmError >= 0);
    EXPECT_LT(predicted.perturbationFilmError, 0.05);
    EXPECT_LT(predicted.perturbationCutoffError, 0.02);
    // 5 or 6 traces of the mesh (the centre's refinement aside) for 64.
    EXPECT_LT(double(predicted.tracedRays), 0.2 * double(traced.tracedRays));
    EXPECT_GT(d.max, 0.0); // the films are computed apart
  }
}

TEST(PerturbedSource, ReportsTheCrossTermItLeavesOut) {
  // A source large beside the ball's own deflection: rays of the source's
  // corner directions cross the ball far from the axes' rays, and the check
  // direction shows it; a small source's prediction is near exact.
  schlieren::testing::GaussianBall ball;
  ball.A = 3e-3;
  const ShadowgraphConfig cfg = filmConfig(32);
  const ShadowgraphImage small = renderSchlieren(ball, cfg, bench(SourceShape::Circle, 2e-4, true));
  const ShadowgraphImage large = renderSchlieren(ball, cfg, bench(SourceShape::Circle, 2e-2, true));
  std::cout << "check error, source image 0.2 mm: " << small.perturbationFilmError
            << " pixels; 20 mm: " << large.perturbationFilmError << " pixels\n";
  EXPECT_LT(small.perturbationFilmError, 1e-3);
  EXPECT_GT(large.perturbationFilmError, 100 * small.perturbationFilmError);
}

TEST(PerturbedSource, TheStepBudgetCountsItsTraces) {
  // A budget of 20 traces of the mesh: 64 directions traced exceed it, their
  // perturbed prediction (at most 6 traces) does not.
  schlieren::testing::GaussianBall ball;
  ShadowgraphConfig cfg = filmConfig(24);
  cfg.maxRaySteps = 20 * estimateWork(cfg, cfg.window, ball.bounds(), 1).steps();
  EXPECT_THROW(renderSchlieren(ball, cfg, bench(SourceShape::Circle, 2e-3, false)), InvalidInput);
  const ShadowgraphImage img = renderSchlieren(ball, cfg, bench(SourceShape::Circle, 2e-3, true));
  EXPECT_EQ(img.width, 24);
  EXPECT_FALSE(std::isnan(img.perturbationFilmError));
}

TEST(PerturbedSource, TheMemoryEstimateCountsItsTraces) {
  // The predicted passes hold the exits of the centre, the 4 extreme tilts
  // and the check, and the predicted batch: 7 ray batches of the mesh, 6 more
  // than a traced pass holds. A memory budget between the two estimates
  // refuses the perturbed render before it starts, naming the budget.
  schlieren::testing::GaussianBall ball;
  const ShadowgraphConfig cfg = filmConfig(96);
  const SchlierenSetup traced = bench(SourceShape::Circle, 2e-3, false);
  const SchlierenSetup perturbed = bench(SourceShape::Circle, 2e-3, true);
  const ShadowgraphConfig a = modes::Schlieren(traced).configure(cfg, ball.bounds());
  const ShadowgraphConfig b = modes::Schlieren(perturbed).configure(cfg, ball.bounds());
  EXPECT_EQ(a.heldRayBatches, 1);
  EXPECT_EQ(b.heldRayBatches, 7);
  const double extra = b.estimatedBytes() - a.estimatedBytes();
  const double vertices = estimateWork(a, a.window, ball.bounds(), 1).vertexRays;
  EXPECT_NEAR(extra, 6 * 61 * vertices, 1.0);
  const std::string between = std::to_string(0.5 * (a.estimatedBytes() + b.estimatedBytes()));
  setenv("SCHLIEREN_MEMORY_BUDGET", between.c_str(), 1);
  std::string message;
  try {
    renderSchlieren(ball, cfg, perturbed);
  } catch (const InvalidInput& e) {
    message = e.what();
  }
  unsetenv("SCHLIEREN_MEMORY_BUDGET");
  EXPECT_NE(message.find("SCHLIEREN_MEMORY_BUDGET"), std::string::npos) << message;
  const ShadowgraphImage img = renderSchlieren(ball, cfg, perturbed);
  EXPECT_EQ(img.width, 96);
}
