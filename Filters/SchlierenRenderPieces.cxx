#include "SchlierenRenderPieces.h"

#include "SchlierenOutputs.h"
#include "SchlierenRender.h"

#include "vtkAlgorithm.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "schlieren/medium/SplineMedium.h"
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

// What a rank holds of a render over several ranks, before the medium.
struct PieceSetup {
  Plan Whole; // the whole volume's plan
  schlierenvtk::InputGrid Grid;
  schlierenvtk::PieceSamples Samples;
  std::vector<double> N; // n over the piece and its ghosts
};

// The whole volume from the input's information, with no samples.
vtkSmartPointer<vtkImageData> WholeStub(vtkInformation* inInfo, const int whole[6]) {
  auto stub = vtkSmartPointer<vtkImageData>::New();
  double origin[3] = {0, 0, 0}, spacing[3] = {1, 1, 1};
  if (inInfo->Has(vtkDataObject::ORIGIN())) {
    inInfo->Get(vtkDataObject::ORIGIN(), origin);
  }
  if (inInfo->Has(vtkDataObject::SPACING())) {
    inInfo->Get(vtkDataObject::SPACING(), spacing);
  }
  stub->SetExtent(const_cast<int*>(whole));
  stub->SetOrigin(origin);
  stub->SetSpacing(spacing);
  return stub;
}

// This rank's plan and index (local work: errors are agreed on afterwards).
void SetUpPiece(vtkAlgorithm* self, const schlieren::Scene& scene, vtkInformation* inInfo,
                vtkImageData* input, const schlierenvtk::IndexArrays& arrays, bool cells,
                const schlierenvtk::Pieces& pieces, PieceSetup& setup) {
  int asked[6], got[6];
  schlierenvtk::RequestedExtent(pieces, asked);
  const bool mine = !pieces.Owned[static_cast<std::size_t>(pieces.Rank)].empty();
  input->GetExtent(got);
  for (int a = 0; mine && a < 3; ++a) {
    if (got[2 * a] > asked[2 * a] || got[2 * a + 1] < asked[2 * a + 1]) {
      std::ostringstream what;
      what << "rank " << pieces.Rank << "'s input holds the extent [" << got[0] << ", " << got[1]
           << "] x [" << got[2] << ", " << got[3] << "] x [" << got[4] << ", " << got[5]
           << "], not all of the piece and " << schlierenvtk::kGhostLevels
           << " ghost layers it asked for, [" << asked[0] << ", " << asked[1] << "] x [" << asked[2]
           << ", " << asked[3] << "] x [" << asked[4] << ", " << asked[5] << "]";
      throw InvalidInput(what.str());
    }
  }
  setup.Samples = schlierenvtk::SamplesOf(pieces, mine ? got : asked, cells);
  const std::array<int, 3>& d = setup.Samples.Dims;
  setup.Whole = MakePlan(scene, WholeStub(inInfo, pieces.Whole), arrays, cells,
                         double(d[0]) * double(d[1]) * double(d[2]));
  if (!mine) {
    return;
  }
  if (arrays.validMask) {
    for (vtkIdType i = 0; i < arrays.validMask->GetNumberOfTuples(); ++i) {
      if (arrays.validMask->GetTuple1(i) == 0) {
        throw InvalidInput("masked samples (vtkValidPointMask = 0) are filled over the whole "
                           "volume, which is not distributed yet: render this input on one rank");
      }
    }
  }
  setup.Grid = setup.Whole.Grid;
  setup.Grid.dims = d;
  setup.Grid.grid.dims = d;
  const schlieren::UniformGrid& g = setup.Whole.Grid.grid;
  const std::array<int, 3>& o = setup.Samples.Offset;
  setup.Grid.grid.origin = {g.origin.x + o[0] * g.spacing.x, g.origin.y + o[1] * g.spacing.y,
                            g.origin.z + o[2] * g.spacing.z};
  setup.N = IndexFromArrays(self, scene, arrays, setup.Grid).n;
}

// The medium over this rank's piece (an ambient stand-in for an empty one),
// built as one rank builds it (by slabs where it would, see BuildsBySlabs), so
// that the coefficients round alike.
std::unique_ptr<schlieren::SplineMedium<float>>
BuildPieceMedium(const schlieren::Scene& scene, const schlierenvtk::IndexArrays& arrays,
                 PieceSetup& setup, double ambient) {
  using Medium = schlieren::SplineMedium<float>;
  if (setup.N.empty()) {
    schlieren::UniformGrid none;
    const std::vector<double> n(none.sampleCount(), ambient);
    return std::make_unique<Medium>(none, n.data(), n.size(), ambient);
  }
  std::unique_ptr<Medium> medium;
  if (BuildsBySlabs(scene, setup.Whole.Grid, arrays)) {
    const std::size_t slab = std::size_t(setup.Grid.dims[0]) * std::size_t(setup.Grid.dims[1]);
    const double* n = setup.N.data();
    medium = std::make_unique<Medium>(
        setup.Grid.grid,
        [n, slab](int k, double* out, bool) {
          std::copy(n + std::size_t(k) * slab, n + std::size_t(k + 1) * slab, out);
        },
        ambient);
  } else {
    medium = std::make_unique<Medium>(setup.Grid.grid, setup.N.data(), setup.N.size(), ambient,
                                      scene.medium.gradient);
  }
  setup.N = {};
  return medium;
}

// Collective: every rank's trace counts and owned cells, in rank order.
std::vector<double> PieceStats(schlieren::PieceExchange& exchange,
                               const schlieren::PieceTraceStats& st,
                               const schlierenvtk::Pieces& pieces) {
  const schlieren::PieceExtent& own = pieces.Owned[static_cast<std::size_t>(pieces.Rank)];
  double cells = 1;
  for (int a = 0; a < 3; ++a) {
    cells *= own.empty() ? 0.0 : double(own.hi[a] - own.lo[a]);
  }
  return exchange.allGather(
      {double(st.rounds), double(st.handedOff), double(st.received), st.bytesSent, cells});
}

} // namespace

void RenderPieces(vtkAlgorithm* self, const schlieren::Scene& scene, vtkInformation* inInfo,
                  vtkImageData* input, const schlierenvtk::IndexArrays& arrays, bool cells,
                  const schlierenvtk::Pieces& pieces, std::string problem, vtkImageData* film,
                  vtkImageData* map) {
  schlierenvtk::ControllerExchange exchange(pieces.Controller);
  schlierenvtk::Agree(exchange, problem);
  // An empty piece has no arrays to say where the samples sit; every rank
  // traces the map's rays if any rank's map is wanted.
  const std::vector<double> agreed = exchange.allMax({cells ? 1.0 : 0.0, map ? 1.0 : 0.0});
  cells = agreed[0] > 0;
  PieceSetup setup;
  try {
    SetUpPiece(self, scene, inInfo, input, arrays, cells, pieces, setup);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  schlierenvtk::Agree(exchange, problem);
  setup.Whole.Resolved.config.sourceMap = agreed[1] > 0;
  const double ambient = schlierenvtk::WholeBoundaryMean(exchange, setup.N, setup.Samples);
  std::unique_ptr<schlieren::SplineMedium<float>> piece;
  try {
    piece = BuildPieceMedium(scene, arrays, setup, ambient);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  schlierenvtk::Agree(exchange, problem);
  const schlieren::UniformGrid& g = setup.Whole.Grid.grid;
  const int axis = setup.Whole.Resolved.config.axis;
  std::array<double, 3> bound{INFINITY, INFINITY, INFINITY};
  bound[static_cast<std::size_t>(axis)] = schlierenvtk::WholeDeflectionBound(
      exchange, setup.Samples.OwnedHi[0] > setup.Samples.OwnedLo[0] ? piece.get() : nullptr,
      setup.Samples, axis, ambient, g.spacing[axis]);
  const schlieren::Box box = g.bounds();
  const schlieren::DistributedMedium<schlieren::SplineMedium<float>> medium(
      *piece, exchange, box, schlierenvtk::OwnedBoxes(pieces, g, box), ambient, bound,
      2.0 * std::min({g.spacing.x, g.spacing.y, g.spacing.z}),
      [self] { return self->GetAbortExecute() != 0; });
  Rendered out;
  const bool done = RenderThrough(self, medium, scene, setup.Whole, out, true);
  const std::vector<double> stats = PieceStats(exchange, medium.stats(), pieces);
  if (!done || pieces.Rank != 0) {
    return;
  }
  WriteOutputs(self, scene, out.Image, out.Layout, setup.Whole.Grid, film, map);
  AddPieceStats(stats, film);
}

void StandForWholeImage(vtkInformationVector* outputVector, vtkImageData* film, vtkImageData* map) {
  for (int port = 0; port < 2; ++port) {
    vtkInformation* info = outputVector->GetInformationObject(port);
    vtkDataObject* out = port == 0 ? static_cast<vtkDataObject*>(film) : map;
    if (out && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT())) {
      out->GetInformation()->Set(vtkDataObject::ALL_PIECES_EXTENT(),
                                 info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
    }
  }
}

} // namespace schlierenvtk
