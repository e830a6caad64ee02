#include "SchlierenScatteredPieces.h"

#include "SchlierenMaskedPieces.h"

#include "vtkMultiProcessController.h"

#include "schlieren/medium/GradedLevels.h"
#include "schlieren/medium/SolidBodies.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Memory.h"
#include "schlieren/support/Summation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <sstream>
#include <string>
#include <utility>

namespace schlierenvtk {

namespace {

// A sample as sent: position, sides, volume, value.
constexpr std::size_t kSampleWords = 8;

std::uint64_t Bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// Collective: the k-th smallest (from 0) of every rank's positive `mine`,
// exactly as one rank's nth_element finds it: a bisection on the doubles'
// bits (their order for positive values), counting over the ranks.
double KthSmallest(schlieren::PieceExchange& exchange, std::vector<double> mine, double k) {
  std::vector<std::uint64_t> bits(mine.size());
  for (std::size_t i = 0; i < mine.size(); ++i)
    bits[i] = Bits(mine[i]);
  std::sort(bits.begin(), bits.end());
  std::uint64_t lo = 0, hi = Bits(INFINITY);
  while (lo < hi) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    const double below = double(std::upper_bound(bits.begin(), bits.end(), mid) - bits.begin());
    double total = 0;
    for (double c : exchange.allGather({below}))
      total += c;
    if (total >= k + 1) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  double x;
  std::memcpy(&x, &lo, sizeof x);
  return x;
}

// This rank's part of the whole lattice's node box for each rank's piece.
schlieren::NodeBox BoxOf(const PieceSamples& s) {
  return schlieren::NodeBox{s.Offset, s.Dims};
}

// Collective: each rank's samples whose support reaches its piece (`boxes`,
// per rank; ranks not in `owns`: none), in canonical order.
schlieren::ScatteredSamples
Route(ControllerExchange& exchange, const schlieren::ScatteredSamples& mine,
      const schlieren::UniformGrid& lattice, const std::vector<schlieren::NodeBox>& boxes,
      const std::vector<char>& owns, bool countSamples, double& sentSamples, double& sentBytes) {
  const auto targets = [&](std::size_t i, std::vector<int>& to) {
    long lo[3], hi[3];
    if (!schlieren::sampleCoversNodes(mine, i, lattice, lo, hi)) return;
    for (std::size_t r = 0; r < boxes.size(); ++r) {
      if (!owns[r]) continue;
      bool meets = true;
      for (std::size_t a = 0; a < 3 && meets; ++a)
        meets = hi[a] >= boxes[r].lo[a] && lo[a] < boxes[r].lo[a] + boxes[r].dims[a];
      if (meets) to.push_back(int(r));
    }
  };
  return RouteSamples(exchange, mine, targets, countSamples, sentSamples, sentBytes);
}

// Collective: rank 0's solid marks (`solid`, the whole lattice's) cut to each
// rank's piece and ghosts (`boxes`), eight marks a value on the wire.
std::vector<std::uint8_t> SolidOfPieces(ControllerExchange& exchange,
                                        std::vector<std::uint8_t> solid,
                                        const std::array<int, 3>& dims,
                                        const std::vector<schlieren::NodeBox>& boxes,
                                        const std::vector<char>& owns) {
  const auto count = [](const schlieren::NodeBox& b) {
    return std::size_t(b.dims[0]) * std::size_t(b.dims[1]) * std::size_t(b.dims[2]);
  };
  std::vector<std::size_t> lengths(boxes.size(), 0);
  std::vector<double> send;
  for (std::size_t r = 0; r < boxes.size(); ++r) {
    lengths[r] = owns[r] ? (count(boxes[r]) + 7) / 8 : 0;
    if (exchange.rank() != 0 || !owns[r]) continue;
    std::vector<std::uint8_t> bytes(8 * lengths[r], 0);
    const schlieren::NodeBox& b = boxes[r];
    std::size_t at = 0;
    for (int k = 0; k < b.dims[2]; ++k)
      for (int j = 0; j < b.dims[1]; ++j) {
        const std::size_t row =
            std::size_t(b.lo[0]) +
            std::size_t(dims[0]) *
                (std::size_t(b.lo[1] + j) + std::size_t(dims[1]) * std::size_t(b.lo[2] + k));
        std::memcpy(&bytes[at], &solid[row], std::size_t(b.dims[0]));
        at += std::size_t(b.dims[0]);
      }
    const std::size_t from = send.size();
    send.resize(from + lengths[r]);
    std::memcpy(&send[from], bytes.data(), bytes.size());
  }
  solid = {};
  const std::size_t mine = lengths[std::size_t(exchange.rank())];
  const std::vector<double> got = exchange.scatterV(0, std::move(send), lengths, mine);
  if (!owns[std::size_t(exchange.rank())]) return {};
  std::vector<std::uint8_t> marks(count(boxes[std::size_t(exchange.rank())]));
  std::memcpy(marks.data(), got.data(), marks.size());
  return marks;
}

} // namespace

double WholeMean(schlieren::PieceExchange& exchange, const schlieren::ScatteredSamples& mine,
                 double count) {
  schlieren::ExactSum sum;
  for (double v : mine.value)
    sum.add(v);
  const auto parts = sum.parts();
  const std::vector<double> all =
      exchange.allGather(std::vector<double>(parts.begin(), parts.end()));
  schlieren::ExactSum whole;
  for (std::size_t at = 0; at + parts.size() <= all.size(); at += parts.size())
    whole.add(schlieren::ExactSum::fromParts(&all[at]));
  return count > 0 ? whole.value() / count : 0.0;
}

schlieren::ScatteredSamples
RouteSamples(ControllerExchange& exchange, const schlieren::ScatteredSamples& mine,
             const std::function<void(std::size_t, std::vector<int>&)>& targets, bool countSamples,
             double& sentSamples, double& sentBytes) {
  const int ranks = exchange.size();
  std::vector<std::vector<double>> parts(static_cast<std::size_t>(ranks));
  std::vector<int> to;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    to.clear();
    targets(i, to);
    for (int r : to) {
      std::vector<double>& part = parts[std::size_t(r)];
      part.insert(part.end(), &mine.position[3 * i], &mine.position[3 * i] + 3);
      part.insert(part.end(), &mine.extent[3 * i], &mine.extent[3 * i] + 3);
      part.push_back(mine.volume[i]);
      part.push_back(mine.value[i]);
    }
  }
  std::vector<double> got;
  for (int r = 0; r < ranks; ++r) {
    if (r != exchange.rank()) {
      if (countSamples) sentSamples += double(parts[std::size_t(r)].size() / kSampleWords);
      sentBytes += 8.0 * double(parts[std::size_t(r)].size());
    }
    std::vector<double> in = exchange.gatherV(r, parts[std::size_t(r)]);
    parts[std::size_t(r)] = {};
    if (r == exchange.rank()) got = std::move(in);
  }
  schlieren::ScatteredSamples s = mine.sameSettings();
  const std::size_t n = got.size() / kSampleWords;
  s.position.reserve(3 * n);
  s.extent.reserve(3 * n);
  s.volume.reserve(n);
  s.value.reserve(n);
  for (std::size_t at = 0; at + kSampleWords <= got.size(); at += kSampleWords) {
    s.position.insert(s.position.end(), &got[at], &got[at] + 3);
    s.extent.insert(s.extent.end(), &got[at + 3], &got[at + 6]);
    s.volume.push_back(got[at + 6]);
    s.value.push_back(got[at + 7]);
  }
  SortCanonically(s);
  return s;
}

Pieces LatticePiecesOf(const schlieren::UniformGrid& lattice, int ranks, int rank) {
  Pieces p;
  p.Controller = vtkMultiProcessController::GetGlobalController();
  p.Rank = rank;
  p.Ranks = ranks;
  std::array<int, 3> cells{};
  for (int a = 0; a < 3; ++a) {
    p.Whole[2 * a] = 0;
    p.Whole[2 * a + 1] = lattice.dims[std::size_t(a)] - 1;
    cells[std::size_t(a)] = lattice.dims[std::size_t(a)] - 1;
  }
  p.Owned = schlieren::splitPieces(cells, p.Ranks, kPieceAlign);
  return p;
}

PieceSamples LatticePieceOf(Pieces pieces, int rank, bool& owns) {
  pieces.Rank = rank;
  owns = !pieces.Owned[static_cast<std::size_t>(rank)].empty();
  int extent[6];
  RequestedExtent(pieces, extent);
  return SamplesOf(pieces, extent, false);
}

ScatteredPieces FitScatteredPieces(ControllerExchange& exchange, ScatteredInput& source,
                                   const schlieren::Scene& scene,
                                   const std::function<void(const std::string&)>& warn) {
  ScatteredPieces out;
  const bool root = exchange.rank() == 0;
  const schlieren::ReconstructionSettings& asked = scene.medium.reconstruction;
  std::string samplesWarning;
  schlieren::ScatteredSamples mine = source.Spread(exchange, scene, samplesWarning);
  mine.degree = asked.degree;
  schlieren::SampleGrid grid = source.SpreadGrid();
  // The flat axes from every rank's samples (extremes exact under max).
  double lo[3], hi[3];
  schlieren::positionExtremes(mine, lo, hi);
  const std::vector<double> extremes =
      exchange.allMax({-lo[0], -lo[1], -lo[2], hi[0], hi[1], hi[2]});
  const double least[3] = {-extremes[0], -extremes[1], -extremes[2]};
  mine.setShape(grid.bounds, least, &extremes[3]);
  double count = 0;
  for (double c : exchange.allGather({double(mine.size())}))
    count += c;
  // The spacing (and whether the mesh is graded) as one rank's median finds it.
  std::vector<double> length(mine.size());
  for (std::size_t i = 0; i < mine.size(); ++i)
    length[i] = schlieren::sampleSpacing(mine, i);
  const bool given = asked.spacing > 0;
  const double typical = given ? 0.0 : KthSmallest(exchange, length, std::floor(count / 2));
  // Levels where asked for, or (as one rank decides) where the spacings
  // differ a lot and the spacing is the data's own.
  bool levels = asked.levels >= 2;
  if (!given && asked.levels == 0) {
    const double fine = KthSmallest(exchange, length, std::floor(count / 20));
    levels = fine < typical / schlieren::kGradedSpread;
  }
  length = {};
  const double spacing = given ? asked.spacing * scene.lengthScale : typical;
  std::string problem;
  schlieren::UniformGrid lattice;
  try {
    lattice = schlieren::reconstructionLattice(grid.bounds, spacing);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  // Gaps in the mesh (solid bodies, gas gaps) are classified on the whole
  // lattice's coverage, on rank 0, as one rank classifies them.
  std::string overlap, gapsText;
  schlieren::SolidClassification gaps;
  {
    const std::vector<std::uint8_t> covered = source.CoverageOnRoot(exchange, lattice, overlap);
    if (root) {
      gaps = schlieren::classifyGaps(lattice.dims, covered, asked.solidBodies, scene.viewAxis / 2);
      gapsText = schlieren::gapsWarning(gaps, asked.solidBodies);
    }
  }
  const bool bodies = exchange.allMax({double(gaps.bodies)})[0] > 0;
  std::string reducedText; // the lattice's fit, as one rank says it: before the gaps
  const auto tell = [&] {
    if (!root || !warn) return;
    if (!samplesWarning.empty()) warn(samplesWarning);
    if (!overlap.empty()) warn(overlap);
    if (!reducedText.empty()) warn(reducedText);
    if (!gapsText.empty()) warn(gapsText);
  };
  if (levels && !bodies) {
    const double reference = WholeMean(exchange, mine, count);
    const int most = asked.levels >= 2 ? asked.levels : schlieren::kMaxGradedLevels;
    out.Levels =
        FitGradedPieces(exchange, std::move(mine), grid.bounds, spacing, most, reference, grid.kind,
                        source.HasCellSamplesOnly(), source.SentSamples, source.SentBytes);
    if (!out.Levels.Fitted) {
      out.Reason = out.Levels.Reason;
      return out;
    }
    reducedText = out.Levels.ReducedText;
    tell();
    out.Fitted = true;
    out.Grid = grid;
    out.Held = out.Levels.Held;
    out.WholeSamples = count;
    out.WholeNodes = schlieren::gradedCells(out.Levels.Shape);
    return out;
  }
  if (levels && root && warn)
    warn("the " + grid.kind +
         " holds solid bodies: reconstructed on one lattice, not on levels "
         "(ReconstructionLevels), as the bodies' mask is a lattice's.");
  grid.grid = lattice;
  grid.dims = lattice.dims;
  grid.uniform = true;
  grid.cellSize = std::min({lattice.spacing.x, lattice.spacing.y, lattice.spacing.z});
  // Each rank's piece and ghosts, and the samples that reach it.
  const int ranks = exchange.size();
  const Pieces pieces = LatticePiecesOf(lattice, ranks, exchange.rank());
  std::vector<schlieren::NodeBox> boxes;
  std::vector<char> owns;
  PieceSamples piece;
  for (int r = 0; r < ranks; ++r) {
    bool o = false;
    const PieceSamples s = LatticePieceOf(pieces, r, o);
    boxes.push_back(BoxOf(s));
    owns.push_back(o ? 1 : 0);
    if (r == exchange.rank()) piece = s;
  }
  const double reference = WholeMean(exchange, mine, count);
  const schlieren::ScatteredSamples near =
      Route(exchange, mine, lattice, boxes, owns, source.HasCellSamplesOnly(), source.SentSamples,
            source.SentBytes);
  mine = {};
  const bool owned = owns[std::size_t(exchange.rank())] != 0;
  schlieren::LatticeFit fit;
  try {
    if (owned) {
      std::ostringstream what;
      what << "reconstructing this rank's piece of the " << grid.kind << " (" << piece.Dims[0]
           << " x " << piece.Dims[1] << " x " << piece.Dims[2] << " nodes, ReconstructionSpacing)";
      schlieren::checkMemory(double(near.size()) * 8.0 * 8.0 +
                                 schlieren::estimatedFitBytes(near, lattice, BoxOf(piece)),
                             what.str());
      fit = schlieren::fitLatticePiece(near, lattice, BoxOf(piece), reference);
    }
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  const std::vector<double> held =
      exchange.allGather({double(near.size()), double(fit.values.size())});
  {
    // The owned nodes' count of fits that held fewer than the quadratics, as
    // one rank counts them over the whole lattice.
    double reached = 0, reduced = 0;
    // Owned nodes: OwnedLo .. OwnedHi - 1, each node on one rank.
    const auto end = [&](int a) { return std::min(piece.OwnedHi[a], lattice.dims[a]); };
    for (long k = piece.OwnedLo[2]; owned && k < end(2); ++k)
      for (long j = piece.OwnedLo[1]; j < end(1); ++j)
        for (long i = piece.OwnedLo[0]; i < end(0); ++i) {
          const std::size_t q =
              std::size_t((i - piece.Offset[0]) +
                          long(piece.Dims[0]) * ((j - piece.Offset[1]) +
                                                 long(piece.Dims[1]) * (k - piece.Offset[2])));
          reached += fit.reached[q] != 0;
          reduced += fit.reached[q] == 2;
        }
    const std::vector<double> whole = exchange.allSum({reached, reduced}); // exact: counts
    reducedText = schlieren::reducedFitWarning(whole[1], whole[0]);
  }
  // The nodes no sample reaches (in bodies and gas gaps) filled as one
  // rank's fillMaskedSamples fills them.
  if (exchange.allMax({double(fit.unreached)})[0] > 0)
    FillMaskedOnRanks(exchange, lattice.dims, piece, owned, fit.values, fit.reached);
  fit.reached = {};
  fit.unreached = 0;
  if (bodies) out.Solid = SolidOfPieces(exchange, std::move(gaps.solid), lattice.dims, boxes, owns);
  gaps.solid = {};
  BoundarySum boundary;
  if (owned) boundary.AddPiece(fit.values.data(), piece);
  out.Ambient = WholeBoundaryMean(exchange, boundary);
  tell();
  out.Bodies = bodies;
  out.Fitted = true;
  out.Grid = grid;
  out.N = std::move(fit.values);
  out.Held = held;
  out.WholeSamples = count;
  out.WholeNodes = double(lattice.sampleCount());
  return out;
}

} // namespace schlierenvtk
