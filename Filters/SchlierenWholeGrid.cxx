#include "SchlierenWholeGrid.h"

#include "vtkAlgorithm.h"
#include "vtkAlgorithmOutput.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkRectilinearGrid.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredGrid.h"

#include <cmath>

namespace schlierenvtk {

namespace {
using SDDP = vtkStreamingDemandDrivenPipeline;

vtkSmartPointer<vtkImageData> WholeImage(vtkInformation* inInfo, const int whole[6]) {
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

// Per axis: the piece's first point (in the whole extent), its count and
// its coordinates.
std::vector<double> PieceAxes(vtkRectilinearGrid* piece, const int whole[6]) {
  std::vector<double> mine;
  int extent[6];
  piece->GetExtent(extent);
  vtkDataArray* coords[3] = {piece->GetXCoordinates(), piece->GetYCoordinates(),
                             piece->GetZCoordinates()};
  for (int a = 0; a < 3; ++a) {
    const vtkIdType n = coords[a] ? coords[a]->GetNumberOfTuples() : 0;
    const bool fits = n == extent[2 * a + 1] - extent[2 * a] + 1;
    mine.push_back(extent[2 * a] - whole[2 * a]);
    mine.push_back(fits ? double(n) : 0.0);
    for (vtkIdType i = 0; fits && i < n; ++i) {
      mine.push_back(coords[a]->GetTuple1(i));
    }
  }
  return mine;
}

// The whole axes from every rank's PieceAxes; NaN where no piece holds a
// point (the grid's own check then names it).
vtkSmartPointer<vtkRectilinearGrid> WholeAxes(schlieren::PieceExchange& exchange,
                                              vtkRectilinearGrid* piece, const int whole[6]) {
  const std::vector<double> all = AllGatherAny(exchange, PieceAxes(piece, whole));
  vtkNew<vtkDoubleArray> axes[3];
  for (int a = 0; a < 3; ++a) {
    const vtkIdType n = whole[2 * a + 1] - whole[2 * a] + 1;
    axes[a]->SetNumberOfTuples(n);
    axes[a]->Fill(NAN);
  }
  std::size_t at = 0;
  for (int r = 0; r < exchange.size(); ++r) {
    for (int a = 0; a < 3; ++a) {
      const vtkIdType first = vtkIdType(all[at]), count = vtkIdType(all[at + 1]);
      at += 2;
      for (vtkIdType i = 0; i < count; ++i, ++at) {
        const vtkIdType w = first + i;
        if (w >= 0 && w < axes[a]->GetNumberOfTuples() && std::isnan(axes[a]->GetValue(w))) {
          axes[a]->SetValue(w, all[at]);
        }
      }
    }
  }
  auto grid = vtkSmartPointer<vtkRectilinearGrid>::New();
  grid->SetExtent(const_cast<int*>(whole));
  grid->SetXCoordinates(axes[0]);
  grid->SetYCoordinates(axes[1]);
  grid->SetZCoordinates(axes[2]);
  return grid;
}

} // namespace

vtkSmartPointer<vtkDataSet> WholeGrid(schlieren::PieceExchange& exchange, vtkInformation* inInfo,
                                      vtkDataSet* piece, const Pieces& pieces) {
  if (auto* rg = vtkRectilinearGrid::SafeDownCast(piece)) {
    return WholeAxes(exchange, rg, pieces.Whole);
  }
  return WholeImage(inInfo, pieces.Whole);
}

void ExtentOf(vtkDataSet* piece, int extent[6]) {
  if (auto* image = vtkImageData::SafeDownCast(piece)) {
    image->GetExtent(extent);
  } else if (auto* rg = vtkRectilinearGrid::SafeDownCast(piece)) {
    rg->GetExtent(extent);
  } else if (auto* sg = vtkStructuredGrid::SafeDownCast(piece)) {
    sg->GetExtent(extent);
  }
}

std::array<bool, 3> DecreasingAxes(vtkDataSet* whole) {
  std::array<bool, 3> down{false, false, false};
  if (auto* rg = vtkRectilinearGrid::SafeDownCast(whole)) {
    vtkDataArray* coords[3] = {rg->GetXCoordinates(), rg->GetYCoordinates(), rg->GetZCoordinates()};
    for (int a = 0; a < 3; ++a) {
      const vtkIdType n = coords[a] ? coords[a]->GetNumberOfTuples() : 0;
      down[std::size_t(a)] = n > 1 && coords[a]->GetTuple1(n - 1) < coords[a]->GetTuple1(0);
    }
  }
  return down;
}

Pieces Mirrored(const Pieces& pieces, const std::array<bool, 3>& reversed) {
  Pieces m = pieces;
  for (schlieren::PieceExtent& e : m.Owned) {
    for (int a = 0; a < 3; ++a) {
      const int cells = pieces.Whole[2 * a + 1] - pieces.Whole[2 * a];
      if (reversed[std::size_t(a)] && !e.empty()) {
        const int lo = e.lo[a];
        e.lo[a] = cells - e.hi[a];
        e.hi[a] = cells - lo;
      }
    }
  }
  return m;
}

void MirrorExtent(const int whole[6], const std::array<bool, 3>& reversed, int extent[6]) {
  for (int a = 0; a < 3; ++a) {
    if (reversed[std::size_t(a)]) {
      const int lo = extent[2 * a];
      extent[2 * a] = whole[2 * a] + (whole[2 * a + 1] - extent[2 * a + 1]);
      extent[2 * a + 1] = whole[2 * a] + (whole[2 * a + 1] - lo);
    }
  }
}

vtkDataSet* ReadWhole(vtkAlgorithm* self, const int whole[6]) {
  vtkAlgorithmOutput* from = self->GetInputConnection(0, 0);
  auto* executive = from ? SDDP::SafeDownCast(from->GetProducer()->GetExecutive()) : nullptr;
  if (!executive) {
    return nullptr;
  }
  const int port = from->GetIndex();
  vtkNew<vtkInformationVector> requests;
  requests->SetNumberOfInformationObjects(from->GetProducer()->GetNumberOfOutputPorts());
  vtkInformation* request = requests->GetInformationObject(port);
  request->Set(SDDP::UPDATE_EXTENT(), whole, 6);
  request->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
  request->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
  request->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  executive->Update(port, requests);
  return vtkDataSet::SafeDownCast(from->GetProducer()->GetOutputDataObject(port));
}

} // namespace schlierenvtk
