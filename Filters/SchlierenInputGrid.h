#pragma once
// How vtkSchlierenImageFilter sees its input's geometry: a uniform grid
// (vtkImageData, or a vtkRectilinearGrid with evenly spaced coordinates) or a
// curvilinear one (vtkStructuredGrid, unevenly spaced vtkRectilinearGrid),
// with the samples' positions in metres. Internal to the filter.
#include "schlieren/medium/Grid.h"

#include <array>
#include <string>
#include <vector>

class vtkDataArray;
class vtkDataObject;
class vtkDataSet;
class vtkRectilinearGrid;

namespace schlierenvtk {

struct InputGrid {
  bool uniform = true;
  schlieren::UniformGrid grid;      // uniform: the samples' placement, metres from centre
  std::array<int, 3> dims{0, 0, 0}; // samples per logical axis
  std::vector<double> points;       // curvilinear: (x, y, z) per sample, metres from centre
  // Axes along which the samples' order was reversed (decreasing rectilinear
  // coordinates, or a left-handed curvilinear grid's i); the field's samples
  // must be reversed the same way before they meet the points or the grid.
  std::array<bool, 3> reversed{false, false, false};
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}; // the dataset's bounds, dataset units
  // The bounds' centre, dataset units. Positions in metres (grid, points) are
  // taken relative to it, so that a volume far from the origin keeps the
  // precision of one near it.
  double centre[3] = {0, 0, 0};
  double layer[3] = {1, 1, 1}; // dataset units: the one-layer outputs' spacing (mean)
  double cellSize = 0;         // metres: what step sizes in cells refer to
  std::string kind;            // for messages
};

// Throws schlieren::InvalidInput, naming what to do, for a dataset type the
// filter cannot trace through.
void CheckGridType(vtkDataSet* input);

// Why an input that is neither a dataset nor a composite of them cannot be
// traced, and which filter makes one of it.
std::string UnsupportedInput(vtkDataObject* input);

// Throws schlieren::InvalidInput for unsupported types, a rotated image
// (direction matrix), non-finite or too few points, or degenerate axes.
InputGrid DescribeGrid(vtkDataSet* input, bool cellData, double lengthScale);

// An unevenly spaced rectilinear grid as DescribeGrid describes it (its i
// reversed where its middle cell is left-handed), without building its
// points (a distributed render's whole grid: each rank builds only its
// piece's).
InputGrid DescribeStretched(vtkRectilinearGrid* grid, bool cellData, double lengthScale);

// A rectilinear grid's sample i along one axis, dataset units: its point i,
// or the midpoint of its cell i for cell data.
double RectilinearSample(vtkDataArray* axis, int i, bool cellData);

// Whether a rectilinear grid's coordinates are evenly spaced along every
// axis (increasing or decreasing), as DescribeGrid tells it: it then takes
// the uniform route.
bool EvenlySpaced(vtkRectilinearGrid* grid);

// The medium's box in metres from its centre, from bounds in dataset units.
schlieren::Box BoxFromCentre(const double lo[3], const double hi[3], const double centre[3],
                             double ls);

// Reverses the samples' order along logical axis `axis`, in place.
void ReverseAxis(const std::array<int, 3>& dims, int axis, int components,
                 std::vector<double>& values);

} // namespace schlierenvtk
