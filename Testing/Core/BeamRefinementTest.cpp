// Adaptive beam refinement: the refined mesh stays a conforming tiling of the
// aperture, a uniform medium refines nothing, adaptive beats uniform on an
// exact Selfoc image at equal rays, and the render stays deterministic,
// within its level cap and ray budget, with its power budget closed.
#include "TestSupport.h"

#include "schlieren/imager/Imager.h"
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/modes/Schlieren.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/support/Constants.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <utility>

using namespace schlieren;

namespace {

// The beams whose error exceeds 0.5, below level 4.
void markAbove(const std::vector<double>& error, const BeamRefiner& refiner,
               std::vector<char>& marked) {
  marked.assign(error.size(), 0);
  for (std::size_t t = 0; t < error.size(); ++t)
    marked[t] = error[t] > 0.5 && refiner.level(t) < 4 ? 1 : 0;
}

// A refined mesh over [0, 1] x [0, 0.7]: six rounds marking scattered beams,
// capped at level 4. Its deepest level, which closure must not push past the
// cap (nor a beam past 8 bisections).
int refinedMesh(BeamMesh& mesh) {
  mesh = makeBeamMesh(0, 0, 1, 0.7, 0.1);
  BeamRefiner refiner(mesh);
  std::vector<char> marked;
  for (int round = 0; round < 6; ++round) {
    std::vector<double> error(mesh.triangles.size(), 0.0);
    for (std::size_t t = std::size_t(round); t < error.size(); t += 3 + std::size_t(round))
      error[t] = 1.0;
    markAbove(error, refiner, marked);
    refiner.refine(marked);
  }
  EXPECT_LE(refiner.maxDepth(), 8);
  return refiner.maxLevel();
}

double relClosure(const PowerBudget& p) {
  return (p.sensed + p.outside + p.blocked + p.failed + p.lost) / p.source - 1.0;
}

// Selfoc slab with the film on its exit face: a ray from (x0, y0) lands at
// (x0, y0) cos(Omega L), Omega = a / sqrt(1 - a^2 r0^2) (the R2 period), so
// the image is exact; corners near a caustic give it a sharp rim.
struct SelfocScene {
  RadialGrinMedium medium;
  double length = 0.17;
  SelfocScene() { medium.box = {{-0.3, -0.3, 0}, {0.3, 0.3, length}}; }
  ShadowgraphConfig config(int pixels) const {
    ShadowgraphConfig c;
    c.width = c.height = pixels;
    c.apertureMargin = 0; // light only through the medium's box, where the map is smooth
    c.screenDistance = 0.5 * length;
    c.trace.stepSize = 1e-3; // fixed RK4 steps: the landing points to about 1e-12 (R2)
    c.sourceMap = false;
    return c;
  }
  Point2 land(double x, double y) const {
    const double a = medium.a, r2 = x * x + y * y;
    const double g = std::cos(a / std::sqrt(1 - a * a * r2) * length);
    return {x * g, y * g};
  }
  // The exact map deposited through a beam mesh so fine that its own error
  // is far below the renders' (affine within each of its beams).
  std::vector<double> exact(const ShadowgraphImage& img, int subdivision) const {
    const auto& l = img.launched;
    const BeamMesh m = makeBeamMesh(l[0], l[1], l[2], l[3], img.spacing[0] / subdivision);
    PixelGrid pg;
    pg.width = img.width;
    pg.height = img.height;
    pg.du = img.spacing[0];
    pg.dv = img.spacing[1];
    pg.u0 = img.origin[0] - 0.5 * pg.du;
    pg.v0 = img.origin[1] - 0.5 * pg.dv;
    std::vector<double> fb(std::size_t(pg.width) * pg.height, 0.0);
    std::vector<Point2> film(m.vertexCount());
    for (std::size_t i = 0; i < film.size(); ++i)
      film[i] = land(m.u[i], m.v[i]);
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const auto& q = m.triangles[t];
      depositBox(pg, film[q[0]], film[q[1]], film[q[2]], m.area(t), fb.data(), 0, pg.height,
                 1e-14 * pg.du * pg.dv);
    }
    for (double& e : fb)
      e /= pg.du * pg.dv;
    return fb;
  }
};

double rms(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / double(a.size()));
}

ShadowgraphConfig adaptive(ShadowgraphConfig c, double tolerance, int levels) {
  c.refinement.mode = BeamRefinementMode::Adaptive;
  c.refinement.tolerance = tolerance;
  c.refinement.maxLevels = levels;
  return c;
}

} // namespace

TEST(BeamRefinement, RefinedMeshTilesTheApertureExactly) {
  BeamMesh mesh;
  ASSERT_EQ(refinedMesh(mesh), 4);
  // Every beam counter-clockwise, and the areas sum to the aperture.
  double sum = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    ASSERT_GT(mesh.area(t), 0) << t;
    sum += mesh.area(t);
  }
  EXPECT_NEAR(sum, 0.7, 1e-13);
  // Conforming: each edge bounds two beams, or one on the rectangle's rim,
  // and no vertex lies inside an edge (the midpoint of no edge is a vertex).
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& q : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      ++edges[std::minmax(q[k], q[(k + 1) % 3])];
  std::set<std::pair<double, double>> vertices;
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i)
    EXPECT_TRUE(vertices.insert({mesh.u[i], mesh.v[i]}).second) << "vertex " << i << " twice";
  double rim = 0;
  for (const auto& [e, count] : edges) {
    const double u = 0.5 * (mesh.u[e.first] + mesh.u[e.second]);
    const double v = 0.5 * (mesh.v[e.first] + mesh.v[e.second]);
    EXPECT_FALSE(vertices.count({u, v})) << "hanging vertex at " << u << ", " << v;
    const bool onRim = u == 0 || u == 1 || v == 0 || v == 0.7;
    EXPECT_EQ(count, onRim ? 1 : 2) << u << ", " << v;
    if (count == 1)
      rim += std::hypot(mesh.u[e.first] - mesh.u[e.second], mesh.v[e.first] - mesh.v[e.second]);
  }
  EXPECT_NEAR(rim, 3.4, 1e-12);
}

// The beams across each edge that the refiner keeps through its bisections
// are those a fresh count of the mesh's edges finds, after every round.
TEST(BeamRefinement, NeighboursAreTheBeamsAcrossEachEdge) {
  BeamMesh mesh = makeBeamMesh(0, 0, 1, 0.7, 0.1);
  BeamRefiner refiner(mesh);
  ASSERT_TRUE(refiner.fromLattice());
  std::vector<char> marked;
  std::size_t checked = 0;
  for (int round = 0; round <= 6; ++round) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edges;
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k)
        edges[std::minmax(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])].push_back(t);
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto across = refiner.neighbours(t);
      for (int k = 0; k < 3; ++k) {
        const auto& on =
            edges.at(std::minmax(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]));
        ASSERT_LE(on.size(), 2u);
        const std::uint32_t other =
            on.size() < 2 ? BeamRefiner::kNone : (on[0] == t ? on[1] : on[0]);
        ASSERT_EQ(across[std::size_t(k)], other) << "round " << round << " beam " << t;
        ++checked;
      }
    }
    std::vector<double> error(mesh.triangles.size(), 0.0);
    for (std::size_t t = std::size_t(round); t < error.size(); t += 3 + std::size_t(round))
      error[t] = 1.0;
    markAbove(error, refiner, marked);
    refiner.refine(marked);
  }
  EXPECT_GT(refiner.maxLevel(), 2);
  EXPECT_GT(checked, 3000u);
  // The lattice's neighbours, read from its strips, are those a mesh made
  // otherwise (no lattice) gets from its edges.
  const BeamMesh lattice = makeBeamMesh(0, 0, 1, 0.7, 0.1);
  BeamMesh plain = lattice, latticeCopy = lattice;
  plain.lattice = {};
  const BeamRefiner fromStrips(latticeCopy), fromEdges(plain);
  ASSERT_TRUE(fromStrips.fromLattice());
  ASSERT_FALSE(fromEdges.fromLattice());
  for (std::size_t t = 0; t < lattice.triangles.size(); ++t)
    ASSERT_EQ(fromStrips.neighbours(t), fromEdges.neighbours(t)) << t;
}

TEST(BeamRefinement, RefinedMeshLeavesNoCrackOnTheFilm) {
  // Through a smooth non-affine map, each beam deposited with its own landed
  // area covers every pixel inside the landed aperture exactly once: a crack
  // would leave less, an overlap more.
  BeamMesh mesh;
  refinedMesh(mesh);
  auto land = [](double u, double v) {
    return Point2{u + 0.04 * std::sin(3 * v) + 0.1 * u * u, v + 0.05 * std::cos(2 * u)};
  };
  PixelGrid pg;
  pg.width = 40;
  pg.height = 28;
  pg.du = pg.dv = 0.025;
  std::vector<double> cover(std::size_t(pg.width) * pg.height, 0.0);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& q = mesh.triangles[t];
    const Point2 a = land(mesh.u[q[0]], mesh.v[q[0]]), b = land(mesh.u[q[1]], mesh.v[q[1]]),
                 c = land(mesh.u[q[2]], mesh.v[q[2]]);
    depositBox(pg, a, b, c, std::fabs(signedArea(a, b, c)), cover.data(), 0, pg.height, 1e-30);
  }
  int inside = 0;
  for (int j = 6; j < 20; ++j)
    for (int i = 8; i < 32; ++i, ++inside)
      EXPECT_NEAR(cover[std::size_t(j) * pg.width + i] / (pg.du * pg.dv), 1.0, 1e-11) << i << j;
  EXPECT_EQ(inside, 14 * 24);
}

TEST(BeamRefinement, UniformMediumRefinesNothing) {
  LinearGradientMedium m; // g = 0
  m.box = {{-1, -1, -1}, {1, 1, 1}};
  ShadowgraphConfig c;
  c.width = c.height = 24;
  c.trace.stepSize = 0.1;
  c.sourceMap = false;
  const ShadowgraphImage uniform = renderShadowgraph(m, c);
  const ShadowgraphImage refined = renderShadowgraph(m, adaptive(c, 1e-6, 6));
  EXPECT_EQ(refined.tracedRays, uniform.tracedRays);
  EXPECT_EQ(refined.tracedRays, uniform.vertices);
  EXPECT_EQ(refined.refinementLevels, 0);
  EXPECT_EQ(refined.irradiance, uniform.irradiance);
}

TEST(BeamRefinement, AdaptiveBeatsUniformOnSelfocAtEqualRays) {
  const SelfocScene scene;
  const ShadowgraphConfig c = scene.config(32);
  ShadowgraphConfig u = c;
  u.beamSubdivision = 4;
  const ShadowgraphImage uniform = renderShadowgraph(scene.medium, u);
  const std::vector<double> exact = scene.exact(uniform, 32);
  const double eu = rms(uniform.irradiance, exact);
  std::cout << "[Selfoc] uniform subdivision 4: " << uniform.tracedRays << " rays, RMS " << eu
            << "\n";
  // The finest tolerance of a fixed ladder whose render traces no more rays.
  double best = INFINITY;
  for (double tolerance = 0.0256; tolerance > 1e-4; tolerance /= 2) {
    ShadowgraphConfig a = adaptive(c, tolerance, 4);
    a.beamSubdivision = 1;
    const ShadowgraphImage refined = renderShadowgraph(scene.medium, a);
    const double ea = rms(refined.irradiance, exact);
    std::cout << "[Selfoc] adaptive from subdivision 1, tolerance " << tolerance << ": "
              << refined.tracedRays << " rays, RMS " << ea << ", " << refined.refinementLevels
              << " levels\n";
    EXPECT_NEAR(relClosure(refined.power), 0.0, 1e-12);
    if (refined.tracedRays > uniform.tracedRays) break;
    best = ea;
  }
  EXPECT_LT(best, eu);
}

TEST(BeamRefinement, SameImageForOneAndTwoThreads) {
  const SelfocScene scene;
  ShadowgraphConfig c = adaptive(scene.config(24), 2e-3, 3);
  c.execution.blockSize = 16;
  ShadowgraphImage img[2];
  for (int k = 0; k < 2; ++k) {
    c.execution.threads = k + 1;
    img[k] = renderShadowgraph(scene.medium, c);
  }
  ASSERT_GT(img[0].refinementLevels, 0);
  EXPECT_EQ(img[0].tracedRays, img[1].tracedRays);
  EXPECT_EQ(img[0].irradiance, img[1].irradiance);
  EXPECT_EQ(img[0].power.outside, img[1].power.outside);
}

TEST(BeamRefinement, LevelCapAndRayBudgetHold) {
  const SelfocScene scene;
  const ShadowgraphConfig c = scene.config(24);
  const ShadowgraphImage uniform = renderShadowgraph(scene.medium, c);
  for (int cap : {0, 1, 2}) {
    const ShadowgraphImage img = renderShadowgraph(scene.medium, adaptive(c, 1e-6, cap));
    EXPECT_EQ(img.refinementLevels, cap);
    if (cap == 0) {
      EXPECT_EQ(img.irradiance, uniform.irradiance);
    }
  }
  // A step budget that leaves room for `extra` rays beside the initial mesh.
  const Box box = scene.medium.bounds();
  const RenderWork w = estimateWork(c, {box.lo.x, box.lo.y, box.hi.x, box.hi.y}, box, 1);
  for (double extra : {0.0, 500.0, 3000.0}) {
    ShadowgraphConfig b = adaptive(c, 1e-6, 6);
    b.maxRaySteps = w.steps() + extra * (w.stepsPerRay + RenderWork::kLaunchSteps);
    const ShadowgraphImage img = renderShadowgraph(scene.medium, b);
    std::cout << "[budget] " << extra << " extra rays allowed: " << img.tracedRays - w.vertexRays
              << " traced\n";
    EXPECT_LE(double(img.tracedRays), w.vertexRays + extra);
    EXPECT_GE(double(img.tracedRays), w.vertexRays + 0.5 * extra);
    EXPECT_NEAR(relClosure(img.power), 0.0, 1e-12);
  }
}

TEST(BeamRefinement, SchlierenBothSourceModelsRefineAndClose) {
  const SelfocScene scene;
  ShadowgraphConfig c = scene.config(16);
  for (SourceModel model : {SourceModel::Analytic, SourceModel::Sampled}) {
    SchlierenSetup s;
    s.lens.focalLength = 1.0;
    s.cutoff.shape = CutoffShape::KnifeEdge;
    s.cutoff.blockedFraction = 0.5;
    s.source.shape = SourceShape::Slit;
    s.source.size = 0.05;
    s.source.model = model;
    s.source.samples = 8;
    const ShadowgraphImage uniform = renderSchlieren(scene.medium, c, s);
    ShadowgraphImage img[2];
    for (int k = 0; k < 2; ++k) {
      ShadowgraphConfig a = adaptive(c, 1e-3, 2);
      a.execution.threads = k + 1;
      img[k] = renderSchlieren(scene.medium, a, s);
    }
    std::cout << "[schlieren] " << (model == SourceModel::Analytic ? "analytic" : "sampled")
              << ": uniform " << uniform.tracedRays << " rays, adaptive " << img[0].tracedRays
              << "\n";
    EXPECT_GT(img[0].tracedRays, uniform.tracedRays);
    EXPECT_EQ(img[0].refinementLevels, 2);
    EXPECT_EQ(img[0].irradiance, img[1].irradiance);
    EXPECT_NEAR(relClosure(img[0].power), 0.0, 1e-12);
  }
}

TEST(BeamRefinement, SettingsAreChecked) {
  BeamRefinementSettings s;
  s.tolerance = 0;
  schlieren::testing::expectMentions(schlieren::testing::errorOf([&] { s.validate(); }),
                                     {"RefinementTolerance", "0"});
  s.tolerance = NAN;
  schlieren::testing::expectMentions(schlieren::testing::errorOf([&] { s.validate(); }),
                                     {"RefinementTolerance"});
  s.tolerance = 0.01;
  s.maxLevels = 13;
  schlieren::testing::expectMentions(schlieren::testing::errorOf([&] { s.validate(); }),
                                     {"MaxRefinementLevels", "0 .. 12", "13"});
  ShadowgraphConfig c;
  c.trace.stepSize = 1;
  c.refinement.maxLevels = -1;
  schlieren::testing::expectMentions(schlieren::testing::errorOf([&] { c.validate(); }),
                                     {"MaxRefinementLevels"});
}

// Linking a large mesh's beams and estimating all their errors took seconds
// on a thin image's mesh with no poll: both now stop within kBeamMeshPoll
// beams of a cancel (counted by the beams estimated).
TEST(BeamRefinement, LinkingAndEstimatesStopAtACancel) {
  struct Stop : ProgressObserver {
    int calls = 0;
    bool report(double) override {
      ++calls;
      return false;
    }
  };
  const double edge = 1.0 / 600;
  BeamMesh mesh = makeBeamMesh(0, 0, 1, 1, edge);
  ASSERT_GT(mesh.triangles.size(), 10 * kBeamMeshPoll);
  Stop linking;
  EXPECT_FALSE(BeamRefiner(mesh, &linking).complete());
  EXPECT_EQ(linking.calls, 1);
  const BeamRefiner refiner(mesh);
  ASSERT_TRUE(refiner.complete());
  // A curved landing map: every beam's Jacobian differs from its neighbours'.
  std::vector<Point2> film(mesh.vertexCount());
  for (std::size_t i = 0; i < film.size(); ++i)
    film[i] = {mesh.u[i] + 0.3 * mesh.u[i] * mesh.u[i], mesh.v[i] + 0.2 * mesh.u[i] * mesh.v[i]};
  const std::vector<std::uint8_t> fate(mesh.vertexCount(), 0);
  const LandedBeams landed{&film, &fate, nullptr, edge};
  auto estimated = [](const std::vector<double>& error) {
    return std::size_t(std::count_if(error.begin(), error.end(), [](double e) { return e > 0; }));
  };
  std::vector<double> error;
  Stop estimating;
  EXPECT_FALSE(beamErrors(mesh, refiner, landed, &estimating, error));
  EXPECT_EQ(estimating.calls, 1);
  EXPECT_LE(estimated(error), kBeamMeshPoll);
  ASSERT_TRUE(beamErrors(mesh, refiner, landed, nullptr, error));
  EXPECT_EQ(estimated(error), mesh.triangles.size());
  EXPECT_EQ(error, beamErrors(mesh, refiner, landed));
}
