#include "SchlierenInputGrid.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkPoints.h"
#include "vtkRectilinearGrid.h"
#include "vtkStructuredGrid.h"

#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace schlierenvtk {

namespace {

using schlieren::InvalidInput;

// Relative deviation from even spacing accepted as uniform: far below what a
// spline of the data could resolve, far above the round-off of written
// coordinates.
constexpr double kUniformTolerance = 1e-6;

std::array<int, 3> SampleDims(const int pointDims[3], bool cellData) {
  std::array<int, 3> dims;
  for (int a = 0; a < 3; ++a) {
    dims[static_cast<std::size_t>(a)] = cellData ? std::max(pointDims[a] - 1, 1) : pointDims[a];
  }
  return dims;
}

void CheckDims(const std::array<int, 3>& dims, const std::string& kind, bool cellData) {
  static const char* const axis[] = {"i", "j", "k"};
  for (int a = 0; a < 3; ++a) {
    if (dims[static_cast<std::size_t>(a)] < 4) {
      std::ostringstream s;
      s << kind << " has " << dims[static_cast<std::size_t>(a)] << (cellData ? " cells" : " points")
        << " along " << axis[a] << "; the cubic spline needs at least 4 per axis (a 2D slice must "
        << "be extruded to a volume first)";
      throw InvalidInput(s.str());
    }
  }
}

// Evenly spaced coordinates, increasing or decreasing: their first value and
// step (negative when decreasing).
bool IsUniform(vtkDataArray* c, double& first, double& step) {
  const vtkIdType n = c->GetNumberOfTuples();
  first = c->GetTuple1(0);
  step = n > 1 ? (c->GetTuple1(n - 1) - first) / static_cast<double>(n - 1) : 0.0;
  if (!(step != 0) || !std::isfinite(step)) {
    return false;
  }
  for (vtkIdType i = 1; i < n; ++i) {
    if (std::fabs(c->GetTuple1(i) - (first + static_cast<double>(i) * step)) >
        kUniformTolerance * std::fabs(step)) {
      return false;
    }
  }
  return true;
}

// Median edge length along each logical axis, over a regular sub-lattice of
// at most about 100 points per axis; the smallest of the three. The median,
// not the minimum: a boundary-layer grid's wall cells would otherwise set the
// step everywhere, where the adaptive controller refines by itself where the
// field needs it.
// point(id, q): sample id's position (x, y, z) in q.
template <class Point> double TypicalCellSize(const std::array<int, 3>& dims, Point point) {
  const std::size_t n[3] = {static_cast<std::size_t>(dims[0]), static_cast<std::size_t>(dims[1]),
                            static_cast<std::size_t>(dims[2])};
  const std::size_t stride[3] = {1, n[0], n[0] * n[1]};
  std::size_t every[3];
  for (int a = 0; a < 3; ++a) {
    every[a] = std::max<std::size_t>(1, n[a] / 100);
  }
  double best = 0.0;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> lengths;
    for (std::size_t k = 0; k < n[2]; k += every[2]) {
      for (std::size_t j = 0; j < n[1]; j += every[1]) {
        for (std::size_t i = 0; i < n[0]; i += every[0]) {
          const std::size_t index[3] = {i, j, k};
          if (index[a] + 1 >= n[a]) {
            continue;
          }
          const std::size_t id = i + j * stride[1] + k * stride[2], next = id + stride[a];
          double p[3], q[3];
          point(id, p);
          point(next, q);
          const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
          lengths.push_back(std::sqrt(dx * dx + dy * dy + dz * dz));
        }
      }
    }
    if (lengths.empty()) {
      continue;
    }
    std::nth_element(lengths.begin(), lengths.begin() + static_cast<long>(lengths.size() / 2),
                     lengths.end());
    const double median = lengths[lengths.size() / 2];
    if (median > 0 && (best == 0 || median < best)) {
      best = median;
    }
  }
  return best;
}

// The signed volume of the cell at the grid's middle, from its three edges.
double MiddleOrientation(const std::array<int, 3>& dims, const std::vector<double>& p) {
  const std::size_t nx = static_cast<std::size_t>(dims[0]), ny = static_cast<std::size_t>(dims[1]);
  const std::size_t id =
      static_cast<std::size_t>(dims[0] / 2) +
      nx * (static_cast<std::size_t>(dims[1] / 2) + ny * static_cast<std::size_t>(dims[2] / 2));
  double e[3][3];
  const std::size_t stride[3] = {1, nx, nx * ny};
  for (int a = 0; a < 3; ++a) {
    for (int c = 0; c < 3; ++c) {
      e[a][c] = p[3 * (id + stride[a]) + static_cast<std::size_t>(c)] -
                p[3 * id + static_cast<std::size_t>(c)];
    }
  }
  return e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
         e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
         e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
}

void SetCentre(InputGrid& g) {
  for (int a = 0; a < 3; ++a) {
    g.centre[a] = 0.5 * (g.lo[a] + g.hi[a]);
  }
}

template <class Point> void FinishCellSize(InputGrid& g, Point point) {
  g.cellSize = TypicalCellSize(g.dims, point);
  if (!(g.cellSize > 0)) {
    throw InvalidInput(g.kind + ": all points coincide (the grid has no extent)");
  }
  for (int a = 0; a < 3; ++a) {
    g.layer[a] = (g.hi[a] - g.lo[a]) / std::max(1, g.dims[static_cast<std::size_t>(a)] - 1);
  }
}

void FinishCurvilinear(InputGrid& g, double ls) {
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    if (!std::isfinite(g.points[i])) {
      std::ostringstream s;
      s << g.kind << ": point " << i / 3 << " has a non-finite coordinate";
      throw InvalidInput(s.str());
    }
  }
  SetCentre(g);
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    g.points[i] = (g.points[i] - g.centre[i % 3]) * ls;
  }
  if (MiddleOrientation(g.dims, g.points) < 0) {
    ReverseAxis(g.dims, 0, 3, g.points);
    g.reversed[0] = !g.reversed[0];
  }
  const std::vector<double>& p = g.points;
  FinishCellSize(g,
                 [&p](std::size_t id, double q[3]) { std::copy(&p[3 * id], &p[3 * id + 3], q); });
}

InputGrid FromImage(vtkImageData* image, bool cellData, double ls) {
  if (vtkMatrix3x3* direction = image->GetDirectionMatrix()) {
    if (!direction->IsIdentity()) {
      throw InvalidInput("The input image has a non-identity direction matrix; only axis-aligned "
                         "images are supported.");
    }
  }
  InputGrid g;
  g.kind = "vtkImageData";
  int extent[6];
  double origin[3], spacing[3];
  image->GetExtent(extent);
  image->GetOrigin(origin);
  image->GetSpacing(spacing);
  int pointDims[3];
  for (int a = 0; a < 3; ++a) {
    // World position of index i is origin + i * spacing, also for extents
    // that do not start at 0.
    g.lo[a] = origin[a] + extent[2 * a] * spacing[a];
    g.hi[a] = origin[a] + extent[2 * a + 1] * spacing[a];
    g.layer[a] = spacing[a];
    pointDims[a] = extent[2 * a + 1] - extent[2 * a] + 1;
  }
  g.dims = SampleDims(pointDims, cellData);
  // Samples: grid points for point data; cell centres for cell data, with the
  // grid's origin at the first point and one sample per cell.
  g.grid.centering = cellData ? schlieren::Centering::Cell : schlieren::Centering::Point;
  SetCentre(g);
  g.grid.origin = {(g.lo[0] - g.centre[0]) * ls, (g.lo[1] - g.centre[1]) * ls,
                   (g.lo[2] - g.centre[2]) * ls};
  g.grid.spacing = {spacing[0] * ls, spacing[1] * ls, spacing[2] * ls};
  g.grid.dims = g.dims;
  g.grid.validate();
  g.cellSize = std::min({spacing[0], spacing[1], spacing[2]}) * ls;
  return g;
}

// An evenly spaced rectilinear grid as a uniform one.
void PlaceUniform(InputGrid& g, double first[3], double step[3], const int pointDims[3],
                  bool cellData, double ls) {
  // Decreasing axes are traced increasing, with the samples reversed.
  for (int a = 0; a < 3; ++a) {
    if (step[a] < 0) {
      first[a] += step[a] * (pointDims[a] - 1);
      step[a] = -step[a];
      g.reversed[static_cast<std::size_t>(a)] = true;
    }
  }
  g.grid.centering = cellData ? schlieren::Centering::Cell : schlieren::Centering::Point;
  SetCentre(g);
  g.grid.origin = {(first[0] - g.centre[0]) * ls, (first[1] - g.centre[1]) * ls,
                   (first[2] - g.centre[2]) * ls};
  g.grid.spacing = {step[0] * ls, step[1] * ls, step[2] * ls};
  g.grid.dims = g.dims;
  g.grid.validate();
  g.cellSize = std::min({step[0], step[1], step[2]}) * ls;
  for (int a = 0; a < 3; ++a) {
    g.layer[a] = step[a];
  }
}

// An unevenly spaced rectilinear grid's sample points, x fastest.
void RectilinearPoints(InputGrid& g, vtkDataArray* const coords[3], bool cellData) {
  std::vector<double> axis[3];
  for (int a = 0; a < 3; ++a) {
    for (int i = 0; i < g.dims[static_cast<std::size_t>(a)]; ++i) {
      axis[a].push_back(RectilinearSample(coords[a], i, cellData));
    }
  }
  g.points.reserve(3 * static_cast<std::size_t>(g.dims[0]) * static_cast<std::size_t>(g.dims[1]) *
                   static_cast<std::size_t>(g.dims[2]));
  for (double z : axis[2]) {
    for (double y : axis[1]) {
      for (double x : axis[0]) {
        g.points.insert(g.points.end(), {x, y, z});
      }
    }
  }
}

// withPoints false: an unevenly spaced grid is described without its points
// (DescribeStretched).
InputGrid FromRectilinear(vtkRectilinearGrid* rg, bool cellData, double ls,
                          bool withPoints = true) {
  InputGrid g;
  g.kind = "vtkRectilinearGrid";
  int pointDims[3];
  rg->GetDimensions(pointDims);
  g.dims = SampleDims(pointDims, cellData);
  CheckDims(g.dims, g.kind, cellData);
  vtkDataArray* coords[3] = {rg->GetXCoordinates(), rg->GetYCoordinates(), rg->GetZCoordinates()};
  double first[3], step[3];
  bool uniform = true;
  for (int a = 0; a < 3; ++a) {
    if (!coords[a] || coords[a]->GetNumberOfTuples() != pointDims[a]) {
      throw InvalidInput(g.kind + ": coordinate arrays do not match its dimensions");
    }
    for (vtkIdType i = 0; i < pointDims[a]; ++i) {
      if (!std::isfinite(coords[a]->GetTuple1(i))) {
        throw InvalidInput(g.kind + ": a coordinate is not finite");
      }
    }
    uniform = IsUniform(coords[a], first[a], step[a]) && uniform;
    g.lo[a] = std::min(coords[a]->GetTuple1(0), coords[a]->GetTuple1(pointDims[a] - 1));
    g.hi[a] = std::max(coords[a]->GetTuple1(0), coords[a]->GetTuple1(pointDims[a] - 1));
  }
  if (uniform) {
    PlaceUniform(g, first, step, pointDims, cellData, ls);
    return g;
  }
  g.uniform = false;
  if (!withPoints) {
    // The samples' positions as FinishCurvilinear places them (i reversed
    // where the middle cell is left-handed), straight from the coordinates.
    SetCentre(g);
    const auto at = [&](int a, int i) {
      return (RectilinearSample(coords[a], i, cellData) - g.centre[a]) * ls;
    };
    // A rectilinear middle cell's signed volume is the product of its edges.
    double volume = 1;
    for (int a = 0; a < 3; ++a) {
      const int mid = g.dims[static_cast<std::size_t>(a)] / 2;
      volume *= at(a, mid + 1) - at(a, mid);
    }
    g.reversed[0] = volume < 0;
    const std::size_t nx = std::size_t(g.dims[0]), ny = std::size_t(g.dims[1]);
    FinishCellSize(g, [&](std::size_t id, double q[3]) {
      int ijk[3] = {int(id % nx), int(id / nx % ny), int(id / (nx * ny))};
      if (g.reversed[0]) {
        ijk[0] = g.dims[0] - 1 - ijk[0];
      }
      for (int a = 0; a < 3; ++a) {
        q[a] = at(a, ijk[a]);
      }
    });
    return g;
  }
  RectilinearPoints(g, coords, cellData);
  FinishCurvilinear(g, ls);
  return g;
}

InputGrid FromStructured(vtkStructuredGrid* sg, bool cellData, double ls) {
  InputGrid g;
  g.kind = "vtkStructuredGrid";
  g.uniform = false;
  int pointDims[3];
  sg->GetDimensions(pointDims);
  g.dims = SampleDims(pointDims, cellData);
  CheckDims(g.dims, g.kind, cellData);
  vtkPoints* points = sg->GetPoints();
  const std::size_t pointCount = static_cast<std::size_t>(pointDims[0]) *
                                 static_cast<std::size_t>(pointDims[1]) *
                                 static_cast<std::size_t>(pointDims[2]);
  if (!points || static_cast<std::size_t>(points->GetNumberOfPoints()) != pointCount) {
    throw InvalidInput(g.kind + ": the number of points does not match its dimensions");
  }
  double bounds[6];
  sg->GetBounds(bounds);
  for (int a = 0; a < 3; ++a) {
    g.lo[a] = bounds[2 * a];
    g.hi[a] = bounds[2 * a + 1];
  }
  const std::size_t count = static_cast<std::size_t>(g.dims[0]) *
                            static_cast<std::size_t>(g.dims[1]) *
                            static_cast<std::size_t>(g.dims[2]);
  g.points.resize(3 * count);
  if (!cellData) {
    for (std::size_t id = 0; id < count; ++id) {
      points->GetPoint(static_cast<vtkIdType>(id), &g.points[3 * id]);
    }
  } else {
    // Cell centres: the mean of each hexahedron's eight corners.
    const std::size_t px = static_cast<std::size_t>(pointDims[0]),
                      py = static_cast<std::size_t>(pointDims[1]);
    std::size_t id = 0;
    for (int k = 0; k < g.dims[2]; ++k) {
      for (int j = 0; j < g.dims[1]; ++j) {
        for (int i = 0; i < g.dims[0]; ++i, ++id) {
          double c[3] = {0, 0, 0}, q[3];
          for (int corner = 0; corner < 8; ++corner) {
            const std::size_t pid = static_cast<std::size_t>(i + (corner & 1)) +
                                    px * (static_cast<std::size_t>(j + ((corner >> 1) & 1)) +
                                          py * static_cast<std::size_t>(k + (corner >> 2)));
            points->GetPoint(static_cast<vtkIdType>(pid), q);
            for (int a = 0; a < 3; ++a) {
              c[a] += 0.125 * q[a];
            }
          }
          std::copy(c, c + 3, &g.points[3 * id]);
        }
      }
    }
  }
  FinishCurvilinear(g, ls);
  return g;
}

} // namespace

InputGrid DescribeStretched(vtkRectilinearGrid* grid, bool cellData, double lengthScale) {
  return FromRectilinear(grid, cellData, lengthScale, false);
}

double RectilinearSample(vtkDataArray* axis, int i, bool cellData) {
  return cellData ? 0.5 * (axis->GetTuple1(i) + axis->GetTuple1(i + 1)) : axis->GetTuple1(i);
}

bool EvenlySpaced(vtkRectilinearGrid* grid) {
  vtkDataArray* coords[3] = {grid->GetXCoordinates(), grid->GetYCoordinates(),
                             grid->GetZCoordinates()};
  for (vtkDataArray* c : coords) {
    double first = 0, step = 0;
    if (!c || c->GetNumberOfTuples() < 1 || !IsUniform(c, first, step)) {
      return false;
    }
  }
  return true;
}

void CheckGridType(vtkDataSet* input) {
  if (!vtkImageData::SafeDownCast(input) && !vtkRectilinearGrid::SafeDownCast(input) &&
      !vtkStructuredGrid::SafeDownCast(input)) {
    throw InvalidInput(std::string("input of type ") + (input ? input->GetClassName() : "(none)") +
                       " is not supported: give a vtkImageData, vtkRectilinearGrid or "
                       "vtkStructuredGrid; unstructured data goes through Resample To Image "
                       "(vtkResampleToImage) first");
  }
}

std::string UnsupportedInput(vtkDataObject* input) {
  const std::string type = input ? input->GetClassName() : "(none)";
  std::string remedy = "give a dataset (image, rectilinear, structured or unstructured grid) or a "
                       "composite of them";
  if (input && input->IsA("vtkHyperTreeGrid")) {
    remedy += ": Hyper Tree Grid To Dual Grid (vtkHyperTreeGridToDualGrid) makes one";
  } else if (input && input->IsA("vtkTable")) {
    remedy += ": Table To Structured Grid (vtkTableToStructuredGrid) makes one of its columns";
  }
  return "input of type " + type + " is not supported: " + remedy;
}

InputGrid DescribeGrid(vtkDataSet* input, bool cellData, double lengthScale) {
  CheckGridType(input);
  if (auto* image = vtkImageData::SafeDownCast(input)) {
    return FromImage(image, cellData, lengthScale);
  }
  if (auto* rg = vtkRectilinearGrid::SafeDownCast(input)) {
    return FromRectilinear(rg, cellData, lengthScale);
  }
  return FromStructured(vtkStructuredGrid::SafeDownCast(input), cellData, lengthScale);
}

void ReverseAxis(const std::array<int, 3>& dims, int axis, int components,
                 std::vector<double>& values) {
  const std::size_t n[3] = {static_cast<std::size_t>(dims[0]), static_cast<std::size_t>(dims[1]),
                            static_cast<std::size_t>(dims[2])};
  const std::size_t c = static_cast<std::size_t>(components);
  const std::size_t stride[3] = {c, c * n[0], c * n[0] * n[1]};
  const int b = (axis + 1) % 3, d = (axis + 2) % 3;
  for (std::size_t v = 0; v < n[d]; ++v) {
    for (std::size_t u = 0; u < n[b]; ++u) {
      double* line = values.data() + u * stride[b] + v * stride[d];
      for (std::size_t i = 0; i < n[axis] / 2; ++i) {
        std::swap_ranges(line + i * stride[axis], line + i * stride[axis] + c,
                         line + (n[axis] - 1 - i) * stride[axis]);
      }
    }
  }
}

schlieren::Box BoxFromCentre(const double lo[3], const double hi[3], const double centre[3],
                             double ls) {
  return {{(lo[0] - centre[0]) * ls, (lo[1] - centre[1]) * ls, (lo[2] - centre[2]) * ls},
          {(hi[0] - centre[0]) * ls, (hi[1] - centre[1]) * ls, (hi[2] - centre[2]) * ls}};
}

} // namespace schlierenvtk
