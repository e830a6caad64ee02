#pragma once
// Samples without a value (masked, or lattice nodes no sample reaches) in a
// lattice held in pieces over MPI ranks, filled as one rank's
// schlieren::fillMaskedSamples fills the whole lattice, bit for bit: each
// rank sends rank 0 its owned masked samples and their valid neighbours'
// values, rank 0 fills those (fillMaskedNodes: the masked samples and their
// rim, not the whole lattice) and sends each rank the values of the masked
// samples of its piece and ghosts. Internal to the filter.
#include "SchlierenDistributed.h"
#include "SchlierenRefractiveIndex.h"

#include <array>
#include <string>
#include <vector>

namespace schlierenvtk {

// Collective over `exchange`. dims: the whole lattice's samples, in the order
// one rank fills them; piece: this rank's samples in that order (Offset, Dims,
// its owned OwnedLo..OwnedHi), `owned` false where it owns none; values and
// valid (non-zero: the sample has a value) over the piece, x fastest. Fills
// values where valid is 0. A failure (no valid sample at all, pieces that
// disagree) is agreed on: every rank throws it.
void FillMaskedOnRanks(ControllerExchange& exchange, const std::array<int, 3>& dims,
                       const PieceSamples& piece, bool owned, std::vector<double>& values,
                       const std::vector<unsigned char>& valid);

// A piece whose arrays carry a valid-sample mask: n read in the input's order
// with its masked samples left unfilled, for FillMaskedPiece.
struct MaskedPiece {
  bool Masked = false;     // this rank read a masked piece
  PieceSamples InputOrder; // its samples, in the input's order
  std::vector<unsigned char> Valid;
};

// n over the piece (`inputOrder`'s Dims, the arrays' order), recording the
// piece in `piece` (every sample valid where the arrays carry no mask); bad
// data throws as ComputeRefractiveIndex does.
std::vector<double> ReadMaskedPiece(const IndexArrays& arrays, const IndexSettings& settings,
                                    const PieceSamples& inputOrder, MaskedPiece& piece,
                                    std::string& warning);

// Collective: where any rank read a masked piece, the masked samples filled
// over the whole lattice (FillMaskedOnRanks) and n reversed along `reversed`
// into the traced order, as one rank's route does after its whole fill.
// True on a rank whose n was so completed.
bool FillMaskedPiece(ControllerExchange& exchange, const std::array<bool, 3>& reversed,
                     MaskedPiece& piece, std::vector<double>& n);

} // namespace schlierenvtk
