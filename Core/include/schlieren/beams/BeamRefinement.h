#pragma once
// A-posteriori refinement of the beam mesh: the render traces a coarse mesh,
// estimates each beam's error on the film from what the trace gave, bisects
// the beams whose estimate exceeds the tolerance, traces only the new
// vertices, and repeats. Newest-vertex bisection with closure keeps the mesh
// conforming (no hanging vertex, no crack) and never bisects a beam past the
// depth of the one that asked for it.
#include "schlieren/beams/BeamMesh.h"
#include "schlieren/beams/BeamRefinementSettings.h"
#include "schlieren/support/Point2.h"

#include <array>
#include <cstdint>
#include <vector>

namespace schlieren {

// The beam mesh with what bisection needs: each beam's depth (bisections
// since the initial mesh), the beams across its edges (so closure finds the
// neighbour, and an edge's midpoint, its new ray, is made once), and each
// beam's refinement edge.
class BeamRefiner {
public:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  // `progress`, if given, is asked every kBeamMeshPoll beams linked whether
  // to go on (report(0)); once it says no, complete() is false and the
  // refiner must not be used.
  explicit BeamRefiner(BeamMesh& mesh, ProgressObserver* progress = nullptr);
  bool complete() const { return complete_; }
  // Whether the neighbours were read from an unrefined lattice's strips
  // (else found from the edges' vertices).
  bool fromLattice() const { return fromLattice_; }

  // Bisects each marked beam until its level rises by one, and its
  // neighbours as closure needs (never past that depth). New vertices are
  // appended to the mesh; a bisected beam's first child takes its index and
  // the others are appended, all in an order fixed by the marks alone.
  void refine(const std::vector<char>& marked);

  // The beams bisected or made since clearChanged(), sorted, each once; and
  // those with their neighbours (whose error estimates they enter).
  std::vector<std::uint32_t> changed() const;
  std::vector<std::uint32_t> affected() const;
  void clearChanged() { changed_.clear(); }

  // Levels a beam has completed: two bisections each.
  int level(std::size_t t) const { return depth_[t] / 2; }
  int maxDepth() const;
  std::uint8_t depth(std::size_t t) const { return depth_[t]; }
  int maxLevel() const;
  // The beams across edges (q0, q1), (q1, q2), (q2, q0) of beam t (edge k
  // runs from q[k] to q[k+1]), kNone on the aperture's rim.
  std::array<std::uint32_t, 3> neighbours(std::size_t t) const { return across_[t]; }

private:
  std::uint32_t longestEdge(std::uint32_t t) const; // 0, 1, 2: edge (q[k], q[k+1])
  std::uint32_t across(std::uint32_t t) const;      // the beam across t's refinement edge
  std::array<std::uint32_t, 3> ordered(std::uint32_t t) const; // from the refinement edge
  void bisect(std::uint32_t t, std::vector<std::uint32_t>& work);

  BeamMesh* mesh_;
  std::vector<std::uint8_t> depth_, target_, edge_;
  std::vector<std::uint32_t> changed_;               // beams bisected or made (may repeat)
  std::vector<std::array<std::uint32_t, 3>> across_; // per beam, as neighbours()
  bool complete_ = true;
  bool fromLattice_ = false;
};

// What a render knows of one beam's vertices after their trace.
struct LandedBeams {
  const std::vector<Point2>* film = nullptr;       // landing points, film metres
  const std::vector<std::uint8_t>* fate = nullptr; // 0 landed, else blocked, lost or failed
  const std::vector<double>* share = nullptr;      // passing share per beam, or null (all 1)
  double pixel = 1;                                // the film's smaller pixel side, m
};

// Each beam's estimated irradiance error on the film (units of the
// undisturbed background): its irradiance E times how far the piecewise
// affine landing map strays from the true one within it, in pixels, which
// the jump of the map's Jacobian to its neighbours measures; plus, where the
// passing share changes between neighbours, E times that change times the
// beam's size in pixels. Infinite (always refined) where its vertices met
// different fates, its orientation differs from a neighbour's (a fold runs
// through it) or it collapsed to a point (a caustic).
std::vector<double> beamErrors(const BeamMesh& mesh, const BeamRefiner& refiner,
                               const LandedBeams& landed);
// The same for `beams` only, into error (resized to the mesh's beams; the
// others keep their values): after a refinement, its affected() beams.
// `progress`, if given, is asked every kBeamMeshPoll beams whether to go on
// (report(0)); false if it said no (error then holds only part of them).
bool updateBeamErrors(const BeamMesh& mesh, const BeamRefiner& refiner, const LandedBeams& landed,
                      const std::vector<std::uint32_t>& beams, std::vector<double>& error,
                      ProgressObserver* progress = nullptr);
// Every beam's, as beamErrors, polling `progress` as updateBeamErrors does.
bool beamErrors(const BeamMesh& mesh, const BeamRefiner& refiner, const LandedBeams& landed,
                ProgressObserver* progress, std::vector<double>& error);

} // namespace schlieren
