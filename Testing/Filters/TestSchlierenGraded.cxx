// Unstructured meshes graded toward a wall: reconstructed on nested levels
// that follow the grading (GradedLevels.h), one lattice where asked for or
// where the mesh is not graded, and the level count said in the film.
#include "FilterTestSupport.h"
#include "vtkSchlierenImageFilter.h"

#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace {

using namespace schlierentest;

// n x n hexahedra across the unit cube, `layers` along y graded geometrically
// toward y = 0 (the last layer `stretch` times the first); cell array rho: a
// thin layer at the wall and a bump. hole: no cells over x, y in 0.4 .. 0.6
// (a body the mesh surrounds, across z).
vtkSmartPointer<vtkUnstructuredGrid> GradedHexes(int n, int layers, double stretch,
                                                 bool hole = false) {
  const double r = std::pow(stretch, 1.0 / (layers - 1));
  std::vector<double> y{0.0};
  for (int j = 0; j < layers; ++j)
    y.push_back(stretch == 1 ? double(j + 1) / layers
                             : y.back() + (r - 1) / (std::pow(r, layers) - 1) * std::pow(r, j));
  y.back() = 1;
  auto ug = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= layers; ++j)
      for (int i = 0; i <= n; ++i)
        points->InsertNextPoint(double(i) / n, y[std::size_t(j)], double(k) / n);
  ug->SetPoints(points);
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  auto id = [n, layers](int i, int j, int k) {
    return vtkIdType(i + (n + 1) * (j + (layers + 1) * k));
  };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < layers; ++j)
      for (int i = 0; i < n; ++i) {
        const std::array<vtkIdType, 8> c = schlierentest::hexCorners(id, i, j, k);
        const double x = (i + 0.5) / n, z = (k + 0.5) / n;
        const double yc = 0.5 * (y[std::size_t(j)] + y[std::size_t(j + 1)]);
        if (hole && std::fabs(x - 0.5) < 0.1 && std::fabs(yc - 0.5) < 0.1) continue;
        ug->InsertNextCell(VTK_HEXAHEDRON, 8, c.data());
        const double r2 = (x - 0.5) * (x - 0.5) + (yc - 0.1) * (yc - 0.1) + (z - 0.5) * (z - 0.5);
        rho->InsertNextValue(1.2 - 0.3 * std::exp(-yc / 0.02) + 0.2 * std::exp(-r2 / 0.01));
      }
  ug->GetCellData()->AddArray(rho);
  return ug;
}

vtkSmartPointer<vtkSchlierenImageFilter> FilterOf(vtkUnstructuredGrid* ug) {
  auto f = vtkSmartPointer<vtkSchlierenImageFilter>::New();
  f->SetInputData(ug);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "rho");
  f->SetImageResolution(24, 24);
  f->SetScreenDistance(0.5);
  return f;
}

// The film's ReconstructionLevels, or -1 when it has none (or no film came).
int LevelsTaken(vtkSchlierenImageFilter* f) {
  const UpdateErrors errors = UpdateCollectingErrors(f);
  EXPECT_TRUE(errors.Filter.empty()) << (errors.Filter.empty() ? "" : errors.Filter[0]);
  vtkDataArray* a = f->GetOutput(0)->GetFieldData()->GetArray("ReconstructionLevels");
  return a ? int(a->GetTuple1(0)) : -1;
}

} // namespace

// 100:1 toward the wall takes levels by itself; ReconstructionLevels 1 and a
// ReconstructionSpacing keep the one lattice, and so does a uniform mesh.
TEST(FilterGraded, GradedMeshesTakeLevelsOthersOneLattice) {
  auto graded = GradedHexes(10, 24, 100);
  auto f = FilterOf(graded);
  const int automatic = LevelsTaken(f);
  EXPECT_GE(automatic, 3);
  auto levels = vtkSmartPointer<vtkImageData>::New();
  levels->DeepCopy(f->GetOutput(0));
  f->SetReconstructionLevels(2);
  EXPECT_EQ(LevelsTaken(f), 2);
  f->SetReconstructionLevels(1);
  EXPECT_EQ(LevelsTaken(f), 1);
  // The two routes differ where the wall's layer is.
  vtkFloatArray *a = Irradiance(levels), *b = Irradiance(f->GetOutput(0));
  ASSERT_TRUE(a && b && a->GetNumberOfTuples() == b->GetNumberOfTuples());
  double most = 0;
  for (vtkIdType q = 0; q < a->GetNumberOfTuples(); ++q)
    most = std::max(most, std::fabs(double(a->GetValue(q)) - double(b->GetValue(q))));
  EXPECT_GT(most, 1e-3);
  f->SetReconstructionLevels(0);
  f->SetReconstructionSpacing(0.05);
  EXPECT_EQ(LevelsTaken(f), 1);
  EXPECT_EQ(LevelsTaken(FilterOf(GradedHexes(10, 10, 1))), 1);
}

// A body the mesh surrounds: its mask is the one lattice's, so the graded
// mesh keeps that lattice, and the filter says why.
TEST(FilterGraded, SolidBodiesKeepTheOneLattice) {
  auto f = FilterOf(GradedHexes(10, 24, 100, /*hole=*/true));
  vtkNew<MessageObserver> warnings;
  f->AddObserver(vtkCommand::WarningEvent, warnings);
  EXPECT_EQ(LevelsTaken(f), 1);
  EXPECT_TRUE(warnings->Saw("holds solid bodies: reconstructed on one lattice"));
  f->SetSolidBodies(vtkSchlierenImageFilter::SOLID_NONE);
  EXPECT_GE(LevelsTaken(f), 3);
}

// A graded mesh only a few cells across: on its levels, as on one lattice,
// most cells lie near its faces and hold fewer than the quadratics, and the
// filter says so (3 cells across: 28,949 of 56,277 level cells, 51 %; 2
// cells across are thin data, whose supports widen to hold the quadratics);
// a mesh ten cells across does not.
TEST(FilterWarns, GradedLevelsWhereTooFewSamplesHoldTheQuadratics) {
  for (const int across : {3, 10}) {
    auto f = FilterOf(GradedHexes(across, 24, 100));
    vtkNew<MessageObserver> warnings;
    f->AddObserver(vtkCommand::WarningEvent, warnings);
    EXPECT_GE(LevelsTaken(f), 2) << across << " cells across";
    EXPECT_EQ(warnings->Saw("holds only linear or constant terms"), across == 3)
        << across << " cells across";
  }
}

TEST(FilterGraded, LevelCountOutOfRangeIsRefusedByName) {
  for (int bad : {-1, 9}) {
    auto f = FilterOf(GradedHexes(6, 12, 100));
    f->SetReconstructionLevels(bad);
    ExpectRefused(f, {"ReconstructionLevels", "0 .. 8", std::to_string(bad)});
  }
}

// The levels' memory is counted before any is allocated: refused naming the
// levels and the remedy's property.
TEST(FilterGraded, LevelsThatWouldNotFitAreRefused) {
  auto f = FilterOf(GradedHexes(10, 24, 100));
  f->SetReconstructionLevels(8);
  setenv("SCHLIEREN_MEMORY_BUDGET", "3e6", 1);
  ExpectRefused(f, {"levels of", "ReconstructionLevels"});
  unsetenv("SCHLIEREN_MEMORY_BUDGET");
}

namespace {

// A 2D case extruded: n x n hexahedra over the unit square, `layers` of them
// across a depth of 0.1, rho (a Gaussian in x, y) at the points and at the
// cell centres.
vtkSmartPointer<vtkUnstructuredGrid> Slab(int n, int layers) {
  auto ug = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> atPoints, atCells;
  atPoints->SetName("rho");
  atCells->SetName("rho");
  const auto rho = [](double x, double y) {
    return 1.2 + 0.3 * std::exp(-((x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5)) / 0.02);
  };
  for (int k = 0; k <= layers; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        points->InsertNextPoint(double(i) / n, double(j) / n, 0.1 * k / layers);
        atPoints->InsertNextValue(rho(double(i) / n, double(j) / n));
      }
  ug->SetPoints(points);
  auto id = [n](int i, int j, int k) { return vtkIdType(i + (n + 1) * (j + (n + 1) * k)); };
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::array<vtkIdType, 8> c = schlierentest::hexCorners(id, i, j, k);
        ug->InsertNextCell(VTK_HEXAHEDRON, 8, c.data());
        atCells->InsertNextValue(rho((i + 0.5) / n, (j + 0.5) / n));
      }
  ug->GetPointData()->AddArray(atPoints);
  ug->GetCellData()->AddArray(atCells);
  return ug;
}

// The slab's film from rho at `association`; `linear`: whether the filter
// warned of a linear fit.
std::vector<float> SlabFilm(vtkUnstructuredGrid* ug, int association, bool& linear,
                            int degree = 2) {
  auto f = FilterOf(ug);
  f->SetInputArrayToProcess(0, 0, 0, association, "rho");
  f->SetReconstructionDegree(degree);
  vtkNew<MessageObserver> warnings;
  f->AddObserver(vtkCommand::WarningEvent, warnings);
  f->Update();
  linear = warnings->Saw("holds only linear or constant terms");
  vtkFloatArray* film = Irradiance(f->GetOutput());
  if (!film) return {};
  return {film->GetPointer(0), film->GetPointer(0) + film->GetNumberOfValues()};
}

double LargestDifference(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size() || a.empty()) return INFINITY;
  double largest = 0;
  for (std::size_t p = 0; p < a.size(); ++p)
    largest = std::max(largest, double(std::fabs(a[p] - b[p])));
  return largest;
}

} // namespace

// A 2D case extruded one cell thick: its points lie on two planes, and the
// supports widen across them (the data's thickness known) to hold the
// quadratics, as the cell centres' do: no warning of a linear fit for
// either, and the two films of the same field agree.
TEST(FilterWarns, PointsOfAMeshOneCellThickHoldTheQuadratics) {
  const auto ug = Slab(20, 1);
  bool linearPoints = true, linearCells = true;
  const std::vector<float> points =
      SlabFilm(ug, vtkDataObject::FIELD_ASSOCIATION_POINTS, linearPoints);
  const std::vector<float> cells =
      SlabFilm(ug, vtkDataObject::FIELD_ASSOCIATION_CELLS, linearCells);
  EXPECT_FALSE(linearPoints);
  EXPECT_FALSE(linearCells);
  const double largest = LargestDifference(points, cells);
  std::cout << "points against cells: largest difference " << largest << "\n";
  EXPECT_LT(largest, 1e-3); // 3.1e-4; 3.5e-3 with supports sized for a volume
}

// The same flow two cells thick: its cell centres lie on two planes, where
// the constant and z^2 are one term to the fit; the fit keeps the constant
// (so the value between the planes is right), and the film is the one-cell
// slab's.
TEST(FilterGrids, ASlabTwoCellsThickGivesTheOneCellFilm) {
  bool linear = true;
  const std::vector<float> one =
      SlabFilm(Slab(20, 1), vtkDataObject::FIELD_ASSOCIATION_CELLS, linear);
  const std::vector<float> two =
      SlabFilm(Slab(20, 2), vtkDataObject::FIELD_ASSOCIATION_CELLS, linear);
  EXPECT_FALSE(linear);
  const double largest = LargestDifference(one, two);
  std::cout << "two cells thick against one: largest difference " << largest << "\n";
  EXPECT_LT(largest, 5e-3); // 4.0e-4; 0.020 where the fit dropped the constant for z^2
}

// The cell centres of a slab one cell thick lie on one plane: the cubic
// terms need samples spread along all three axes, so ReconstructionDegree 3
// is the quadratic fit there, reach and all (the same film to the bit).
TEST(FilterGrids, TheCubicFitOfASlabOneCellThickIsTheQuadraticOne) {
  bool linear = true;
  const std::vector<float> quadratic =
      SlabFilm(Slab(20, 1), vtkDataObject::FIELD_ASSOCIATION_CELLS, linear, 2);
  const std::vector<float> cubic =
      SlabFilm(Slab(20, 1), vtkDataObject::FIELD_ASSOCIATION_CELLS, linear, 3);
  EXPECT_EQ(LargestDifference(quadratic, cubic), 0.0);
}
