#include "SchlierenIndexSlabs.h"

#include "vtkArrayDispatch.h"
#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"

#include <algorithm>

namespace schlierenvtk {

namespace {

struct CopyRange {
  template <class ArrayT>
  void operator()(ArrayT* array, vtkIdType first, vtkIdType end, double* out) const {
    const auto values = vtk::DataArrayValueRange<1>(array, first, end);
    std::copy(values.cbegin(), values.cend(), out);
  }
};

} // namespace

bool IndexBySlabs(const IndexArrays& arrays) {
  return arrays.fractions.empty() && !arrays.validMask;
}

IndexSlabs::IndexSlabs(const IndexArrays& arrays, const IndexSettings& settings,
                       const std::array<int, 3>& dims, const std::array<bool, 3>& reversed)
    : Arrays(arrays), Settings(settings), Dims(dims), Reversed(reversed) {
  settings.validate();
  const std::size_t count = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
  if (arrays.density) {
    CheckIndexArray(arrays.density, arrays.densityName, "Density", count);
  } else {
    CheckIndexArray(arrays.pressure, arrays.pressureName, "Pressure", count);
    CheckIndexArray(arrays.temperature, arrays.temperatureName, "Temperature", count);
  }
}

void IndexSlabs::Read(vtkDataArray* array, std::size_t first, std::vector<double>& out) const {
  const vtkIdType begin = static_cast<vtkIdType>(first);
  const vtkIdType end = begin + static_cast<vtkIdType>(out.size());
  if (!vtkArrayDispatch::Dispatch::Execute(array, CopyRange{}, begin, end, out.data())) {
    CopyRange{}(array, begin, end, out.data());
  }
}

void IndexSlabs::operator()(int k, double* out) {
  const std::size_t nx = std::size_t(this->Dims[0]), ny = std::size_t(this->Dims[1]);
  const std::size_t slab = nx * ny;
  const int source = this->Reversed[2] ? this->Dims[2] - 1 - k : k;
  schlieren::GasSamples samples;
  samples.dims = {this->Dims[0], this->Dims[1], 1};
  samples.wholeDims = this->Dims;
  samples.firstIndex = std::size_t(source) * slab;
  this->A.resize(slab);
  if (this->Arrays.density) {
    this->Read(this->Arrays.density, samples.firstIndex, this->A);
    samples.density = {this->Arrays.densityName, this->A.data()};
  } else {
    this->B.resize(slab);
    this->Read(this->Arrays.pressure, samples.firstIndex, this->A);
    this->Read(this->Arrays.temperature, samples.firstIndex, this->B);
    samples.pressure = {this->Arrays.pressureName, this->A.data()};
    samples.temperature = {this->Arrays.temperatureName, this->B.data()};
  }
  const std::vector<double> n = schlieren::refractiveIndexField(samples, this->Settings).n;
  for (std::size_t j = 0; j < ny; ++j) {
    const std::size_t sj = this->Reversed[1] ? ny - 1 - j : j;
    for (std::size_t i = 0; i < nx; ++i) {
      out[j * nx + i] = n[sj * nx + (this->Reversed[0] ? nx - 1 - i : i)];
    }
  }
}

} // namespace schlierenvtk
