// Cell data stand at their cells' centroids (the volume's, not the corners'
// mean): pyramids, concave polyhedra, and polyhedra cut into pieces (ParaView's
// OpenFOAM reader's default), which are one sample again.
#include "FilterTestSupport.h"
#include "SchlierenCellShape.h"
#include "vtkSchlierenImageFilter.h"

#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <vector>

namespace {

using namespace schlierentest;

constexpr int kCells = 12; // cubes per axis over the unit cube
constexpr int kPixels = 32;

// A linear density: every basis of the fit reproduces it, so samples at
// their cells' true centroids give one film whatever the cells' shapes.
double Rho(const double x[3]) {
  return 1.2 + 0.8 * x[0] + 0.5 * x[1] + 0.3 * x[2];
}

struct Mesh {
  vtkSmartPointer<vtkUnstructuredGrid> grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> rho;
  Mesh() {
    points->SetDataTypeToDouble();
    const int m = kCells + 1;
    for (int k = 0; k < m; ++k)
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i)
          points->InsertNextPoint(double(i) / kCells, double(j) / kCells, double(k) / kCells);
    grid->SetPoints(points);
    rho->SetName("rho");
  }
  vtkIdType Id(int i, int j, int k) const {
    return vtkIdType(i + (kCells + 1) * (j + (kCells + 1) * k));
  }
  void Add(int type, const std::vector<vtkIdType>& ids, const double at[3]) {
    grid->InsertNextCell(type, vtkIdType(ids.size()), ids.data());
    rho->InsertNextValue(Rho(at));
  }
  // A polyhedron of these faces (quadrilaterals), no value.
  void AddPolyhedron(const std::vector<std::array<vtkIdType, 4>>& faces) {
    std::vector<vtkIdType> stream, corners;
    for (const auto& face : faces) {
      stream.push_back(4);
      stream.insert(stream.end(), face.begin(), face.end());
      corners.insert(corners.end(), face.begin(), face.end());
    }
    std::sort(corners.begin(), corners.end());
    corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
    grid->InsertNextCell(VTK_POLYHEDRON, vtkIdType(corners.size()), corners.data(),
                         vtkIdType(faces.size()), stream.data());
  }
  vtkUnstructuredGrid* Done() {
    grid->GetCellData()->AddArray(rho);
    return grid;
  }
};

// The cube (i, j, k)'s six faces, each seen from outside anticlockwise.
std::vector<std::array<vtkIdType, 4>> CubeFaces(const Mesh& m, int i, int j, int k) {
  const auto c = [&](int a, int b, int d) { return m.Id(i + a, j + b, k + d); };
  return {{c(0, 0, 0), c(0, 0, 1), c(0, 1, 1), c(0, 1, 0)},
          {c(1, 0, 0), c(1, 1, 0), c(1, 1, 1), c(1, 0, 1)},
          {c(0, 0, 0), c(1, 0, 0), c(1, 0, 1), c(0, 0, 1)},
          {c(0, 1, 0), c(0, 1, 1), c(1, 1, 1), c(1, 1, 0)},
          {c(0, 0, 0), c(0, 1, 0), c(1, 1, 0), c(1, 0, 0)},
          {c(0, 0, 1), c(1, 0, 1), c(1, 1, 1), c(0, 1, 1)}};
}

std::array<double, 3> CubeCentre(int i, int j, int k) {
  return {(i + 0.5) / kCells, (j + 0.5) / kCells, (k + 0.5) / kCells};
}

vtkSmartPointer<vtkUnstructuredGrid> Hexahedra() {
  Mesh m;
  for (int k = 0; k < kCells; ++k)
    for (int j = 0; j < kCells; ++j)
      for (int i = 0; i < kCells; ++i) {
        const std::array<vtkIdType, 8> c =
            hexCorners([&](int a, int b, int d) { return m.Id(a, b, d); }, i, j, k);
        m.Add(VTK_HEXAHEDRON, {c.begin(), c.end()}, CubeCentre(i, j, k).data());
      }
  return m.Done();
}

// Each cube cut into six pyramids on its faces, their apex a point at its
// centre. `pieces`: each pyramid carries the cube's value, as a reader that
// cuts a polyhedron gives it; otherwise the value at its own centroid (a
// quarter of the way from its base to its apex; its corners' mean lies at a
// fifth).
vtkSmartPointer<vtkUnstructuredGrid> Pyramids(bool pieces) {
  Mesh m;
  for (int k = 0; k < kCells; ++k)
    for (int j = 0; j < kCells; ++j)
      for (int i = 0; i < kCells; ++i) {
        const std::array<double, 3> centre = CubeCentre(i, j, k);
        const vtkIdType apex = m.points->InsertNextPoint(centre.data());
        for (const auto& face : CubeFaces(m, i, j, k)) {
          double base[3] = {0, 0, 0}, at[3];
          for (vtkIdType id : face) {
            double p[3];
            m.points->GetPoint(id, p);
            for (int a = 0; a < 3; ++a)
              base[a] += 0.25 * p[a];
          }
          for (int a = 0; a < 3; ++a)
            at[a] = pieces ? centre[std::size_t(a)]
                           : base[a] + 0.25 * (centre[std::size_t(a)] - base[a]);
          m.Add(VTK_PYRAMID, {face[0], face[1], face[2], face[3], apex}, at);
        }
      }
  return m.Done();
}

// The outer faces of the cubes (i, j) on layer k, one polyhedron: each
// cube's faces but those two of its cubes share, seen from outside.
std::vector<std::array<vtkIdType, 4>>
OuterFaces(const Mesh& m, const std::vector<std::array<int, 2>>& cubes, int k) {
  std::map<std::array<vtkIdType, 4>, int> seen; // a face by its sorted corners
  std::vector<std::array<vtkIdType, 4>> all, outer;
  for (const auto& cube : cubes)
    for (const auto& face : CubeFaces(m, cube[0], cube[1], k)) {
      auto key = face;
      std::sort(key.begin(), key.end());
      ++seen[key];
      all.push_back(face);
    }
  for (const auto& face : all) {
    auto key = face;
    std::sort(key.begin(), key.end());
    if (seen[key] == 1) outer.push_back(face);
  }
  return outer;
}

// Each 2 x 2 block of cubes (in x and y) as an L of three cubes, one concave
// polyhedron (its 14 outer faces), and the fourth cube a hexahedron.
vtkSmartPointer<vtkUnstructuredGrid> ConcavePolyhedra() {
  Mesh m;
  for (int k = 0; k < kCells; ++k)
    for (int j = 0; j < kCells; j += 2)
      for (int i = 0; i < kCells; i += 2) {
        m.AddPolyhedron(OuterFaces(m, {{{i, j}}, {{i + 1, j}}, {{i, j + 1}}}, k));
        double centroid[3];
        for (int a = 0; a < 3; ++a) {
          const std::array<double, 3> c0 = CubeCentre(i, j, k), c1 = CubeCentre(i + 1, j, k),
                                      c2 = CubeCentre(i, j + 1, k);
          centroid[a] = (c0[std::size_t(a)] + c1[std::size_t(a)] + c2[std::size_t(a)]) / 3.0;
        }
        m.rho->InsertNextValue(Rho(centroid));
        const std::array<vtkIdType, 8> c =
            hexCorners([&](int a, int b, int d) { return m.Id(a, b, d); }, i + 1, j + 1, k);
        m.Add(VTK_HEXAHEDRON, {c.begin(), c.end()}, CubeCentre(i + 1, j + 1, k).data());
      }
  return m.Done();
}

// The shadowgraph of cell rho on one lattice (the cubes' spacing) for all.
std::vector<float> Film(vtkUnstructuredGrid* ug) {
  vtkNew<vtkSchlierenImageFilter> f;
  f->SetInputData(ug);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "rho");
  f->SetImageResolution(kPixels, kPixels);
  f->SetScreenDistance(0.5);
  f->SetReconstructionSpacing(1.0 / kCells);
  const UpdateErrors errors = UpdateCollectingErrors(f);
  EXPECT_TRUE(errors.Filter.empty()) << (errors.Filter.empty() ? "" : errors.Filter[0]);
  vtkFloatArray* film = Irradiance(f->GetOutput());
  if (!film) return {};
  return {film->GetPointer(0), film->GetPointer(0) + film->GetNumberOfValues()};
}

// The largest difference of two films over their middle half (the faces'
// own closures aside), and the second's largest |I - 1| there.
double Largest(const std::vector<float>& a, const std::vector<float>& b, double& spread) {
  if (a.size() != b.size() || a.size() != std::size_t(kPixels * kPixels)) return INFINITY;
  double largest = 0;
  spread = 0;
  for (int j = kPixels / 4; j < 3 * kPixels / 4; ++j)
    for (int i = kPixels / 4; i < 3 * kPixels / 4; ++i) {
      const std::size_t p = std::size_t(i + kPixels * j);
      largest = std::max(largest, double(std::fabs(a[p] - b[p])));
      spread = std::max(spread, double(std::fabs(b[p] - 1.0f)));
    }
  return largest;
}

} // namespace

// Six pyramids carrying one cube's value are that cube, one sample.
TEST(FilterCellShapes, PolyhedraCutIntoPiecesAreWholeAgain) {
  const std::vector<float> hexes = Film(Hexahedra());
  double spread = 0;
  const double largest = Largest(Film(Pyramids(true)), hexes, spread);
  std::cout << "a cube's six pyramids of its value against the cube: largest difference " << largest
            << "\n";
  EXPECT_LT(largest, 1e-5);
}

namespace {

// Cell c's shape through the filter's own code.
schlierenvtk::CellShape Shape(vtkUnstructuredGrid* ug, vtkIdType c) {
  vtkNew<vtkGenericCell> cell;
  vtkNew<vtkIdList> ids;
  vtkNew<vtkPoints> tets;
  ug->GetCell(c, cell);
  return schlierenvtk::ShapeOf(cell, ids, tets);
}

void ExpectShape(const schlierenvtk::CellShape& s, double volume, const std::array<double, 3>& c,
                 const char* what) {
  EXPECT_NEAR(s.volume, volume, 1e-12 * volume) << what;
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(s.centroid[a], c[std::size_t(a)], 1e-14) << what << ", axis " << a;
}

} // namespace

// A pyramid's centroid lies a quarter of the way from its base to its apex
// (its corners' mean at a fifth).
TEST(FilterCellShapes, APyramidStandsAtItsCentroid) {
  const auto ug = Pyramids(false);
  const double h = 1.0 / kCells;
  // Cube 0's first pyramid: the face x = 0, the apex at the cube's centre.
  ExpectShape(Shape(ug, 0), h * h * h / 6, {0.25 * 0.5 * h, 0.5 * h, 0.5 * h}, "pyramid");
}

// An L of three cubes, one concave polyhedron: volume 3 cubes (VTK's
// tetrahedra of it fill its convex hull, 3.5), centroid the cubes' mean.
TEST(FilterCellShapes, AConcavePolyhedronKeepsItsVolumeAndCentroid) {
  const auto ug = ConcavePolyhedra();
  const double h = 1.0 / kCells;
  ASSERT_EQ(ug->GetCellType(0), VTK_POLYHEDRON);
  ExpectShape(Shape(ug, 0), 3 * h * h * h, {2.5 / 3 * h, 2.5 / 3 * h, 0.5 * h}, "L polyhedron");
}

// Faces that do not close one oriented surface (one turned over): the
// volume and centroid of VTK's tetrahedra stand, a cube's here.
TEST(FilterCellShapes, APolyhedronWithAFaceTurnedFallsBackToTetrahedra) {
  Mesh m;
  auto faces = CubeFaces(m, 0, 0, 0);
  std::swap(faces[0][1], faces[0][3]);
  m.AddPolyhedron(faces);
  const double h = 1.0 / kCells;
  ExpectShape(Shape(m.grid, 0), h * h * h, {0.5 * h, 0.5 * h, 0.5 * h}, "cube, a face turned");
}

namespace {

// SplitPolyhedra on cell rho of ug: how many cells stand for themselves.
std::size_t Wholes(vtkUnstructuredGrid* ug, std::vector<vtkIdType>& whole) {
  schlierenvtk::IndexArrays arrays;
  arrays.density = ug->GetCellData()->GetArray("rho");
  const std::vector<char> use(std::size_t(ug->GetNumberOfCells()), 1);
  whole = schlierenvtk::SplitPolyhedra(ug, use, arrays);
  std::size_t own = 0;
  for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c)
    own += whole[std::size_t(c)] == c ? 1 : 0;
  return own;
}

} // namespace

// Six pyramids of one value around a point only they use are one cube;
// of six values, six cells; an apex another cell also uses, no polyhedron.
TEST(FilterCellShapes, PiecesOfOneValueAroundTheirOwnApexAreJoined) {
  std::vector<vtkIdType> whole;
  const auto pieces = Pyramids(true);
  EXPECT_EQ(Wholes(pieces, whole), std::size_t(kCells * kCells * kCells));
  EXPECT_EQ(whole[5], 0);
  EXPECT_EQ(whole[6], 6);
  EXPECT_EQ(Wholes(Pyramids(false), whole), std::size_t(6 * kCells * kCells * kCells));
  // The apex of cube 0's pyramids also a corner of a tetrahedron.
  vtkIdList* apexOf = pieces->GetCell(0)->GetPointIds();
  const vtkIdType tet[4] = {apexOf->GetId(4), apexOf->GetId(0), apexOf->GetId(1), apexOf->GetId(2)};
  pieces->InsertNextCell(VTK_TETRA, 4, tet);
  pieces->GetCellData()->GetArray("rho")->InsertNextTuple1(1.0);
  EXPECT_EQ(Wholes(pieces, whole), std::size_t(kCells * kCells * kCells) + 6);
}

// A mesh far from the origin (CFD meshes in millimetres often are): its
// cells' shapes to double precision, not rounded to float's 1e-3 there.
TEST(FilterCellShapes, ACellFarFromTheOriginKeepsItsShape) {
  vtkNew<vtkUnstructuredGrid> ug;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const double o = 1.0e5, h = 1.0 / 3.0;
  for (const auto& p :
       std::vector<std::array<double, 3>>{{0, 0, 0}, {h, 0, 0}, {0, h, 0}, {0, 0, h}})
    points->InsertNextPoint(o + p[0], o + p[1], o + p[2]);
  ug->SetPoints(points);
  const vtkIdType tet[4] = {0, 1, 2, 3};
  ug->InsertNextCell(VTK_TETRA, 4, tet);
  const schlierenvtk::CellShape s = Shape(ug, 0);
  EXPECT_NEAR(s.volume, h * h * h / 6, 1e-9 * h * h * h);
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(s.centroid[a], o + 0.25 * h, 1e-9) << "axis " << a;
}

namespace {

// An L of five cubes (three along x, two more along y) on layer 0, cut into
// pyramids on its outer faces around its corners' mean, which lies outside
// it (at 7/6, 7/6 cubes): the pyramids on the faces that look away from
// that point turn over. `drop`: leave that many pyramids out.
vtkSmartPointer<vtkUnstructuredGrid> LCutIntoPyramids(std::size_t drop = 0) {
  Mesh m;
  const auto faces = OuterFaces(m, {{{0, 0}}, {{1, 0}}, {{2, 0}}, {{0, 1}}, {{0, 2}}}, 0);
  std::vector<vtkIdType> corners;
  for (const auto& f : faces)
    corners.insert(corners.end(), f.begin(), f.end());
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
  double mean[3] = {0, 0, 0};
  for (vtkIdType id : corners) {
    double p[3];
    m.points->GetPoint(id, p);
    for (int a = 0; a < 3; ++a)
      mean[a] += p[a] / double(corners.size());
  }
  const vtkIdType apex = m.points->InsertNextPoint(mean);
  for (std::size_t f = drop; f < faces.size(); ++f)
    m.Add(VTK_PYRAMID, {faces[f][0], faces[f][1], faces[f][2], faces[f][3], apex}, mean);
  for (vtkIdType c = 0; c < m.grid->GetNumberOfCells(); ++c)
    m.rho->SetValue(c, 1.5); // one value: the polyhedron's
  return m.Done();
}

} // namespace

// The pieces' signed volumes add up to the L's (5 cubes; their absolute
// volumes to more), its centroid the cubes' mean, in any order to the bit.
TEST(FilterCellShapes, PiecesThatTurnOverSubtract) {
  const auto ug = LCutIntoPyramids();
  std::vector<schlierenvtk::CellShape> shapes;
  std::vector<std::array<double, 6>> bounds;
  double absolute = 0;
  for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c) {
    shapes.push_back(Shape(ug, c));
    absolute += shapes.back().volume;
    bounds.emplace_back();
    ug->GetCellBounds(c, bounds.back().data());
  }
  const double h = 1.0 / kCells;
  const schlierenvtk::CellShape joined = schlierenvtk::JoinShapes(shapes, bounds);
  ExpectShape(joined, 5 * h * h * h, {1.1 * h, 1.1 * h, 0.5 * h}, "L of 5 cubes, joined");
  EXPECT_GT(absolute, 5.2 * h * h * h) << "some pieces turn over";
  std::reverse(shapes.begin(), shapes.end());
  const schlierenvtk::CellShape reversed = schlierenvtk::JoinShapes(shapes, bounds);
  EXPECT_EQ(reversed.volume, joined.volume);
  for (int a = 0; a < 3; ++a)
    EXPECT_EQ(reversed.centroid[a], joined.centroid[a]) << "axis " << a;
}

// Pieces that do not close around their apex (one left out, as a rank
// holding part of a polyhedron would see it) stay apart; so do pieces whose
// arrays the index check will refuse (three components), read no further.
TEST(FilterCellShapes, OnlyPiecesClosedAroundTheirApexAreJoined) {
  std::vector<vtkIdType> whole;
  auto ug = LCutIntoPyramids();
  EXPECT_EQ(Wholes(ug, whole), 1u);
  ug = LCutIntoPyramids(1);
  EXPECT_EQ(Wholes(ug, whole), std::size_t(ug->GetNumberOfCells()));
  ug = LCutIntoPyramids();
  vtkNew<vtkDoubleArray> vector;
  vector->SetName("rho");
  vector->SetNumberOfComponents(3);
  vector->SetNumberOfTuples(ug->GetNumberOfCells());
  vector->Fill(1.0);
  ug->GetCellData()->RemoveArray("rho");
  ug->GetCellData()->AddArray(vector);
  EXPECT_EQ(Wholes(ug, whole), std::size_t(ug->GetNumberOfCells()));
}
