#pragma once
// vtkSchlierenImageFilter over MPI ranks: the piece of the volume each rank
// asks for (its share plus ghost layers), the ranks' exchange over ParaView's
// vtkMultiProcessController, and the whole volume's ambient index and
// deflection bound from the pieces. Internal to the filter.
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/rays/PieceTrace.h"
#include "schlieren/scene/Scene.h"
#include "schlieren/support/Summation.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

class vtkInformation;
class vtkMultiProcessController;

namespace schlierenvtk {

// Ghost layers around each piece: the float prefilter's direct form reaches
// 13 samples (kPrefilterReach), so 24 layers keep a piece's coefficients the
// whole volume's bit for bit to 11 samples past its owned box: an 8-cell step
// (LongestStep's largest) that leaves the box looks up 10 past it, and the
// bound of the brick it passes into reads the same. With 16, films on 3 and 4
// ranks differed from 1 rank's by up to 3.6e-7 where 8-cell steps crossed a cut.
constexpr int kGhostLevels = 24;
// Pieces start at multiples of the quiet bricks' edge, so each piece's bricks
// are the whole volume's.
constexpr int kPieceAlign = 8;

// How one request is spread over the ranks.
struct Pieces {
  vtkMultiProcessController* Controller = nullptr;
  int Rank = 0, Ranks = 1;
  int Whole[6] = {0, -1, 0, -1, 0, -1};      // the input's whole extent, points
  std::vector<schlieren::PieceExtent> Owned; // per rank, cells of the whole lattice
  // Ghost layers each rank reads: kGhostLevels, or a curvilinear piece's
  // (CurvilinearFrame::kGhosts, and one for cell data) for a structured grid.
  int Ghosts = kGhostLevels;
  bool Distributed() const { return this->Ranks > 1; }
};

// The ranks a request goes over: several where the pipeline asks for piece
// `rank` of as many pieces as the controller has processes and the input and
// the settings allow it; else one, with `reason` saying what is not
// distributed yet when there were several ranks.
Pieces PlanPieces(vtkInformation* outInfo, vtkInformation* inInfo, const schlieren::Scene& scene,
                  std::string& reason);

// Whether the request splits an unstructured or composite input over the
// ranks: several ranks, each asked for its own piece. Each rank then asks its
// input for its piece (RequestScatteredPiece) and the ranks gather the samples
// on rank 0 (SchlierenScatteredInput.h).
bool SplitsScattered(vtkInformation* outInfo, vtkInformation* inInfo);
void RequestScatteredPiece(vtkInformation* outInfo, vtkInformation* inInfo);

// Asks the input for this rank's cells and Ghosts more on every side
// (distributed), or for the whole extent as one piece.
void RequestPiece(vtkInformation* inInfo, const Pieces& pieces);

// The point extent this rank asked for (empty: a rank with no cells).
void RequestedExtent(const Pieces& pieces, int extent[6]);
// Whether extent `got` holds all of `asked`.
bool CoversExtent(const int asked[6], const int got[6]);
// Throws InvalidInput: this rank's input holds `got`, not all of `asked`
// (`held`: what was asked for, as "the piece and ..."), as an upstream
// filter that serves a split of its own gives; `remedy` follows.
[[noreturn]] void ThrowExtentShortfall(const Pieces& pieces, const int asked[6], const int got[6],
                                       const std::string& held, const std::string& remedy);

// MPI through the controller.
class ControllerExchange final : public schlieren::PieceExchange {
public:
  explicit ControllerExchange(vtkMultiProcessController* controller) : C(controller) {}
  int rank() const override;
  int size() const override;
  std::vector<double> allGather(const std::vector<double>& mine) override;
  std::vector<double> allMax(const std::vector<double>& mine) override;
  std::vector<double> allSum(const std::vector<double>& mine) override;
  std::vector<double> scatter(int root, const std::vector<std::vector<double>>& parts,
                              std::size_t length) override;
  std::vector<double> allGatherV(const std::vector<double>& mine,
                                 const std::vector<std::size_t>& lengths) override;
  // Every rank's `mine` on `root` in rank order (empty elsewhere).
  std::vector<double> gatherV(int root, const std::vector<double>& mine);
  // Rank r's `lengths[r]` values of `send` (root's, the ranks' parts in rank
  // order) on rank r, which expects `length` of them (`send` moved in, so
  // that root holds the parts once).
  std::vector<double> scatterV(int root, std::vector<double> send,
                               const std::vector<std::size_t>& lengths, std::size_t length);
  // Root's `values` (`length` of them) on every rank.
  std::vector<double> broadcast(int root, std::vector<double> values, std::size_t length);
  // The element-wise bitwise or over the ranks, on `root` (empty elsewhere).
  std::vector<std::uint8_t> orOnRoot(int root, const std::vector<std::uint8_t>& mine);

private:
  vtkMultiProcessController* C;
};

// Collective: every rank's `mine`, of any length, in rank order.
std::vector<double> AllGatherAny(schlieren::PieceExchange& exchange,
                                 const std::vector<double>& mine);

// Collective: throws InvalidInput on every rank when any rank's `problem` is
// not empty: its own message where it has one, else the first failing
// rank's (its first kAgreedMessageChars characters), so that rank 0 prints it.
constexpr std::size_t kAgreedMessageChars = 4000;
void Agree(schlieren::PieceExchange& exchange, const std::string& problem);

// Where a rank's samples sit in the whole lattice of samples (points or cells).
struct PieceSamples {
  std::array<int, 3> GlobalDims{0, 0, 0};                // the whole lattice's samples
  std::array<int, 3> Offset{0, 0, 0};                    // of the piece's first sample
  std::array<int, 3> Dims{0, 0, 0};                      // the piece's samples, ghosts included
  std::array<int, 3> OwnedLo{0, 0, 0}, OwnedHi{0, 0, 0}; // whole-lattice samples owned
  double samples() const { return double(Dims[0]) * double(Dims[1]) * double(Dims[2]); }
};
PieceSamples SamplesOf(const Pieces& pieces, const int extent[6], bool cells);

// The owned boxes of every rank in metres, within `global` (the whole
// medium's box); grid: the whole lattice's sample grid.
std::vector<schlieren::Box> OwnedBoxes(const Pieces& pieces, const schlieren::UniformGrid& grid,
                                       const schlieren::Box& global);

// n summed over the whole lattice's boundary samples that this rank owns,
// slab by slab of its piece (exactly: the ranks' parts add up to one rank's
// sum bit for bit, in any order).
struct BoundarySum {
  schlieren::ExactSum Sum;
  double Count = 0;
  // slab: n over the piece's slab k (its own index, ghosts included).
  void AddSlab(const double* slab, int k, const PieceSamples& s);
  // n over the whole piece, ghosts included (s.Dims samples, x fastest).
  void AddPiece(const double* n, const PieceSamples& s);
};

// Collective: the mean of n over the whole lattice's boundary samples.
double WholeBoundaryMean(schlieren::PieceExchange& exchange, const BoundarySum& mine);

// Collective: the whole medium's deflection bound along `axis` from the pieces.
double WholeDeflectionBound(schlieren::PieceExchange& exchange,
                            const schlieren::SplineMedium<float>* piece, const PieceSamples& s,
                            int axis, double ambient, double spacing);

// Collective: the whole medium's column bounds across `axis` from the pieces
// (what a window's launch follows), the same as one rank's; whole: the whole
// lattice's sample grid.
schlieren::DeflectionColumns WholeDeflectionColumns(schlieren::PieceExchange& exchange,
                                                    const schlieren::SplineMedium<float>& piece,
                                                    const PieceSamples& s,
                                                    const schlieren::UniformGrid& whole, int axis,
                                                    double ambient);

} // namespace schlierenvtk
