#include "SchlierenMaskedPieces.h"

#include "SchlierenInputGrid.h"

#include "schlieren/medium/ValidMask.h"

#include <algorithm>
#include <cstddef>
#include <exception>
#include <string>
#include <utility>

namespace schlierenvtk {

namespace {

struct Box {
  long Lo[3] = {0, 0, 0}, Dims[3] = {0, 0, 0};
  // Sample (i, j, k) of the whole lattice inside the box: its index there, or -1.
  long At(long i, long j, long k) const {
    const long d[3] = {i - Lo[0], j - Lo[1], k - Lo[2]};
    for (int a = 0; a < 3; ++a)
      if (d[a] < 0 || d[a] >= Dims[a]) return -1;
    return d[0] + Dims[0] * (d[1] + Dims[1] * d[2]);
  }
};

// A piece that owns nothing holds nothing to fill.
Box BoxOf(const PieceSamples& s, bool owned) {
  Box b;
  for (int a = 0; a < 3; ++a)
    b.Lo[a] = s.Offset[std::size_t(a)], b.Dims[a] = owned ? s.Dims[std::size_t(a)] : 0;
  return b;
}

} // namespace

void FillMaskedOnRanks(ControllerExchange& exchange, const std::array<int, 3>& dims,
                       const PieceSamples& piece, bool owned, std::vector<double>& values,
                       const std::vector<unsigned char>& valid) {
  const Box box = BoxOf(piece, owned);
  const long sx = dims[0], sxy = sx * long(dims[1]);
  // This rank's owned masked samples: (id, 0, 0), and each one's valid
  // neighbours: (id, 1, value).
  std::vector<double> share;
  for (long k = owned ? piece.OwnedLo[2] : 0; owned && k < std::min(piece.OwnedHi[2] + 1, dims[2]);
       ++k)
    for (long j = piece.OwnedLo[1]; j < std::min(piece.OwnedHi[1] + 1, dims[1]); ++j)
      for (long i = piece.OwnedLo[0]; i < std::min(piece.OwnedHi[0] + 1, dims[0]); ++i) {
        const long at = box.At(i, j, k);
        if (at < 0 || valid[std::size_t(at)]) continue;
        const long ijk[3] = {i, j, k};
        share.insert(share.end(), {double(i + sx * j + sxy * k), 0.0, 0.0});
        for (int a = 0; a < 3; ++a)
          for (long step : {-1L, 1L}) {
            long q[3] = {ijk[0], ijk[1], ijk[2]};
            q[a] += step;
            if (q[a] < 0 || q[a] >= dims[std::size_t(a)]) continue;
            const long near = box.At(q[0], q[1], q[2]);
            if (near < 0 || !valid[std::size_t(near)]) continue;
            share.insert(share.end(),
                         {double(q[0] + sx * q[1] + sxy * q[2]), 1.0, values[std::size_t(near)]});
          }
      }
  std::vector<double> all = exchange.gatherV(0, share);
  share = {};
  std::string problem;
  std::vector<std::size_t> masked;
  std::vector<double> filled;
  if (exchange.rank() == 0) {
    std::vector<std::pair<std::size_t, double>> rim;
    for (std::size_t at = 0; at + 3 <= all.size(); at += 3) {
      if (all[at + 1] > 0)
        rim.emplace_back(std::size_t(all[at]), all[at + 2]);
      else
        masked.push_back(std::size_t(all[at]));
    }
    all = {};
    // Samples on a cut are owned by the pieces on both sides.
    std::sort(masked.begin(), masked.end());
    masked.erase(std::unique(masked.begin(), masked.end()), masked.end());
    std::sort(rim.begin(), rim.end());
    rim.erase(std::unique(rim.begin(), rim.end(),
                          [](const auto& a, const auto& b) { return a.first == b.first; }),
              rim.end());
    std::vector<std::size_t> rimIds(rim.size());
    std::vector<double> rimValues(rim.size());
    for (std::size_t q = 0; q < rim.size(); ++q)
      rimIds[q] = rim[q].first, rimValues[q] = rim[q].second;
    rim = {};
    try {
      filled = schlieren::fillMaskedNodes(dims, masked, rimIds, rimValues);
    } catch (const std::exception& e) {
      problem = e.what();
    }
  }
  Agree(exchange, problem);
  // Every rank's box, and how many masked samples it holds (ghosts included).
  std::size_t mine = 0;
  for (std::size_t at = 0; owned && at < valid.size(); ++at)
    mine += valid[at] ? 0 : 1;
  const std::vector<double> boxes = exchange.allGather(
      {double(box.Lo[0]), double(box.Lo[1]), double(box.Lo[2]), double(box.Dims[0]),
       double(box.Dims[1]), double(box.Dims[2]), double(mine)});
  const std::size_t ranks = boxes.size() / 7;
  std::vector<std::size_t> lengths(ranks, 0);
  std::vector<double> send;
  for (std::size_t r = 0; exchange.rank() == 0 && r < ranks; ++r) {
    Box b;
    for (int a = 0; a < 3; ++a)
      b.Lo[a] = long(boxes[7 * r + std::size_t(a)]), b.Dims[a] = long(boxes[7 * r + 3 + a]);
    const std::size_t from = send.size();
    for (std::size_t q = 0; q < masked.size(); ++q) {
      const long id = long(masked[q]);
      if (b.At(id % sx, id % sxy / sx, id / sxy) >= 0) send.push_back(filled[q]);
    }
    lengths[r] = send.size() - from;
    // Each rank expects its own count: rank 0's must match it.
    if (double(lengths[r]) != boxes[7 * r + 6] && problem.empty())
      problem = "filling the samples without a value: rank " + std::to_string(r) +
                "'s piece holds " + std::to_string(long(boxes[7 * r + 6])) +
                " of them, rank 0 found " + std::to_string(lengths[r]);
  }
  masked = {};
  filled = {};
  Agree(exchange, problem);
  const std::vector<double> got = exchange.scatterV(0, std::move(send), lengths, mine);
  std::size_t next = 0;
  for (std::size_t at = 0; owned && at < values.size(); ++at)
    if (!valid[at]) values[at] = got[next++];
}

std::vector<double> ReadMaskedPiece(const IndexArrays& arrays, const IndexSettings& settings,
                                    const PieceSamples& inputOrder, MaskedPiece& piece,
                                    std::string& warning) {
  IndexField field = ComputeRefractiveIndex(arrays, settings, inputOrder.Dims, &piece.Valid);
  warning = field.warning;
  piece.Masked = true;
  piece.InputOrder = inputOrder;
  return std::move(field.n);
}

bool FillMaskedPiece(ControllerExchange& exchange, const std::array<bool, 3>& reversed,
                     MaskedPiece& piece, std::vector<double>& n) {
  if (!(exchange.allMax({piece.Masked ? 1.0 : 0.0})[0] > 0)) return false;
  FillMaskedOnRanks(exchange, piece.InputOrder.GlobalDims, piece.InputOrder, piece.Masked, n,
                    piece.Valid);
  piece.Valid = {};
  if (!piece.Masked) return false;
  for (int a = 0; a < 3; ++a)
    if (reversed[std::size_t(a)]) ReverseAxis(piece.InputOrder.Dims, a, 1, n);
  return true;
}

} // namespace schlierenvtk
