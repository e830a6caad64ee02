#pragma once
// The render's refinement rounds between the trace of the initial beam mesh
// and the deposit (included by ImagerImpl.h after the pass helpers): estimate
// each beam's error, bisect the worst, trace only the new vertices, repeat.
#include "schlieren/beams/BeamRefinement.h"
#include "schlieren/imager/Imager.h"
#include "schlieren/support/Memory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>
#include <sstream>

namespace schlieren {
namespace detail {

// A refined vertex's bytes: the ray, two beams, the edge maps, its error and
// share (measured: 360 at the peak of a refinement to level 4).
inline constexpr double kRefinedVertexBytes = 400;

// The vertices of the whole mesh: those each process owns, summed.
template <class M> double wholeVertices(const M& medium, const RenderPlan& plan) {
  std::vector<double> n{0.0};
  for (std::size_t i = 0; i < plan.mesh.vertexCount(); ++i)
    n[0] += plan.ownsVertex(i) ? 1.0 : 0.0;
  sumOverRanks(medium, n);
  return n[0];
}

// Rays refinement may add to each pass: what is left of the step budget
// (maxRaySteps) after the launched mesh and the source map, at the estimated
// cost of a ray, and what half the memory this process may have (its ulimit,
// SCHLIEREN_MEMORY_BUDGET) holds beside the render's estimate, whichever is
// less. The same on every process of a render: of the whole mesh, and the
// least memory any of them may have.
template <class M>
double refinementRayBudget(const M& medium, const ShadowgraphConfig& cfg, const RenderPlan& plan,
                           const Box& box, int directions) {
  const double vertices = wholeVertices(medium, plan);
  RenderWork w = estimateWork(cfg, plan.window, box, directions);
  w.vertexRays = std::max(w.vertexRays, vertices);
  const double perRay = w.stepsPerRay + RenderWork::kLaunchSteps;
  const double bySteps = (cfg.maxRaySteps - w.steps()) / perRay / w.directions;
  std::vector<double> least{-memoryAllowanceBytes()};
  maxOverRanks(medium, least);
  const double memory = -least[0];
  const double held = cfg.estimatedBytes(plan.window) + kRefinedVertexBytes * vertices;
  const double byMemory = memory > 0 ? (0.5 * memory - held) / kRefinedVertexBytes : vertices * 64;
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

// A double as an unsigned integer of the same order (not NaN).
inline std::uint64_t orderedBits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b >> 63 ? ~b : b | (std::uint64_t(1) << 63);
}

// Marks the beams whose error exceeds the tolerance below the level cap, at
// most `limit` of the whole mesh's (the largest errors first, ties to the
// lower centroid: v, then u), and returns how many of the whole mesh's it
// marked. A process marks its halo's beams as their owners do, so that its
// closure matches theirs. Where the limit binds, the cut is found digit by
// digit over the processes' own beams (64 sums per key), so that it is the
// one the whole mesh would have on one process.
template <class M>
double markOwned(const M& medium, const RenderPlan& plan, const std::vector<double>& error,
                 const BeamRefiner& refiner, const BeamRefinementSettings& rs, double limit,
                 std::vector<char>& marked) {
  const BeamMesh& mesh = plan.mesh;
  marked.assign(error.size(), 0);
  std::vector<std::uint32_t> candidates;
  for (std::size_t t = 0; t < error.size(); ++t)
    if (error[t] > rs.tolerance && refiner.level(t) < rs.maxLevels)
      candidates.push_back(std::uint32_t(t));
  auto ownedCount = [&](const std::vector<char>* only) {
    std::vector<double> n{0.0};
    for (std::uint32_t t : candidates)
      n[0] += plan.ownsBeam(t) && (!only || (*only)[t]) ? 1.0 : 0.0;
    sumOverRanks(medium, n);
    return n[0];
  };
  if (ownedCount(nullptr) > limit) {
    using Key = std::array<std::uint64_t, 3>;
    std::vector<Key> keys(candidates.size());
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const auto& q = mesh.triangles[candidates[c]];
      const double cv = (mesh.v[q[0]] + mesh.v[q[1]] + mesh.v[q[2]]) / 3.0;
      const double cu = (mesh.u[q[0]] + mesh.u[q[1]] + mesh.u[q[2]]) / 3.0;
      keys[c] = {orderedBits(error[candidates[c]]), orderedBits(-cv), orderedBits(-cu)};
    }
    // The limit-th largest key, one component at a time: `cut` holds the
    // components found, `above` how many owned keys already exceed them.
    Key cut{0, 0, 0};
    double above = 0;
    for (std::size_t d = 0; d < 3; ++d) {
      auto atLeast = [&](std::uint64_t x, bool strictly) {
        std::vector<double> n{0.0};
        for (std::size_t c = 0; c < candidates.size(); ++c) {
          if (!plan.ownsBeam(candidates[c])) continue;
          bool prefix = true;
          for (std::size_t e = 0; e < d && prefix; ++e)
            prefix = keys[c][e] == cut[e];
          n[0] += prefix && (strictly ? keys[c][d] > x : keys[c][d] >= x) ? 1.0 : 0.0;
        }
        sumOverRanks(medium, n);
        return n[0];
      };
      std::uint64_t x = 0;
      for (int bit = 63; bit >= 0; --bit) {
        const std::uint64_t trial = x | (std::uint64_t(1) << bit);
        if (above + atLeast(trial, false) >= limit) x = trial;
      }
      cut[d] = x;
      above += atLeast(x, true);
    }
    std::vector<std::uint32_t> kept;
    for (std::size_t c = 0; c < candidates.size(); ++c)
      if (keys[c] >= cut) kept.push_back(candidates[c]);
    candidates.swap(kept);
  }
  for (std::uint32_t t : candidates)
    marked[t] = 1;
  return ownedCount(&marked);
}

// The vertices of the whole mesh from `before` on (each process's own, summed).
template <class M>
double addedVertices(const M& medium, const RenderPlan& plan, std::size_t before) {
  std::vector<double> n{0.0};
  for (std::size_t i = before; i < plan.mesh.vertexCount(); ++i)
    n[0] += plan.ownsVertex(i) ? 1.0 : 0.0;
  sumOverRanks(medium, n);
  return n[0];
}

// Bisects the beams over the tolerance (and their closure), adding at most
// `left` vertices to the whole mesh: near the budget, a refinement that would
// exceed it is undone and half as many beams are marked.
template <class M>
void bisectWithin(const M& medium, RenderPlan& plan, const std::vector<double>& error,
                  const BeamRefinementSettings& rs, double left, BeamRefiner& refiner,
                  std::vector<char>& marked) {
  BeamMesh& mesh = plan.mesh;
  // A marked beam adds about 3 vertices, its closure a few more.
  double limit = std::floor(left / 3);
  const std::size_t before = mesh.vertexCount();
  for (;;) {
    const double n = markOwned(medium, plan, error, refiner, rs, limit, marked);
    if (n == 0) return;
    if (8.0 * n < left) {
      refiner.refine(marked);
      return;
    }
    const BeamMesh savedMesh = mesh;
    const BeamRefiner savedRefiner = refiner;
    refiner.refine(marked);
    if (addedVertices(medium, plan, before) <= left) return;
    mesh = savedMesh;
    refiner = savedRefiner;
    limit = std::floor(n / 2);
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
      bisectWithin(medium, plan, error, rs, left, refiner, marked);
      const double added = addedVertices(medium, plan, before);
      if (added == 0) {
        // Beams still to refine that no budget left room for.
        unrefined = std::size_t(markOwned(medium, plan, error, refiner, rs, HUGE_VAL, marked));
        break;
      }
      left -= added;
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
  tally.tracedRays += std::size_t(wholeVertices(medium, plan));
  std::vector<double> level{0.0};
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (plan.ownsBeam(t)) level[0] = std::max(level[0], double(refiner.level(t)));
  maxOverRanks(medium, level);
  tally.levels = std::max(tally.levels, int(level[0]));
  return true;
}

} // namespace detail
} // namespace schlieren
