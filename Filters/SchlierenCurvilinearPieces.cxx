#include "SchlierenCurvilinearPieces.h"

#include "SchlierenMaskedPieces.h"

#include "SchlierenOutputs.h"
#include "SchlierenRender.h"
#include "SchlierenRenderPieces.h"
#include "SchlierenSceneInput.h"
#include "SchlierenWholeGrid.h"

#include "vtkAlgorithm.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkPoints.h"
#include "vtkStructuredGrid.h"

#include "schlieren/rays/CurvilinearOwner.h"
#include "schlieren/rays/PieceTrace.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <memory>
#include <sstream>
#include <vector>

namespace schlierenvtk {

namespace {

using schlieren::InvalidInput;

// What a rank holds of the render before the medium.
struct CurvilinearSetup {
  // The lattice of the medium's samples, as one rank builds it (FromStructured):
  // the grid's points, or its cells' centres for cell data. Its pieces, and
  // this rank's extent of it.
  Pieces Lattice;
  int Extent[6] = {0, -1, 0, -1, 0, -1};
  PieceSamples Samples;
  std::vector<double> Points; // the samples' positions: dataset units, then metres from the centre
  double Lo[3] = {INFINITY, INFINITY, INFINITY}, Hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  InputGrid Whole; // no points
  schlieren::SampleGrid WholeGrid;
  schlieren::ResolvedScene Resolved;
  std::vector<double> N;
  BoundarySum Boundary;
  double BuildBytes = 0;
  double Smallest = 0; // the whole grid's shortest edge, metres
  // Masked samples: N filled over the whole grid before the build.
  MaskedPiece Mask;
};

std::size_t PointId(const PieceSamples& s, int i, int j, int k) {
  return std::size_t(i - s.Offset[0]) +
         std::size_t(s.Dims[0]) *
             (std::size_t(j - s.Offset[1]) + std::size_t(s.Dims[1]) * std::size_t(k - s.Offset[2]));
}

// The pieces of the lattice of a grid's cells' centres: a centre per cell,
// the whole's last cell layer lost by the last piece along each axis.
Pieces CellCentres(const Pieces& pieces) {
  Pieces c = pieces;
  for (int a = 0; a < 3; ++a) {
    c.Whole[2 * a + 1] = std::max(c.Whole[2 * a], c.Whole[2 * a + 1] - 1);
    const int cells = c.Whole[2 * a + 1] - c.Whole[2 * a];
    for (schlieren::PieceExtent& e : c.Owned) {
      e.hi[a] = std::min(e.hi[a], cells);
    }
  }
  return c;
}

// Each cell's centre, the mean of its eight corners as FromStructured takes
// it; p: the points of a piece of `dims` points, i fastest.
std::vector<double> CentresOf(const std::array<int, 3>& dims, const std::vector<double>& p) {
  const std::size_t px = std::size_t(dims[0]), py = std::size_t(dims[1]);
  std::vector<double> centres;
  centres.reserve(3 * (px - 1) * (py - 1) * std::size_t(dims[2] - 1));
  for (int k = 0; k + 1 < dims[2]; ++k) {
    for (int j = 0; j + 1 < dims[1]; ++j) {
      for (int i = 0; i + 1 < dims[0]; ++i) {
        double c[3] = {0, 0, 0};
        for (int corner = 0; corner < 8; ++corner) {
          const std::size_t id =
              std::size_t(i + (corner & 1)) +
              px * (std::size_t(j + ((corner >> 1) & 1)) + py * std::size_t(k + (corner >> 2)));
          for (int a = 0; a < 3; ++a) {
            c[a] += 0.125 * p[3 * id + std::size_t(a)];
          }
        }
        centres.insert(centres.end(), c, c + 3);
      }
    }
  }
  return centres;
}

// This rank's extent and samples' positions in dataset units, and the
// bounds of its points (local: errors are agreed on afterwards). cells: the
// samples are the cells' centres.
void ReadPoints(vtkStructuredGrid* piece, const Pieces& pieces, bool cells,
                CurvilinearSetup& setup) {
  int asked[6], got[6];
  RequestedExtent(pieces, asked);
  piece->GetExtent(got);
  if (!CoversExtent(asked, got)) {
    ThrowExtentShortfall(pieces, asked, got, "the curvilinear grid's piece and ghost layers",
                         "; save its output and read it back");
  }
  const PieceSamples read = SamplesOf(pieces, got, false);
  setup.Lattice = cells ? CellCentres(pieces) : pieces;
  std::copy(got, got + 6, setup.Extent);
  for (int a = 0; cells && a < 3; ++a) {
    setup.Extent[2 * a + 1] = std::max(got[2 * a], got[2 * a + 1] - 1);
  }
  setup.Samples = SamplesOf(setup.Lattice, setup.Extent, false);
  vtkPoints* points = piece->GetPoints();
  const std::size_t count = std::size_t(read.samples());
  if (!points || std::size_t(points->GetNumberOfPoints()) != count) {
    throw InvalidInput("vtkStructuredGrid: the number of points does not match its dimensions");
  }
  setup.Points.resize(3 * count);
  for (std::size_t id = 0; id < count; ++id) {
    double* p = &setup.Points[3 * id];
    points->GetPoint(vtkIdType(id), p);
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(p[a])) {
        std::ostringstream s;
        s << "vtkStructuredGrid: point " << id << " of rank " << pieces.Rank
          << "'s piece has a non-finite coordinate";
        throw InvalidInput(s.str());
      }
      setup.Lo[a] = std::min(setup.Lo[a], p[a]);
      setup.Hi[a] = std::max(setup.Hi[a], p[a]);
    }
  }
  if (cells) {
    setup.Points = CentresOf(read.Dims, setup.Points);
  }
}

// Collective: the bounding box of the whole lattice's samples, metres (the
// whole medium's bounds: the cells' centres' for cell data).
schlieren::Box SamplesBox(schlieren::PieceExchange& exchange, const std::vector<double>& p) {
  std::vector<double> far(6, -INFINITY);
  for (std::size_t i = 0; i < p.size(); ++i) {
    far[i % 3] = std::max(far[i % 3], -p[i]);
    far[3 + i % 3] = std::max(far[3 + i % 3], p[i]);
  }
  far = exchange.allMax(far);
  return {{-far[0], -far[1], -far[2]}, {far[3], far[4], far[5]}};
}

// Collective: the signed volume of the whole grid's middle cell (as
// FinishCurvilinear finds it), from the ranks whose pieces hold it.
double MiddleOrientation(schlieren::PieceExchange& exchange, const CurvilinearSetup& setup) {
  const PieceSamples& s = setup.Samples;
  int mid[3];
  bool held = !setup.Points.empty();
  for (int a = 0; a < 3; ++a) {
    mid[a] = s.GlobalDims[std::size_t(a)] / 2;
    held = held && mid[a] >= s.Offset[std::size_t(a)] &&
           mid[a] + 1 < s.Offset[std::size_t(a)] + s.Dims[std::size_t(a)];
  }
  double v = -INFINITY;
  if (held) {
    const std::size_t id = PointId(s, mid[0], mid[1], mid[2]);
    const std::size_t next[3] = {PointId(s, mid[0] + 1, mid[1], mid[2]),
                                 PointId(s, mid[0], mid[1] + 1, mid[2]),
                                 PointId(s, mid[0], mid[1], mid[2] + 1)};
    const std::vector<double>& p = setup.Points;
    double e[3][3];
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c) {
        e[a][c] = p[3 * next[a] + std::size_t(c)] - p[3 * id + std::size_t(c)];
      }
    }
    v = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
        e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
        e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
  }
  return exchange.allMax({v})[0];
}

// Collective: the whole grid's typical cell (FinishCellSize's median edge
// over its sub-lattice, from the owned points' edges, gathered on rank 0)
// and its smallest edge, metres.
void CellSizes(ControllerExchange& exchange, const CurvilinearSetup& setup, double& typical,
               double& smallest) {
  const PieceSamples& s = setup.Samples;
  std::vector<double> mine[3];
  double least = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const int every[3] = {std::max(1, s.GlobalDims[0] / 100), std::max(1, s.GlobalDims[1] / 100),
                          std::max(1, s.GlobalDims[2] / 100)};
    for (int k = s.OwnedLo[2]; k < s.OwnedHi[2]; ++k) {
      for (int j = s.OwnedLo[1]; j < s.OwnedHi[1]; ++j) {
        for (int i = s.OwnedLo[0]; i < s.OwnedHi[0]; ++i) {
          const int at[3] = {i, j, k};
          if (at[a] + 1 >= s.GlobalDims[std::size_t(a)]) {
            continue;
          }
          int to[3] = {i, j, k};
          ++to[a];
          const double* p = &setup.Points[3 * PointId(s, i, j, k)];
          const double* q = &setup.Points[3 * PointId(s, to[0], to[1], to[2])];
          const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
          const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
          least = std::min(least, length);
          if (i % every[0] == 0 && j % every[1] == 0 && k % every[2] == 0) {
            mine[a].push_back(length);
          }
        }
      }
    }
  }
  smallest = -exchange.allMax({-least})[0];
  double best = 0.0;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> lengths = exchange.gatherV(0, mine[a]);
    double median = 0;
    if (!lengths.empty()) {
      std::nth_element(lengths.begin(), lengths.begin() + std::ptrdiff_t(lengths.size() / 2),
                       lengths.end());
      median = lengths[lengths.size() / 2];
    }
    median = exchange.broadcast(0, {median}, 1)[0];
    if (median > 0 && (best == 0 || median < best)) {
      best = median;
    }
  }
  typical = best;
}

// A left-handed middle cell: one rank traces the grid with i reversed
// (FinishCurvilinear), so each rank's piece of the lattice, its extent and
// its samples' positions are mirrored along i; n follows (Whole.reversed).
void MirrorAlongI(CurvilinearSetup& setup) {
  const std::array<bool, 3> along{true, false, false};
  setup.Whole.reversed = along;
  setup.Lattice = Mirrored(setup.Lattice, along);
  MirrorExtent(setup.Lattice.Whole, along, setup.Extent);
  setup.Samples = SamplesOf(setup.Lattice, setup.Extent, false);
  ReverseAxis(setup.Samples.Dims, 0, 3, setup.Points);
}

// Collective, after ReadPoints: the whole grid as one rank describes it
// (FromStructured), this rank's samples in metres from its centre (its
// piece mirrored where the middle cell is left-handed), the plan and n.
void SetUp(vtkAlgorithm* self, ControllerExchange& exchange, const schlieren::Scene& scene,
           const IndexArrays& arrays, CurvilinearSetup& setup) {
  const double ls = scene.lengthScale;
  std::vector<double> bounds(6);
  for (int a = 0; a < 3; ++a) {
    bounds[std::size_t(a)] = setup.Hi[a];
    bounds[std::size_t(3 + a)] = -setup.Lo[a];
  }
  bounds = exchange.allMax(bounds);
  InputGrid& g = setup.Whole;
  g.kind = "vtkStructuredGrid";
  g.uniform = false;
  g.dims = setup.Samples.GlobalDims;
  for (int a = 0; a < 3; ++a) {
    g.lo[a] = -bounds[std::size_t(3 + a)];
    g.hi[a] = bounds[std::size_t(a)];
    g.centre[a] = 0.5 * (g.lo[a] + g.hi[a]);
  }
  for (std::size_t i = 0; i < setup.Points.size(); ++i) {
    setup.Points[i] = (setup.Points[i] - g.centre[i % 3]) * ls;
  }
  // The input's order, where the masked samples are filled (as one rank fills them).
  const PieceSamples inputOrder = setup.Samples;
  const double orientation = MiddleOrientation(exchange, setup);
  if (orientation < 0 && std::isfinite(orientation)) {
    MirrorAlongI(setup);
  }
  CellSizes(exchange, setup, g.cellSize, setup.Smallest);
  std::string problem;
  try {
    if (std::isinf(orientation)) { // the same on every rank (a maximum)
      throw InvalidInput(g.kind + ": no rank's piece holds the grid's middle cell");
    }
    if (!(g.cellSize > 0)) {
      throw InvalidInput(g.kind + ": all points coincide (the grid has no extent)");
    }
    for (int a = 0; a < 3; ++a) {
      g.layer[a] = (g.hi[a] - g.lo[a]) / std::max(1, g.dims[std::size_t(a)] - 1);
    }
    InputGrid described = g;
    setup.WholeGrid = ToSampleGrid(described, ls);
    ArrayInput input(nullptr, arrays, false, scene.medium);
    input.Grid = g;
    input.Grid.dims = setup.Samples.Dims;
    const double samples = setup.Samples.samples();
    setup.Resolved = schlieren::planScene(scene, setup.WholeGrid, input, samples);
    setup.BuildBytes = schlieren::estimatedMediumBytes(scene, setup.WholeGrid, input, samples);
    std::string warning;
    // n comes in the piece's order and is reversed as the whole's (Grid.reversed);
    // masked samples are filled over the whole grid in the input's order
    // first (FillMaskedPiece).
    setup.N = arrays.validMask
                  ? ReadMaskedPiece(arrays, scene.medium, inputOrder, setup.Mask, warning)
                  : input.all(warning);
    if (!warning.empty()) {
      vtkWarningWithObjectMacro(self, << warning);
    }
    if (!setup.Mask.Masked) {
      setup.Boundary.AddPiece(setup.N.data(), setup.Samples);
    }
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  if (FillMaskedPiece(exchange, g.reversed, setup.Mask, setup.N)) {
    setup.Boundary.AddPiece(setup.N.data(), setup.Samples);
  }
}

// This rank's owned points' bounding box, metres (what bounds its quiet runs).
schlieren::Box OwnedBox(const CurvilinearSetup& setup) {
  const PieceSamples& s = setup.Samples;
  schlieren::Box b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
  // The owned cells' points: OwnedHi is a cell bound (a point more but at the grid's end).
  int hi[3];
  for (int a = 0; a < 3; ++a) {
    hi[a] = std::min(s.OwnedHi[std::size_t(a)] + 1, s.GlobalDims[std::size_t(a)]);
  }
  for (int k = s.OwnedLo[2]; k < hi[2]; ++k) {
    for (int j = s.OwnedLo[1]; j < hi[1]; ++j) {
      for (int i = s.OwnedLo[0]; i < hi[0]; ++i) {
        const double* p = &setup.Points[3 * PointId(s, i, j, k)];
        const schlieren::Vec3 q{p[0], p[1], p[2]};
        b.lo = {std::min(b.lo.x, q.x), std::min(b.lo.y, q.y), std::min(b.lo.z, q.z)};
        b.hi = {std::max(b.hi.x, q.x), std::max(b.hi.y, q.y), std::max(b.hi.z, q.z)};
      }
    }
  }
  return b;
}

// Collective: every rank's owned box (OwnedBox), in rank order.
std::vector<schlieren::Box> GatherOwnedBoxes(ControllerExchange& exchange,
                                             const schlieren::Box& mine) {
  const std::vector<double> all =
      exchange.allGather({mine.lo.x, mine.lo.y, mine.lo.z, mine.hi.x, mine.hi.y, mine.hi.z});
  std::vector<schlieren::Box> boxes;
  for (std::size_t r = 0; 6 * r + 5 < all.size(); ++r) {
    const double* b = &all[6 * r];
    boxes.push_back({{b[0], b[1], b[2]}, {b[3], b[4], b[5]}});
  }
  return boxes;
}

} // namespace

std::string CurvilinearRefusal(const Pieces& pieces, bool cells) {
  const Pieces lattice = cells ? CellCentres(pieces) : pieces;
  for (const schlieren::PieceExtent& e : lattice.Owned) {
    if (e.empty()) {
      return "this curvilinear grid (vtkStructuredGrid) is too small to give every rank a piece";
    }
  }
  for (int a = 0; a < 3; ++a) {
    if (lattice.Whole[2 * a + 1] - lattice.Whole[2 * a] + 1 < 4) {
      return std::string("this curvilinear grid (vtkStructuredGrid) has fewer than 4 ") +
             (cells ? "cells" : "points") + " along an axis";
    }
  }
  return {};
}

schlieren::DeflectionColumns WholeCurvilinearColumns(schlieren::PieceExchange& exchange,
                                                     const schlieren::CurvilinearMedium& piece,
                                                     const Pieces& pieces, const PieceSamples& s,
                                                     int axis) {
  const schlieren::PieceExtent& own = pieces.Owned[static_cast<std::size_t>(pieces.Rank)];
  std::array<long, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    const int cells = s.GlobalDims[std::size_t(a)] - 1;
    lo[std::size_t(a)] = own.lo[a] == 0 ? -1 : own.lo[a];
    hi[std::size_t(a)] = own.hi[a] == cells ? cells + 1 : own.hi[a];
  }
  schlieren::DeflectionColumns c = piece.deflectionColumns(axis, lo, hi);
  std::vector<double> v(c.across.begin(), c.across.end());
  v.insert(v.end(), c.along.begin(), c.along.end());
  v.push_back(-c.lowestIndex);
  v = exchange.allMax(v);
  const std::size_t n = c.across.size();
  for (std::size_t q = 0; q < n; ++q) {
    c.across[q] = float(v[q]);
    c.along[q] = float(v[n + q]);
  }
  c.lowestIndex = -v.back();
  return c;
}

void RenderCurvilinearPieces(vtkAlgorithm* self, const schlieren::Scene& scene,
                             vtkStructuredGrid* piece, const IndexArrays& arrays,
                             const Pieces& pieces, bool cells, std::string problem,
                             vtkImageData* film, vtkImageData* map) {
  ControllerExchange exchange(pieces.Controller);
  Agree(exchange, problem);
  // Every rank traces the map's rays if any rank's map is wanted.
  const bool sourceMap = exchange.allMax({map ? 1.0 : 0.0})[0] > 0;
  CurvilinearSetup setup;
  try {
    schlieren::validateScene(scene);
    ReadPoints(piece, pieces, cells, setup);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  SetUp(self, exchange, scene, arrays, setup);
  const double ambient = WholeBoundaryMean(exchange, setup.Boundary);
  const schlieren::Box box = SamplesBox(exchange, setup.Points);
  const schlieren::Box owned = OwnedBox(setup);
  const std::unique_ptr<schlieren::CurvilinearMedium> medium =
      CurvilinearPiece(setup.Samples, setup.Points, setup.N, box, ambient, problem);
  Agree(exchange, problem);
  const Pieces& lattice = setup.Lattice;
  const int axis = setup.Resolved.config.axis;
  const schlieren::DeflectionColumns columns =
      WholeCurvilinearColumns(exchange, *medium, lattice, setup.Samples, axis);
  std::array<double, 3> bound{INFINITY, INFINITY, INFINITY};
  bound[static_cast<std::size_t>(axis)] = schlieren::CurvilinearMedium::boundOf(columns);
  // Only this rank's box counts (it bounds quiet runs): the cells own. A
  // piece's quiet flags are the whole's some 7 cells past its owned cells
  // (17 trusted ghost layers less a brick and the splines' support), so its
  // quiet runs go 4 of the smallest cells past the owned box: a run cut
  // short of the whole's (2 cells) ended a cell from a loud brick on 3 ranks,
  // and the rank that went on landed a round-off off one rank's ray.
  std::vector<schlieren::Box> boxes(lattice.Owned.size(), owned);
  schlieren::DistributedMedium<schlieren::CurvilinearMedium> distributed(
      *medium, exchange, box, boxes, ambient, bound, 4.0 * setup.Smallest,
      [self] { return self->GetAbortExecute() != 0; });
  distributed.setColumns(columns);
  const std::array<int, 3> wholeCells{setup.Samples.GlobalDims[0] - 1,
                                      setup.Samples.GlobalDims[1] - 1,
                                      setup.Samples.GlobalDims[2] - 1};
  const schlieren::CurvilinearOwner owner(*medium, lattice.Owned, GatherOwnedBoxes(exchange, owned),
                                          wholeCells, lattice.Rank, 0.5 * setup.Smallest);
  distributed.setOwner(&owner);
  ProgressAdapter progress(self, false);
  const schlieren::RenderOutputs out = schlieren::renderThrough(
      distributed, scene, setup.Resolved, OptionsFor(self, sourceMap), &progress, setup.Whole.kind);
  WritePieceRender(exchange, distributed.stats(), lattice, setup.Samples, setup.BuildBytes, scene,
                   out, setup.Whole, film, map);
}

std::unique_ptr<schlieren::CurvilinearMedium>
CurvilinearPiece(const PieceSamples& s, std::vector<double>& points, std::vector<double>& n,
                 const schlieren::Box& whole, double ambient, std::string& problem) {
  std::unique_ptr<schlieren::CurvilinearMedium> medium;
  try {
    schlieren::CurvilinearFrame frame;
    frame.wholeDims = s.GlobalDims;
    frame.offset = s.Offset;
    frame.wholeBounds = whole;
    medium = std::make_unique<schlieren::CurvilinearMedium>(
        s.Dims, points.data(), points.size(), n.data(), n.size(), ambient,
        schlieren::ExecutionSettings{}, 1e-10, frame);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  points = {};
  n = {};
  return medium;
}

void WritePieceRender(schlieren::PieceExchange& exchange, const schlieren::PieceTraceStats& stats,
                      const Pieces& pieces, const PieceSamples& s, double buildBytes,
                      const schlieren::Scene& scene, const schlieren::RenderOutputs& out,
                      const InputGrid& whole, vtkImageData* film, vtkImageData* map) {
  const schlieren::PieceExtent& own = pieces.Owned[static_cast<std::size_t>(pieces.Rank)];
  double cells = 1;
  for (int a = 0; a < 3; ++a) {
    cells *= double(own.hi[a] - own.lo[a]);
  }
  const double samples = s.samples();
  const std::vector<double> gathered =
      GatherPieceStats(exchange, stats, cells, samples, samples, buildBytes);
  if (out.cancelled || pieces.Rank != 0) {
    return;
  }
  WriteOutputs(scene, out.image, out.layout, whole, film, map);
  AddGatheredStats(gathered, film);
}

} // namespace schlierenvtk
