#include "SchlierenSceneInput.h"

#include <utility>

namespace schlierenvtk {

ArrayInput::ArrayInput(vtkDataSet* input, const IndexArrays& arrays, bool cells,
                       const IndexSettings& settings)
    : Input(input), Arrays(arrays), Cells(cells), Settings(settings) {}

schlieren::SampleGrid ArrayInput::describe(double lengthScale) {
  this->Grid = DescribeGrid(this->Input, this->Cells, lengthScale);
  return ToSampleGrid(this->Grid, lengthScale);
}

bool ArrayInput::bySlabs() const {
  return IndexBySlabs(this->Arrays);
}

void ArrayInput::slab(int k, double* out, bool rim) {
  if (!this->Slabs) {
    this->Slabs.emplace(this->Arrays, this->Settings, this->Grid.dims, this->Grid.reversed);
  }
  (*this->Slabs)(k, out, rim);
}

std::vector<double> ArrayInput::all(std::string& warning) {
  IndexField field = ComputeRefractiveIndex(this->Arrays, this->Settings, this->Grid.dims);
  warning = field.warning;
  for (int a = 0; a < 3; ++a) {
    if (this->Grid.reversed[static_cast<std::size_t>(a)]) {
      ReverseAxis(this->Grid.dims, a, 1, field.n);
    }
  }
  return std::move(field.n);
}

double ArrayInput::valuesPerSample() const {
  const IndexArrays& a = this->Arrays;
  // The arrays read as doubles, and n.
  return double(a.fractions.size()) + (a.density ? 1.0 : 2.0) + (a.validMask ? 1.0 : 0.0) + 1.0;
}

schlieren::SampleGrid ToSampleGrid(InputGrid& grid, double lengthScale) {
  schlieren::SampleGrid s;
  s.uniform = grid.uniform;
  s.grid = grid.grid;
  s.dims = grid.dims;
  s.points = std::move(grid.points);
  grid.points = {};
  // The filter has already put a curvilinear grid's middle cell right-handed.
  s.reversedI = !grid.uniform && grid.reversed[0];
  s.bounds = BoxFromCentre(grid.lo, grid.hi, grid.centre, lengthScale);
  s.centre = {grid.centre[0], grid.centre[1], grid.centre[2]};
  s.cellSize = grid.cellSize;
  s.kind = grid.kind;
  return s;
}

} // namespace schlierenvtk
