#pragma once
// An unstructured or composite input over several ranks reconstructed in
// pieces: each rank fits the lattice nodes of its own piece and ghosts
// (schlieren::fitLatticePiece) from the samples whose support reaches them,
// which the ranks send each other, so that no rank holds every sample nor
// the whole lattice, and each node's fit is the one rank's bit for bit (the
// same samples in the same canonical order, the same reference and node
// positions); graded meshes on nested levels alike (SchlierenGradedPieces.h;
// with solid bodies they take the one lattice, as on one rank). Levels whose
// level 0 is too small to cut, and level cells no sample reaches, stay on the
// rank-0 route (Gather), which says why in its field data. Internal to the
// filter.
#include "SchlierenDistributed.h"
#include "SchlierenGradedPieces.h"
#include "SchlierenScatteredInput.h"

#include "schlieren/render/Render.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace schlierenvtk {

struct ScatteredPieces {
  bool Fitted = false;        // false: render on the rank-0 route, for `Reason`
  std::string Reason;         // why not (rank 0), for the field data
  schlieren::SampleGrid Grid; // the reconstruction's lattice, as the core plans it
  double Ambient = 1;         // the whole lattice's boundary mean
  std::vector<double> N;      // n over this rank's piece and ghosts
  // Solid bodies: whether the lattice holds any (every rank), and this
  // rank's piece's marks (1 inside a body, as N's nodes).
  bool Bodies = false;
  std::vector<std::uint8_t> Solid;
  // Every rank's samples held and nodes fitted, then the whole input's
  // samples and lattice nodes (on every rank).
  std::vector<double> Held;
  double WholeSamples = 0, WholeNodes = 0;
  // A graded mesh: its levels' pieces (Levels.Fitted), not a lattice.
  GradedPieces Levels;
};

// Collective over the ranks of `exchange` (each holding its own cells): the
// lattice fitted in pieces where the input allows it. `warn`: what the user
// is told (rank 0), once the pieces are fitted.
ScatteredPieces FitScatteredPieces(ControllerExchange& exchange, ScatteredInput& source,
                                   const schlieren::Scene& scene,
                                   const std::function<void(const std::string&)>& warn);

// Collective: the mean of every rank's sample values (`count` in all),
// summed exactly: fitReference of the whole's samples, to the bit.
double WholeMean(schlieren::PieceExchange& exchange, const schlieren::ScatteredSamples& mine,
                 double count);

// Collective: each rank's samples sent to the ranks `targets` names for
// each (appended to its vector), every rank's received samples returned in
// canonical order. `sentSamples`, `sentBytes`: this rank's to the others
// (the samples counted where `countSamples`).
schlieren::ScatteredSamples
RouteSamples(ControllerExchange& exchange, const schlieren::ScatteredSamples& mine,
             const std::function<void(std::size_t, std::vector<int>&)>& targets, bool countSamples,
             double& sentSamples, double& sentBytes);

// The lattice's piece for rank `rank` with its ghosts, as a uniform volume's
// pieces are cut (LatticePieces in SchlierenRenderPieces.cxx); `owns`: it
// owns cells.
Pieces LatticePiecesOf(const schlieren::UniformGrid& lattice, int ranks, int rank);
PieceSamples LatticePieceOf(Pieces pieces, int rank, bool& owns);

} // namespace schlierenvtk
