#include "SchlierenStretchedPieces.h"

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
#include "vtkRectilinearGrid.h"

#include "schlieren/medium/CurvilinearMedium.h"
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

vtkDataArray* Axis(vtkRectilinearGrid* grid, int a) {
  return a == 0   ? grid->GetXCoordinates()
         : a == 1 ? grid->GetYCoordinates()
                  : grid->GetZCoordinates();
}

// Ghost layers past point `cut` (towards lower indices where `down`): at
// least kGhosts, and enough to span `reach` in dataset units.
int GhostsPast(vtkDataArray* axis, int cut, bool down, double reach) {
  const int points = int(axis->GetNumberOfTuples());
  const double from = axis->GetTuple1(cut);
  int g = schlieren::CurvilinearFrame::kGhosts;
  for (;; ++g) {
    const int at = down ? cut - g : cut + g;
    if (at <= 0 || at >= points - 1 || std::fabs(axis->GetTuple1(at) - from) >= reach) {
      return g;
    }
  }
}

// What a rank holds of the render before the medium.
struct StretchedSetup {
  InputGrid Whole; // no points
  schlieren::SampleGrid WholeGrid;
  schlieren::ResolvedScene Resolved;
  // The pieces in the traced order: mirrored along i where one rank
  // reverses it (a left-handed middle cell), so that each piece is a block
  // of the whole medium's lattice.
  Pieces Traced;
  PieceSamples Samples;
  std::vector<double> N, Points;
  BoundarySum Boundary;
  double BuildBytes = 0;
  // Masked samples: N in the input's order, filled over the whole grid
  // before the build.
  MaskedPiece Mask;
};

double& Along(schlieren::Vec3& v, int a) {
  return a == 0 ? v.x : a == 1 ? v.y : v.z;
}

// Sample i (traced order) along axis a in metres from the whole grid's
// centre, as one rank places it; cells false: point i (a cut between cells).
double TracedSample(vtkRectilinearGrid* whole, const InputGrid& g, bool cells, double ls, int a,
                    int i) {
  vtkDataArray* c = Axis(whole, a);
  const int last = int(c->GetNumberOfTuples()) - (cells ? 2 : 1);
  const int at = g.reversed[std::size_t(a)] ? last - i : i;
  return (RectilinearSample(c, at, cells) - g.centre[a]) * ls;
}

// This rank's plan, n and points (local work: errors are agreed on afterwards).
void SetUp(vtkAlgorithm* self, const schlieren::Scene& scene, vtkRectilinearGrid* whole,
           vtkDataSet* piece, const IndexArrays& arrays, bool cells, const Pieces& pieces,
           StretchedSetup& setup) {
  schlieren::validateScene(scene);
  const double ls = scene.lengthScale;
  setup.Whole = DescribeStretched(whole, cells, ls);
  InputGrid described = setup.Whole;
  setup.WholeGrid = ToSampleGrid(described, ls);
  int asked[6], got[6];
  StretchedExtent(whole, pieces, asked);
  ExtentOf(piece, got);
  if (!CoversExtent(asked, got)) {
    ThrowExtentShortfall(pieces, asked, got, "the stretched grid's piece and ghost layers",
                         "; save its output and read it back");
  }
  setup.Traced = Mirrored(pieces, setup.Whole.reversed);
  const PieceSamples inputOrder = SamplesOf(pieces, got, cells);
  MirrorExtent(pieces.Whole, setup.Whole.reversed, got);
  setup.Samples = SamplesOf(setup.Traced, got, cells);
  const std::array<int, 3>& d = setup.Samples.Dims;
  // n comes in the piece's order and is reversed as the whole's (Grid.reversed).
  ArrayInput input(nullptr, arrays, cells, scene.medium);
  input.Grid = setup.Whole;
  input.Grid.dims = d;
  setup.Resolved = schlieren::planScene(scene, setup.WholeGrid, input, setup.Samples.samples());
  setup.BuildBytes =
      schlieren::estimatedMediumBytes(scene, setup.WholeGrid, input, setup.Samples.samples());
  std::string warning;
  // Masked samples are filled over the whole grid (FillMaskedPiece).
  setup.N = arrays.validMask
                ? ReadMaskedPiece(arrays, scene.medium, inputOrder, setup.Mask, warning)
                : input.all(warning);
  if (!warning.empty()) {
    vtkWarningWithObjectMacro(self, << warning);
  }
  if (!setup.Mask.Masked) {
    setup.Boundary.AddPiece(setup.N.data(), setup.Samples);
  }
  std::vector<double> axis[3];
  for (int a = 0; a < 3; ++a) {
    for (int i = 0; i < d[std::size_t(a)]; ++i) {
      axis[a].push_back(
          TracedSample(whole, setup.Whole, cells, ls, a, i + setup.Samples.Offset[std::size_t(a)]));
    }
  }
  setup.Points.reserve(3 * setup.N.size());
  for (double z : axis[2]) {
    for (double y : axis[1]) {
      for (double x : axis[0]) {
        setup.Points.insert(setup.Points.end(), {x, y, z});
      }
    }
  }
}

// The whole medium's box in metres: its samples' (the cells' midpoints for
// cell data), as the whole curvilinear medium bounds its points.
schlieren::Box SampleBox(vtkRectilinearGrid* whole, const InputGrid& g, bool cells, double ls) {
  schlieren::Box b;
  for (int a = 0; a < 3; ++a) {
    const double first = TracedSample(whole, g, cells, ls, a, 0);
    const double last = TracedSample(whole, g, cells, ls, a, g.dims[std::size_t(a)] - 1);
    Along(b.lo, a) = std::min(first, last);
    Along(b.hi, a) = std::max(first, last);
  }
  return b;
}

// Every rank's owned box in metres: a logical piece of a rectilinear grid
// is the box between its axes' coordinates at the cuts (the cells' faces),
// either way round along a decreasing axis. traced: the pieces in the
// traced order.
std::vector<schlieren::Box> OwnedBoxes(vtkRectilinearGrid* whole, const Pieces& traced,
                                       const InputGrid& g, double ls, const schlieren::Box& box) {
  std::vector<schlieren::Box> boxes;
  for (const schlieren::PieceExtent& e : traced.Owned) {
    schlieren::Box b = box;
    for (int a = 0; a < 3; ++a) {
      const int cells = traced.Whole[2 * a + 1] - traced.Whole[2 * a];
      const double start = TracedSample(whole, g, false, ls, a, 0);
      const double end = TracedSample(whole, g, false, ls, a, cells);
      // The box's faces where a cut is the grid's own end.
      const double first = start < end ? box.lo[a] : box.hi[a];
      const double last = start < end ? box.hi[a] : box.lo[a];
      const double from = e.lo[a] == 0 ? first : TracedSample(whole, g, false, ls, a, e.lo[a]);
      const double to = e.hi[a] == cells ? last : TracedSample(whole, g, false, ls, a, e.hi[a]);
      Along(b.lo, a) = std::min(from, to);
      Along(b.hi, a) = std::max(from, to);
    }
    boxes.push_back(b);
  }
  return boxes;
}

// The smallest step between neighbouring samples along any axis, metres.
double SmallestCell(vtkRectilinearGrid* whole, const InputGrid& g, bool cells, double ls) {
  double least = INFINITY;
  for (int a = 0; a < 3; ++a) {
    for (int i = 0; i + 1 < g.dims[std::size_t(a)]; ++i) {
      least = std::min(least, std::fabs(RectilinearSample(Axis(whole, a), i + 1, cells) -
                                        RectilinearSample(Axis(whole, a), i, cells)) *
                                  ls);
    }
  }
  return least;
}

} // namespace

std::string StretchedRefusal(vtkRectilinearGrid* whole, const Pieces& pieces) {
  for (const schlieren::PieceExtent& e : pieces.Owned) {
    if (e.empty()) {
      return "this stretched (unevenly spaced) rectilinear grid is too small to give every rank "
             "a piece";
    }
  }
  for (int a = 0; a < 3; ++a) {
    if (Axis(whole, a)->GetNumberOfTuples() < 4) {
      return "this stretched (unevenly spaced) rectilinear grid has fewer than 4 points along an "
             "axis";
    }
  }
  return {};
}

void StretchedExtent(vtkRectilinearGrid* whole, const Pieces& pieces, int extent[6]) {
  const schlieren::PieceExtent& own = pieces.Owned[static_cast<std::size_t>(pieces.Rank)];
  for (int a = 0; a < 3; ++a) {
    vtkDataArray* c = Axis(whole, a);
    const int cells = int(c->GetNumberOfTuples()) - 1;
    // Three mean quiet bricks (about 8 cells each) in dataset units.
    const double reach =
        3.0 * 8.0 * std::fabs(c->GetTuple1(cells) - c->GetTuple1(0)) / double(std::max(1, cells));
    const int lo = own.lo[a] == 0 ? 0 : own.lo[a] - GhostsPast(c, own.lo[a], true, reach);
    const int hi = own.hi[a] == cells ? cells : own.hi[a] + GhostsPast(c, own.hi[a], false, reach);
    extent[2 * a] = pieces.Whole[2 * a] + std::max(0, lo);
    extent[2 * a + 1] = pieces.Whole[2 * a] + std::min(cells, hi);
  }
}

void RenderStretchedPieces(vtkAlgorithm* self, const schlieren::Scene& scene,
                           vtkRectilinearGrid* whole, vtkDataSet* piece, const IndexArrays& arrays,
                           bool cells, const Pieces& pieces, std::string problem,
                           vtkImageData* film, vtkImageData* map) {
  ControllerExchange exchange(pieces.Controller);
  Agree(exchange, problem);
  // Every rank traces the map's rays if any rank's map is wanted.
  const bool sourceMap = exchange.allMax({map ? 1.0 : 0.0})[0] > 0;
  StretchedSetup setup;
  try {
    SetUp(self, scene, whole, piece, arrays, cells, pieces, setup);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  if (FillMaskedPiece(exchange, setup.Whole.reversed, setup.Mask, setup.N)) {
    setup.Boundary.AddPiece(setup.N.data(), setup.Samples);
  }
  const double ambient = WholeBoundaryMean(exchange, setup.Boundary);
  const double ls = scene.lengthScale;
  const schlieren::Box box = SampleBox(whole, setup.Whole, cells, ls);
  const std::unique_ptr<schlieren::CurvilinearMedium> medium =
      CurvilinearPiece(setup.Samples, setup.Points, setup.N, box, ambient, problem);
  Agree(exchange, problem);
  const int axis = setup.Resolved.config.axis;
  const schlieren::DeflectionColumns columns =
      WholeCurvilinearColumns(exchange, *medium, setup.Traced, setup.Samples, axis);
  std::array<double, 3> bound{INFINITY, INFINITY, INFINITY};
  bound[static_cast<std::size_t>(axis)] = schlieren::CurvilinearMedium::boundOf(columns);
  schlieren::DistributedMedium<schlieren::CurvilinearMedium> distributed(
      *medium, exchange, box, OwnedBoxes(whole, setup.Traced, setup.Whole, ls, box), ambient, bound,
      2.0 * SmallestCell(whole, setup.Whole, cells, ls),
      [self] { return self->GetAbortExecute() != 0; });
  distributed.setColumns(columns);
  ProgressAdapter progress(self, false);
  const schlieren::RenderOutputs out = schlieren::renderThrough(
      distributed, scene, setup.Resolved, OptionsFor(self, sourceMap), &progress, setup.Whole.kind);
  WritePieceRender(exchange, distributed.stats(), pieces, setup.Samples, setup.BuildBytes, scene,
                   out, setup.Whole, film, map);
}

} // namespace schlierenvtk
