// Where the reconstruction's lattice meets the mesh: a lattice that fits the
// mesh whether its points are stored as floats or doubles, and a solid
// body's outline where its walls lie on the lattice's nodes.
#include "FilterTestSupport.h"
#include "vtkSchlierenImageFilter.h"

#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include <array>
#include <cmath>
#include <vector>

namespace {

using namespace schlierentest;

// n[0] x n[1] x n[2] cubes of side `side` from `origin`, points as floats or
// doubles; cell array rho, a bump about the middle. The cells whose indices
// along x and y lie in [hole0, hole1) are left out (a body across z).
vtkSmartPointer<vtkUnstructuredGrid> Cubes(const std::array<int, 3>& n, double side, double origin,
                                           bool floats, int hole0 = 0, int hole1 = 0) {
  auto ug = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataType(floats ? VTK_FLOAT : VTK_DOUBLE);
  for (int k = 0; k <= n[2]; ++k)
    for (int j = 0; j <= n[1]; ++j)
      for (int i = 0; i <= n[0]; ++i)
        points->InsertNextPoint(origin + i * side, origin + j * side, origin + k * side);
  ug->SetPoints(points);
  auto id = [&n](int i, int j, int k) { return vtkIdType(i + (n[0] + 1) * (j + (n[1] + 1) * k)); };
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  const double middle[3] = {0.5 * n[0], 0.5 * n[1], 0.5 * n[2]};
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        if (i >= hole0 && i < hole1 && j >= hole0 && j < hole1) continue;
        const std::array<vtkIdType, 8> c = hexCorners(id, i, j, k);
        ug->InsertNextCell(VTK_HEXAHEDRON, 8, c.data());
        const double d[3] = {i + 0.5 - middle[0], j + 0.5 - middle[1], k + 0.5 - middle[2]};
        rho->InsertNextValue(1.2 + 0.3 * std::exp(-(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / 8));
      }
  ug->GetCellData()->AddArray(rho);
  return ug;
}

vtkSmartPointer<vtkSchlierenImageFilter> FilterOf(vtkUnstructuredGrid* ug, int pixels) {
  auto f = vtkSmartPointer<vtkSchlierenImageFilter>::New();
  f->SetInputData(ug);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "rho");
  f->SetModeToShadowgraph();
  f->SetImageResolution(pixels, pixels);
  return f;
}

double LatticeNodes(vtkSchlierenImageFilter* f) {
  vtkDataArray* a = f->GetOutput(0)->GetFieldData()->GetArray("ReconstructionSamples");
  return a ? a->GetTuple1(0) : -1;
}

} // namespace

// 16 cubes of 0.1 from 0.05 along each axis: an extent of 1.6 over a cell
// size of 0.1, which float points round to 16.0000002 cells: 16 now (a
// count within 1e-5 of a whole one is that one), where it was 17, an 18^3
// lattice off the mesh whose film was 5.8 % of its contrast off the double
// points' film (now 1.2e-7 apart, float round-off).
TEST(FilterCoverage, FloatPointsFitTheLatticeAsDoublePointsDo) {
  std::vector<double> films[2];
  for (const bool floats : {false, true}) {
    auto f = FilterOf(Cubes({16, 16, 16}, 0.1, 0.05, floats), 48);
    f->SetScreenDistance(10.0);
    const UpdateErrors errors = UpdateCollectingErrors(f);
    ASSERT_TRUE(errors.Filter.empty()) << errors.Filter[0];
    EXPECT_EQ(LatticeNodes(f), 17.0 * 17.0 * 17.0) << (floats ? "float" : "double") << " points";
    vtkFloatArray* film = Irradiance(f->GetOutput(0));
    for (vtkIdType p = 0; p < film->GetNumberOfTuples(); ++p)
      films[floats].push_back(film->GetValue(p));
  }
  double largest = 0, contrast = 0;
  for (std::size_t p = 0; p < films[0].size(); ++p) {
    largest = std::max(largest, std::fabs(films[0][p] - films[1][p]));
    contrast = std::max(contrast, std::fabs(films[0][p] - 1.0));
  }
  EXPECT_GT(contrast, 1e-2);
  EXPECT_LT(largest, 1e-3 * contrast);
}

// A square body across the view, its walls on the lattice's nodes (20 x 20
// cubes of 0.05, a 4 x 4 hole in the middle, a lattice of the cells' size):
// the nodes on its walls are half solid, so the 100 x 100 film blocks the
// hole's own 20 x 20 pixels, with float points as with double ones. Before,
// most wall nodes counted as gas and the outline lay inside the walls (232
// pixels; with float points a 22 x 22 x 6 lattice off the mesh, 380).
TEST(FilterCoverage, ABodyWhoseWallsLieOnNodesBlocksItsOutline) {
  for (const bool floats : {false, true}) {
    auto f = FilterOf(Cubes({20, 20, 4}, 0.05, 0.0, floats, 8, 12), 100);
    f->SetScreenDistance(0.0);
    const UpdateErrors errors = UpdateCollectingErrors(f);
    ASSERT_TRUE(errors.Filter.empty()) << errors.Filter[0];
    EXPECT_EQ(LatticeNodes(f), 21.0 * 21.0 * 5.0);
    vtkImageData* film = f->GetOutput(0);
    int dark = 0, darkInside = 0;
    for (vtkIdType p = 0; p < film->GetNumberOfPoints(); ++p) {
      if (!(Irradiance(film)->GetValue(p) < 0.5)) continue;
      ++dark;
      const vtkIdType i = p % 100, j = p / 100; // the film spans the data's 1 m
      if (i >= 40 && i < 60 && j >= 40 && j < 60) ++darkInside;
    }
    EXPECT_EQ(dark, 400) << (floats ? "float" : "double") << " points";
    EXPECT_EQ(darkInside, dark);
  }
}
