#pragma once
// The render's refinement rounds between the trace of the initial beam mesh
// and the deposit (included by ImagerImpl.h after the pass helpers): estimate
// each beam's error, bisect the worst, trace only the new vertices, repeat.
#include "schlieren/beams/BeamRefinement.h"
#include "schlieren/imager/Imager.h"
#include "schlieren/support/Memory.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <sstream>

namespace schlieren {
namespace detail {

// A refined vertex's bytes: the ray, two beams, the edge maps, its error and
// share (measured: 360 at the peak of a refinement to level 4).
inline constexpr double kRefinedVertexBytes = 400;

// Rays refinement may add to each pass: what is left of the step budget
// (maxRaySteps) after the launched mesh and the source map, at the estimated
// cost of a ray, and what half the memory this process may have (its ulimit,
// SCHLIEREN_MEMORY_BUDGET) holds beside the render's estimate, whichever is
// less.
inline double refinementRayBudget(const ShadowgraphConfig& cfg, const RenderPlan& plan,
                                  const Box& box, int directions) {
  RenderWork w = estimateWork(cfg, plan.window, box, directions);
  w.vertexRays = std::max(w.vertexRays, double(plan.mesh.vertexCount()));
  const double perRay = w.stepsPerRay + RenderWork::kLaunchSteps;
  const double bySteps = (cfg.maxRaySteps - w.steps()) / perRay / w.directions;
  const double memory = memoryAllowanceBytes();
  const double held =
      cfg.estimatedBytes(plan.window) + kRefinedVertexBytes * double(plan.mesh.vertexCount());
  const double byMemory = memory > 0 ? (0.5 * memory - held) / kRefinedVertexBytes
                                     : double(plan.mesh.vertexCount()) * 64;
  return std::max(0.0, std::min(bySteps, byMemory));
}

// The plan's beams set to `mesh` (a pass's refinement starts from the initial mesh).
inline void setBeams(RenderPlan& plan, const BeamMesh& mesh) {
  plan.mesh = mesh;
  plan.beamArea.resize(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    plan.beamArea[t] = mesh.area(t);
}

struct RefinementTally {
  std::size_t tracedRays = 0; // all passes' vertex rays
  int levels = 0;             // the deepest level any pass reached
  // Beams left over the tolerance and under the level cap when the budget
  // stopped a pass's refinement (the largest over the passes), and that budget.
  std::size_t unrefined = 0;
  double budget = 0;
};

// Bisects the beams over the tolerance (and their closure), adding at most
// `left` vertices: near the budget, a refinement that would exceed it is
// undone and half as many beams are marked.
inline void bisectWithin(const std::vector<double>& error, const BeamRefinementSettings& rs,
                         double left, BeamMesh& mesh, BeamRefiner& refiner,
                         std::vector<char>& marked) {
  // A marked beam adds about 3 vertices, its closure a few more.
  std::size_t limit = std::size_t(left / 3);
  const std::size_t before = mesh.vertexCount();
  for (;;) {
    const std::size_t n = markBeams(error, refiner, rs.tolerance, rs.maxLevels, limit, marked);
    if (n == 0) return;
    if (8.0 * double(n) < left) {
      refiner.refine(marked);
      return;
    }
    const BeamMesh savedMesh = mesh;
    const BeamRefiner savedRefiner = refiner;
    refiner.refine(marked);
    if (double(mesh.vertexCount() - before) <= left) return;
    mesh = savedMesh;
    refiner = savedRefiner;
    limit = n / 2;
  }
}

// Refines plan's beam mesh for one pass traced along `dir` into vr (its
// initial vertices already traced) until no beam's estimated error exceeds
// the tolerance, the level cap or `rayBudget` new rays. `share(t)` is beam
// t's passing share (1 for a shadowgraph). False if cancelled.
template <class M, class Classify, class Share>
bool refineBeams(const M& medium, const ShadowgraphConfig& cfg, RenderPlan& plan, const Vec3& dir,
                 ProgressObserver* progress, BatchStats& stats, VertexResult& vr,
                 const Classify& classify, const Share& share, double rayBudget,
                 RefinementTally& tally) {
  const BeamRefinementSettings& rs = cfg.refinement;
  BeamMesh& mesh = plan.mesh;
  // Rounds report no progress of their own (how many there are is not known)
  // but honour a cancel, also while the refiner links the beams and the first
  // round estimates them all (seconds on a large mesh).
  ProgressSpan hold(progress, 1.0, 1.0);
  BeamRefiner refiner(mesh, hold.get());
  if (!refiner.complete()) return false;
  std::vector<std::uint8_t> fate;
  std::vector<double> shares;
  std::vector<char> marked;
  const LandedBeams landed{&vr.film, &fate, &shares, std::min(plan.pixels.du, plan.pixels.dv)};
  double left = std::floor(rayBudget);
  std::vector<double> error;
  std::size_t unrefined = 0;
  try {
    for (int round = 0; round <= 2 * rs.maxLevels + 1; ++round) {
      // Only what the last refinement changed: new vertices' fates, the
      // bisected and new beams' shares, and the errors of those beams and of
      // their neighbours (the others' estimates depend on nothing that moved).
      const std::size_t oldVertices = fate.size();
      fate.resize(vr.fate.size());
      for (std::size_t i = oldVertices; i < fate.size(); ++i)
        fate[i] = std::uint8_t(vr.fate[i]);
      shares.resize(mesh.triangles.size());
      if (round == 0) {
        for (std::size_t t = 0; t < shares.size(); ++t)
          shares[t] = share(t);
        if (!beamErrors(mesh, refiner, landed, hold.get(), error)) return false;
      } else {
        for (std::uint32_t t : refiner.changed())
          shares[t] = share(t);
        if (!updateBeamErrors(mesh, refiner, landed, refiner.affected(), error, hold.get()))
          return false;
      }
      refiner.clearChanged();
      const std::size_t before = mesh.vertexCount();
      bisectWithin(error, rs, left, mesh, refiner, marked);
      if (mesh.vertexCount() == before) {
        // Beams still to refine that no budget left room for.
        unrefined = markBeams(error, refiner, rs.tolerance, rs.maxLevels, error.size(), marked);
        break;
      }
      left -= double(mesh.vertexCount() - before);
      plan.beamArea.resize(mesh.triangles.size());
      for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        plan.beamArea[t] = mesh.area(t); // every beam: bisected ones keep their index
      if (!traceVertices(medium, cfg, plan, dir, hold.get(), stats, vr, classify, before))
        return false;
    }
  } catch (const std::bad_alloc&) {
    std::ostringstream what;
    what << "the refined beam mesh of " << mesh.vertexCount() << " rays (RefinementTolerance "
         << rs.tolerance << ", MaxRefinementLevels " << rs.maxLevels
         << "; raise the first or lower the second)";
    throwOutOfMemory(what.str(),
                     cfg.estimatedBytes() + kRefinedVertexBytes * double(mesh.vertexCount()));
  }
  if (unrefined > tally.unrefined) {
    tally.unrefined = unrefined;
    tally.budget = rayBudget;
  }
  tally.tracedRays += mesh.vertexCount();
  tally.levels = std::max(tally.levels, refiner.maxLevel());
  return true;
}

} // namespace detail
} // namespace schlieren
