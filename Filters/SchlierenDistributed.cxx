#include "SchlierenDistributed.h"

#include "vtkCommunicator.h"
#include "vtkDataObject.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkMultiProcessController.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Summation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace schlierenvtk {

namespace {
using SDDP = vtkStreamingDemandDrivenPipeline;

// A buffer MPI may read or write, also when empty.
double* Data(std::vector<double>& v) {
  static double none = 0;
  return v.empty() ? &none : v.data();
}
const double* Data(const std::vector<double>& v) {
  static const double none = 0;
  return v.empty() ? &none : v.data();
}

// The whole extent where the input has one; else no extent at all (a
// composite: the film's extent, which the pipeline copies upstream by
// default, would reach structured sources behind it).
void AskForTheWholeExtent(vtkInformation* inInfo) {
  if (inInfo->Has(SDDP::WHOLE_EXTENT())) {
    int whole[6];
    inInfo->Get(SDDP::WHOLE_EXTENT(), whole);
    inInfo->Set(SDDP::UPDATE_EXTENT(), whole, 6);
  } else {
    inInfo->Remove(SDDP::UPDATE_EXTENT());
  }
}

// The pipeline asks for piece `rank` of as many pieces as there are ranks
// (and there are several).
bool AskedForThisRanksPiece(vtkInformation* outInfo, vtkMultiProcessController* c) {
  const int ranks = c ? c->GetNumberOfProcesses() : 1;
  const int pieces = outInfo->Has(SDDP::UPDATE_NUMBER_OF_PIECES())
                         ? outInfo->Get(SDDP::UPDATE_NUMBER_OF_PIECES())
                         : 1;
  const int piece =
      outInfo->Has(SDDP::UPDATE_PIECE_NUMBER()) ? outInfo->Get(SDDP::UPDATE_PIECE_NUMBER()) : 0;
  return ranks >= 2 && pieces == ranks && piece == c->GetLocalProcessId();
}

// The padded coefficients this rank owns, in its own padded indices: each
// coefficient of the whole lattice is owned by one rank.
void OwnedCoefficients(const PieceSamples& s, std::array<std::size_t, 3>& lo,
                       std::array<std::size_t, 3>& hi) {
  const int pad = schlieren::SplineMedium<float>::padding();
  for (int a = 0; a < 3; ++a) {
    const int gl = s.OwnedLo[a] == 0 ? 0 : s.OwnedLo[a] + pad;
    const int gh = s.OwnedHi[a] == s.GlobalDims[a] ? s.GlobalDims[a] + 2 * pad : s.OwnedHi[a] + pad;
    lo[a] = std::size_t(gl - s.Offset[a]);
    hi[a] = std::size_t(gh - s.Offset[a]);
  }
}

} // namespace

Pieces PlanPieces(vtkInformation* outInfo, vtkInformation* inInfo, const schlieren::Scene& scene,
                  std::string& reason) {
  Pieces p;
  reason.clear();
  vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
  const int ranks = c ? c->GetNumberOfProcesses() : 1;
  if (inInfo->Has(SDDP::WHOLE_EXTENT())) {
    inInfo->Get(SDDP::WHOLE_EXTENT(), p.Whole);
  }
  if (!AskedForThisRanksPiece(outInfo, c)) {
    return p; // one rank, or each rank on its own (pvbatch --symmetric, piece 0 of 1)
  }
  vtkDataObject* input = inInfo->Get(vtkDataObject::DATA_OBJECT());
  // A rectilinear grid's coordinates come with its data: whether it is
  // evenly spaced is found on the pieces (vtkSchlierenImageFilter::RequestPieces);
  // a structured grid's pieces are curvilinear ones (SchlierenCurvilinearPieces.h).
  const bool curvilinear = input && input->IsA("vtkStructuredGrid");
  if (!input || !(input->IsA("vtkImageData") || input->IsA("vtkRectilinearGrid") || curvilinear) ||
      !inInfo->Has(SDDP::WHOLE_EXTENT())) {
    reason = "only vtkImageData, vtkRectilinearGrid and vtkStructuredGrid inputs are distributed "
             "yet (this input is " +
             std::string(input ? input->GetClassName() : "unknown") + ")";
  } else if (scene.medium.upsampling > 1) {
    reason = "Upsampling (a cosine series over the whole volume) is not distributed yet";
  } else if (scene.medium.gradient == schlieren::GradientMethod::Spectral) {
    reason = "the Spectral gradient (a cosine series over the whole volume) is not distributed yet";
  }
  if (!reason.empty()) {
    return p;
  }
  p.Controller = c;
  p.Rank = c->GetLocalProcessId();
  p.Ranks = ranks;
  const std::array<int, 3> cells{std::max(0, p.Whole[1] - p.Whole[0]),
                                 std::max(0, p.Whole[3] - p.Whole[2]),
                                 std::max(0, p.Whole[5] - p.Whole[4])};
  p.Owned = schlieren::splitPieces(cells, ranks, kPieceAlign);
  // One layer more than a curvilinear piece's: cell data's samples are the
  // cells' centres, a layer fewer than the points.
  p.Ghosts = curvilinear ? schlieren::CurvilinearFrame::kGhosts + 1 : kGhostLevels;
  return p;
}

bool CoversExtent(const int asked[6], const int got[6]) {
  for (int a = 0; a < 3; ++a) {
    if (got[2 * a] > asked[2 * a] || got[2 * a + 1] < asked[2 * a + 1]) {
      return false;
    }
  }
  return true;
}

void ThrowExtentShortfall(const Pieces& pieces, const int asked[6], const int got[6],
                          const std::string& held, const std::string& remedy) {
  std::ostringstream what;
  what << "rank " << pieces.Rank << "'s input holds the extent [" << got[0] << ", " << got[1]
       << "] x [" << got[2] << ", " << got[3] << "] x [" << got[4] << ", " << got[5]
       << "], not all of " << held << " it asked for, [" << asked[0] << ", " << asked[1] << "] x ["
       << asked[2] << ", " << asked[3] << "] x [" << asked[4] << ", " << asked[5]
       << "]: the filter upstream serves a split of its own" << remedy;
  throw schlieren::InvalidInput(what.str());
}

void RequestedExtent(const Pieces& pieces, int extent[6]) {
  const int cells[3] = {pieces.Whole[1] - pieces.Whole[0], pieces.Whole[3] - pieces.Whole[2],
                        pieces.Whole[5] - pieces.Whole[4]};
  const schlieren::PieceExtent& own = pieces.Owned[static_cast<std::size_t>(pieces.Rank)];
  for (int a = 0; a < 3; ++a) {
    if (own.empty()) {
      // One point, which the rank ignores: readers refuse an empty extent.
      extent[2 * a] = extent[2 * a + 1] = pieces.Whole[2 * a];
      continue;
    }
    // Cells [lo, hi) are points [lo, hi]; the ghosts are cells (and points) around.
    extent[2 * a] = pieces.Whole[2 * a] + std::max(0, own.lo[a] - pieces.Ghosts);
    extent[2 * a + 1] = pieces.Whole[2 * a] + std::min(cells[a], own.hi[a] + pieces.Ghosts);
  }
}

bool SplitsScattered(vtkInformation* outInfo, vtkInformation* inInfo) {
  if (!AskedForThisRanksPiece(outInfo, vtkMultiProcessController::GetGlobalController())) {
    return false;
  }
  // Structured grids (image, rectilinear, curvilinear) are read whole or by
  // extent (PlanPieces); the rest as pieces of cells.
  vtkDataObject* input = inInfo->Get(vtkDataObject::DATA_OBJECT());
  return input && !input->IsA("vtkImageData") && !input->IsA("vtkRectilinearGrid") &&
         !input->IsA("vtkStructuredGrid");
}

void RequestScatteredPiece(vtkInformation* outInfo, vtkInformation* inInfo) {
  // Blanked duplicates of cells on other ranks take no part, so no ghosts.
  // (A whole extent left from a structured source upstream is not the film's.)
  AskForTheWholeExtent(inInfo);
  inInfo->Set(SDDP::UPDATE_PIECE_NUMBER(), outInfo->Get(SDDP::UPDATE_PIECE_NUMBER()));
  inInfo->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), outInfo->Get(SDDP::UPDATE_NUMBER_OF_PIECES()));
  inInfo->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
}

void RequestPiece(vtkInformation* inInfo, const Pieces& pieces) {
  if (!pieces.Distributed()) {
    // Every ray may cross the whole volume: ask for all of it, as one piece
    // (piece-based readers would otherwise split it between ranks).
    AskForTheWholeExtent(inInfo);
    inInfo->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
    inInfo->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
    inInfo->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    return;
  }
  // The piece as an update extent that holds its ghosts: structured readers
  // (.vti, .pvti) read just that. A piece number would have the pipeline cut
  // it to its own split of the volume (vtkExtentTranslator's, not aligned
  // to the bricks), so the request is piece 0 of 1 of this extent.
  int extent[6];
  RequestedExtent(pieces, extent);
  inInfo->Set(SDDP::UPDATE_EXTENT(), extent, 6);
  inInfo->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
  inInfo->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
  inInfo->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
}

int ControllerExchange::rank() const {
  return this->C->GetLocalProcessId();
}

int ControllerExchange::size() const {
  return this->C->GetNumberOfProcesses();
}

std::vector<double> ControllerExchange::allGather(const std::vector<double>& mine) {
  std::vector<double> all(mine.size() * static_cast<std::size_t>(this->size()));
  this->C->AllGather(Data(mine), Data(all), static_cast<vtkIdType>(mine.size()));
  return all;
}

std::vector<double> ControllerExchange::allMax(const std::vector<double>& mine) {
  std::vector<double> out(mine.size());
  this->C->AllReduce(Data(mine), Data(out), static_cast<vtkIdType>(mine.size()),
                     vtkCommunicator::MAX_OP);
  return out;
}

std::vector<double> ControllerExchange::allSum(const std::vector<double>& mine) {
  std::vector<double> out(mine.size());
  this->C->AllReduce(Data(mine), Data(out), static_cast<vtkIdType>(mine.size()),
                     vtkCommunicator::SUM_OP);
  return out;
}

std::vector<double> ControllerExchange::scatter(int root,
                                                const std::vector<std::vector<double>>& parts,
                                                std::size_t length) {
  std::vector<double> send;
  const std::size_t n = static_cast<std::size_t>(this->size());
  std::vector<vtkIdType> lengths(n, 0), offsets(n, 0);
  if (this->rank() == root) {
    for (std::size_t r = 0; r < n; ++r) {
      offsets[r] = static_cast<vtkIdType>(send.size());
      lengths[r] = static_cast<vtkIdType>(parts[r].size());
      send.insert(send.end(), parts[r].begin(), parts[r].end());
    }
  }
  std::vector<double> got(length);
  this->C->ScatterV(Data(send), Data(got), lengths.data(), offsets.data(),
                    static_cast<vtkIdType>(length), root);
  return got;
}

std::vector<double> ControllerExchange::scatterV(int root, std::vector<double> send,
                                                 const std::vector<std::size_t>& lengths,
                                                 std::size_t length) {
  const std::size_t n = static_cast<std::size_t>(this->size());
  std::vector<vtkIdType> counts(n, 0), offsets(n, 0);
  if (this->rank() == root) {
    std::size_t at = 0;
    for (std::size_t r = 0; r < n; ++r) {
      offsets[r] = static_cast<vtkIdType>(at);
      counts[r] = static_cast<vtkIdType>(lengths[r]);
      at += lengths[r];
    }
  }
  std::vector<double> got(length);
  this->C->ScatterV(Data(send), Data(got), counts.data(), offsets.data(),
                    static_cast<vtkIdType>(length), root);
  return got;
}

std::vector<double> ControllerExchange::broadcast(int root, std::vector<double> values,
                                                  std::size_t length) {
  values.resize(length);
  this->C->Broadcast(Data(values), static_cast<vtkIdType>(length), root);
  return values;
}

std::vector<double> ControllerExchange::allGatherV(const std::vector<double>& mine,
                                                   const std::vector<std::size_t>& lengths) {
  std::vector<vtkIdType> counts(lengths.size()), offsets(lengths.size());
  std::size_t total = 0;
  for (std::size_t r = 0; r < lengths.size(); ++r) {
    offsets[r] = static_cast<vtkIdType>(total);
    counts[r] = static_cast<vtkIdType>(lengths[r]);
    total += lengths[r];
  }
  std::vector<double> all(total);
  this->C->AllGatherV(Data(mine), Data(all), static_cast<vtkIdType>(mine.size()), counts.data(),
                      offsets.data());
  return all;
}

std::vector<double> ControllerExchange::gatherV(int root, const std::vector<double>& mine) {
  const std::vector<double> lengths = this->allGather({double(mine.size())});
  std::vector<vtkIdType> counts(lengths.size()), offsets(lengths.size());
  std::size_t total = 0;
  for (std::size_t r = 0; r < lengths.size(); ++r) {
    offsets[r] = static_cast<vtkIdType>(total);
    counts[r] = static_cast<vtkIdType>(lengths[r]);
    total += static_cast<std::size_t>(lengths[r]);
  }
  std::vector<double> all(this->rank() == root ? total : 0);
  this->C->GatherV(Data(mine), Data(all), static_cast<vtkIdType>(mine.size()), counts.data(),
                   offsets.data(), root);
  return all;
}

std::vector<std::uint8_t> ControllerExchange::orOnRoot(int root,
                                                       const std::vector<std::uint8_t>& mine) {
  static const unsigned char none = 0;
  std::vector<std::uint8_t> out(this->rank() == root ? mine.size() : 0);
  unsigned char sink = 0;
  this->C->Reduce(mine.empty() ? &none : mine.data(), out.empty() ? &sink : out.data(),
                  static_cast<vtkIdType>(mine.size()), vtkCommunicator::BITWISE_OR_OP, root);
  return out;
}

std::vector<double> AllGatherAny(schlieren::PieceExchange& exchange,
                                 const std::vector<double>& mine) {
  std::vector<std::size_t> lengths;
  for (double n : exchange.allGather({double(mine.size())})) {
    lengths.push_back(std::size_t(n));
  }
  return exchange.allGatherV(mine, lengths);
}

void Agree(schlieren::PieceExchange& exchange, const std::string& problem) {
  // Each rank's message length (0: no problem), then the messages, one
  // character a value: every rank then reports the first failing rank's own.
  const std::string mine = problem.substr(0, kAgreedMessageChars);
  const std::vector<double> lengths = exchange.allGather({double(mine.size())});
  std::size_t first = lengths.size();
  for (std::size_t r = 0; r < lengths.size() && first == lengths.size(); ++r) {
    first = lengths[r] > 0 ? r : first;
  }
  if (first == lengths.size()) {
    return;
  }
  std::vector<std::size_t> counts(lengths.size());
  for (std::size_t r = 0; r < lengths.size(); ++r) {
    counts[r] = std::size_t(lengths[r]);
  }
  const std::vector<double> text =
      exchange.allGatherV(std::vector<double>(mine.begin(), mine.end()), counts);
  if (!problem.empty()) {
    throw schlieren::InvalidInput(problem);
  }
  std::size_t at = 0;
  for (std::size_t r = 0; r < first; ++r) {
    at += counts[r];
  }
  std::string theirs;
  for (std::size_t k = 0; k < counts[first]; ++k) {
    theirs += static_cast<char>(text[at + k]);
  }
  throw schlieren::InvalidInput("rank " + std::to_string(first) +
                                " could not render its piece: " + theirs + " (no rank renders)");
}

PieceSamples SamplesOf(const Pieces& pieces, const int extent[6], bool cells) {
  PieceSamples s;
  const schlieren::PieceExtent& own = pieces.Owned[static_cast<std::size_t>(pieces.Rank)];
  for (int a = 0; a < 3; ++a) {
    const int wholeCells = pieces.Whole[2 * a + 1] - pieces.Whole[2 * a];
    const int edge = cells ? 0 : 1;
    s.GlobalDims[a] = wholeCells + edge;
    s.Offset[a] = extent[2 * a] - pieces.Whole[2 * a];
    s.Dims[a] = std::max(0, extent[2 * a + 1] - extent[2 * a] + edge);
    s.OwnedLo[a] = own.lo[a];
    // Point data: the last piece along an axis owns the last point too.
    s.OwnedHi[a] = own.empty() ? own.lo[a] : own.hi[a] + (own.hi[a] == wholeCells ? edge : 0);
  }
  return s;
}

std::vector<schlieren::Box> OwnedBoxes(const Pieces& pieces, const schlieren::UniformGrid& grid,
                                       const schlieren::Box& global) {
  std::vector<schlieren::Box> boxes;
  for (const schlieren::PieceExtent& e : pieces.Owned) {
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    if (!e.empty()) {
      for (int a = 0; a < 3; ++a) {
        const int wholeCells = pieces.Whole[2 * a + 1] - pieces.Whole[2 * a];
        lo[a] = e.lo[a] == 0 ? global.lo[a] : grid.origin[a] + e.lo[a] * grid.spacing[a];
        hi[a] = e.hi[a] == wholeCells ? global.hi[a] : grid.origin[a] + e.hi[a] * grid.spacing[a];
      }
    }
    const schlieren::Box b{{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
    boxes.push_back(b);
  }
  return boxes;
}

void BoundarySum::AddPiece(const double* n, const PieceSamples& s) {
  const std::size_t slab = std::size_t(s.Dims[0]) * std::size_t(s.Dims[1]);
  for (int k = 0; k < s.Dims[2]; ++k) {
    this->AddSlab(n + std::size_t(k) * slab, k, s);
  }
}

void BoundarySum::AddSlab(const double* slab, int k, const PieceSamples& s) {
  const std::array<int, 3>& g = s.GlobalDims;
  const int gk = k + s.Offset[2];
  if (gk < s.OwnedLo[2] || gk >= s.OwnedHi[2]) {
    return;
  }
  const bool kFace = gk == 0 || gk == g[2] - 1;
  for (int j = s.OwnedLo[1]; j < s.OwnedHi[1]; ++j) {
    const double* row = slab + std::size_t(j - s.Offset[1]) * std::size_t(s.Dims[0]);
    const bool jFace = kFace || j == 0 || j == g[1] - 1;
    for (int i = s.OwnedLo[0]; i < s.OwnedHi[0]; ++i) {
      if (jFace || i == 0 || i == g[0] - 1) {
        this->Sum.add(row[i - s.Offset[0]]);
        this->Count += 1;
      }
    }
  }
}

double WholeBoundaryMean(schlieren::PieceExchange& exchange, const BoundarySum& mine) {
  constexpr std::size_t parts = schlieren::ExactSum::kParts;
  std::vector<double> send(parts + 1);
  const std::array<double, parts> p = mine.Sum.parts();
  std::copy(p.begin(), p.end(), send.begin());
  send[parts] = mine.Count;
  const std::vector<double> all = exchange.allGather(send);
  schlieren::ExactSum whole;
  double count = 0;
  for (std::size_t r = 0; r + parts < all.size(); r += parts + 1) {
    whole.add(schlieren::ExactSum::fromParts(all.data() + r));
    count += all[r + parts];
  }
  return count > 0 ? whole.value() / count : 1.0;
}

schlieren::DeflectionColumns WholeDeflectionColumns(schlieren::PieceExchange& exchange,
                                                    const schlieren::SplineMedium<float>& piece,
                                                    const PieceSamples& s,
                                                    const schlieren::UniformGrid& whole, int axis,
                                                    double ambient) {
  // A rank that owns nothing adds an empty range (zeros of the whole's size).
  std::array<std::size_t, 3> lo{0, 0, 0}, hi{0, 0, 0};
  if (s.OwnedHi[0] > s.OwnedLo[0]) {
    OwnedCoefficients(s, lo, hi);
  }
  double lowest = 0;
  std::vector<float> planes = piece.columnPlanes(whole, axis, lo, hi, lowest);
  // Maxima as doubles on the wire (each float exactly), the lowest negated.
  std::vector<double> mine(planes.begin(), planes.end());
  mine.push_back(-lowest);
  const std::vector<double> all = exchange.allMax(mine);
  for (std::size_t i = 0; i < planes.size(); ++i) {
    planes[i] = float(all[i]);
  }
  return schlieren::SplineMedium<float>::columnsFromPlanes(whole, axis, planes, -all.back(),
                                                           ambient);
}

double WholeDeflectionBound(schlieren::PieceExchange& exchange,
                            const schlieren::SplineMedium<float>* piece, const PieceSamples& s,
                            int axis, double ambient, double spacing) {
  const int pad = schlieren::SplineMedium<float>::padding();
  const std::size_t planes = std::size_t(s.GlobalDims[axis] + 2 * pad);
  std::vector<double> whole(3 * planes + 1, 0.0);
  if (piece && s.OwnedHi[0] > s.OwnedLo[0]) {
    std::array<std::size_t, 3> lo, hi;
    OwnedCoefficients(s, lo, hi);
    std::vector<double> planeMax[3];
    for (auto& m : planeMax) {
      m.assign(std::size_t(s.Dims[axis] + 2 * pad), 0.0);
    }
    double lowest = 0;
    piece->deflectionPlanes(axis, lo, hi, planeMax, lowest);
    for (int a = 0; a < 3; ++a) {
      for (std::size_t p = 0; p < planeMax[a].size(); ++p) {
        const std::size_t g = p + std::size_t(s.Offset[axis]);
        if (g < planes) {
          whole[std::size_t(a) * planes + g] = planeMax[a][p];
        }
      }
    }
    whole[3 * planes] = -lowest;
  }
  const std::vector<double> all = exchange.allMax(whole);
  std::vector<double> planeMax[3];
  for (std::size_t a = 0; a < 3; ++a) {
    planeMax[a].assign(all.begin() + std::ptrdiff_t(a * planes),
                       all.begin() + std::ptrdiff_t((a + 1) * planes));
  }
  return schlieren::SplineMedium<float>::deflectionFromPlanes(planeMax, -all[3 * planes], ambient,
                                                              spacing);
}

} // namespace schlierenvtk
