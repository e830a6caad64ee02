#include "SchlierenStretchedPieces.h"

#include "SchlierenCurvilinearPieces.h"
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
  PieceSamples Samples;
  std::vector<double> N, Points;
  BoundarySum Boundary;
  double BuildBytes = 0;
};

// This rank's plan, n and points (local work: errors are agreed on afterwards).
void SetUp(vtkAlgorithm* self, const schlieren::Scene& scene, vtkRectilinearGrid* whole,
           vtkDataSet* piece, const IndexArrays& arrays, const Pieces& pieces,
           StretchedSetup& setup) {
  schlieren::validateScene(scene);
  const double ls = scene.lengthScale;
  setup.Whole = DescribeStretched(whole, ls);
  InputGrid described = setup.Whole;
  setup.WholeGrid = ToSampleGrid(described, ls);
  int asked[6], got[6];
  StretchedExtent(whole, pieces, asked);
  ExtentOf(piece, got);
  if (!CoversExtent(asked, got)) {
    ThrowExtentShortfall(pieces, asked, got, "the stretched grid's piece and ghost layers",
                         "; save its output and read it back");
  }
  setup.Samples = SamplesOf(pieces, got, false);
  const std::array<int, 3>& d = setup.Samples.Dims;
  ArrayInput input(nullptr, arrays, false, scene.medium);
  input.Grid = setup.Whole;
  input.Grid.dims = d;
  setup.Resolved = schlieren::planScene(scene, setup.WholeGrid, input, setup.Samples.samples());
  setup.BuildBytes =
      schlieren::estimatedMediumBytes(scene, setup.WholeGrid, input, setup.Samples.samples());
  if (arrays.validMask) {
    for (vtkIdType i = 0; i < arrays.validMask->GetNumberOfTuples(); ++i) {
      if (arrays.validMask->GetTuple1(i) == 0) {
        throw InvalidInput("masked samples (vtkValidPointMask = 0) are filled over the whole "
                           "volume, which is not distributed yet: render this input on one rank");
      }
    }
  }
  std::string warning;
  setup.N = input.all(warning);
  if (!warning.empty()) {
    vtkWarningWithObjectMacro(self, << warning);
  }
  const std::size_t slab = std::size_t(d[0]) * std::size_t(d[1]);
  for (int k = 0; k < d[2]; ++k) {
    setup.Boundary.AddSlab(setup.N.data() + std::size_t(k) * slab, k, setup.Samples);
  }
  // The piece's points centred on the whole grid's centre, as one rank places them.
  std::vector<double> axis[3];
  for (int a = 0; a < 3; ++a) {
    vtkDataArray* c = Axis(whole, a);
    for (int i = 0; i < d[std::size_t(a)]; ++i) {
      axis[a].push_back(
          (c->GetTuple1(i + setup.Samples.Offset[std::size_t(a)]) - setup.Whole.centre[a]) * ls);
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

// Every rank's owned box in metres: a logical piece of a rectilinear grid
// is the box between its axes' coordinates at the cuts.
std::vector<schlieren::Box> OwnedBoxes(vtkRectilinearGrid* whole, const Pieces& pieces,
                                       const InputGrid& g, double ls, const schlieren::Box& box) {
  std::vector<schlieren::Box> boxes;
  for (const schlieren::PieceExtent& e : pieces.Owned) {
    schlieren::Box b = box;
    for (int a = 0; a < 3; ++a) {
      vtkDataArray* c = Axis(whole, a);
      const int cells = int(c->GetNumberOfTuples()) - 1;
      double& lo = a == 0 ? b.lo.x : a == 1 ? b.lo.y : b.lo.z;
      double& hi = a == 0 ? b.hi.x : a == 1 ? b.hi.y : b.hi.z;
      lo = e.lo[a] == 0 ? lo : (c->GetTuple1(e.lo[a]) - g.centre[a]) * ls;
      hi = e.hi[a] == cells ? hi : (c->GetTuple1(e.hi[a]) - g.centre[a]) * ls;
    }
    boxes.push_back(b);
  }
  return boxes;
}

// The smallest cell along any axis, metres.
double SmallestCell(vtkRectilinearGrid* whole, double ls) {
  double least = INFINITY;
  for (int a = 0; a < 3; ++a) {
    vtkDataArray* c = Axis(whole, a);
    for (vtkIdType i = 0; i + 1 < c->GetNumberOfTuples(); ++i) {
      least = std::min(least, std::fabs(c->GetTuple1(i + 1) - c->GetTuple1(i)) * ls);
    }
  }
  return least;
}

} // namespace

std::string StretchedRefusal(vtkRectilinearGrid* whole, const Pieces& pieces, bool cells) {
  const std::array<bool, 3> down = DecreasingAxes(whole);
  if (down[0] || down[1] || down[2]) {
    return "stretched (unevenly spaced) rectilinear grids with decreasing coordinates are not "
           "distributed yet";
  }
  if (cells) {
    return "stretched (unevenly spaced) rectilinear grids of cell data are not distributed yet";
  }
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
                           const Pieces& pieces, std::string problem, vtkImageData* film,
                           vtkImageData* map) {
  ControllerExchange exchange(pieces.Controller);
  Agree(exchange, problem);
  // Every rank traces the map's rays if any rank's map is wanted.
  const bool sourceMap = exchange.allMax({map ? 1.0 : 0.0})[0] > 0;
  StretchedSetup setup;
  try {
    SetUp(self, scene, whole, piece, arrays, pieces, setup);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  const double ambient = WholeBoundaryMean(exchange, setup.Boundary);
  const schlieren::Box box = setup.WholeGrid.bounds;
  const std::unique_ptr<schlieren::CurvilinearMedium> medium =
      CurvilinearPiece(setup.Samples, setup.Points, setup.N, box, ambient, problem);
  Agree(exchange, problem);
  const int axis = setup.Resolved.config.axis;
  const schlieren::DeflectionColumns columns =
      WholeCurvilinearColumns(exchange, *medium, pieces, setup.Samples, axis);
  std::array<double, 3> bound{INFINITY, INFINITY, INFINITY};
  bound[static_cast<std::size_t>(axis)] = schlieren::CurvilinearMedium::boundOf(columns);
  const double ls = scene.lengthScale;
  schlieren::DistributedMedium<schlieren::CurvilinearMedium> distributed(
      *medium, exchange, box, OwnedBoxes(whole, pieces, setup.Whole, ls, box), ambient, bound,
      2.0 * SmallestCell(whole, ls), [self] { return self->GetAbortExecute() != 0; });
  distributed.setColumns(columns);
  ProgressAdapter progress(self, false);
  const schlieren::RenderOutputs out = schlieren::renderThrough(
      distributed, scene, setup.Resolved, OptionsFor(self, sourceMap), &progress, setup.Whole.kind);
  WritePieceRender(exchange, distributed.stats(), pieces, setup.Samples, setup.BuildBytes, scene,
                   out, setup.Whole, film, map);
}

} // namespace schlierenvtk
