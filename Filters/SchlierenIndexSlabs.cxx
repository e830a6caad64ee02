#include "SchlierenIndexSlabs.h"

#include "vtkArrayDispatch.h"
#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"

#include "schlieren/support/Error.h"

#include <algorithm>
#include <cmath>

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

std::vector<double> IndexSlabs::Index(schlieren::GasSamples& samples, std::size_t first) {
  samples.wholeDims = this->Dims;
  samples.firstIndex = first;
  if (this->Arrays.density) {
    samples.density = {this->Arrays.densityName, this->A.data()};
  } else {
    samples.pressure = {this->Arrays.pressureName, this->A.data()};
    samples.temperature = {this->Arrays.temperatureName, this->B.data()};
  }
  return schlieren::refractiveIndexField(samples, this->Settings).n;
}

void IndexSlabs::Rim(int source, double* out) {
  const vtkIdType nx = this->Dims[0], ny = this->Dims[1];
  this->RimIds.clear();
  for (vtkIdType j = 0; j < ny; ++j) {
    for (vtkIdType i = 0; i < nx; i += (j == 0 || j == ny - 1 || i == nx - 1) ? 1 : nx - 1) {
      this->RimIds.push_back(j * nx + i);
    }
  }
  const vtkIdType first = vtkIdType(source) * nx * ny;
  const std::size_t m = this->RimIds.size();
  this->A.resize(m);
  this->B.resize(m);
  vtkDataArray* a = this->Arrays.density ? this->Arrays.density : this->Arrays.pressure;
  for (std::size_t q = 0; q < m; ++q) {
    this->A[q] = a->GetComponent(first + this->RimIds[q], 0);
    if (!this->Arrays.density) {
      this->B[q] = this->Arrays.temperature->GetComponent(first + this->RimIds[q], 0);
    }
  }
  schlieren::GasSamples samples;
  samples.dims = {int(m), 1, 1};
  std::vector<double> n;
  try {
    n = this->Index(samples, 0);
  } catch (const schlieren::InvalidInput&) {
    n.assign(m, std::nan("")); // the full slab names the sample
  }
  // The rim is its own mirror image: reversed axes map it onto itself.
  for (std::size_t q = 0; q < m; ++q) {
    const vtkIdType i = this->RimIds[q] % nx, j = this->RimIds[q] / nx;
    const vtkIdType ti = this->Reversed[0] ? nx - 1 - i : i;
    const vtkIdType tj = this->Reversed[1] ? ny - 1 - j : j;
    out[tj * nx + ti] = n[q];
  }
}

void IndexSlabs::operator()(int k, double* out, bool rim) {
  const std::size_t nx = std::size_t(this->Dims[0]), ny = std::size_t(this->Dims[1]);
  const std::size_t slab = nx * ny;
  const int source = this->Reversed[2] ? this->Dims[2] - 1 - k : k;
  if (rim && k > 0 && k < this->Dims[2] - 1) {
    this->Rim(source, out);
    return;
  }
  this->A.resize(slab);
  this->B.resize(slab);
  const std::size_t first = std::size_t(source) * slab;
  this->Read(this->Arrays.density ? this->Arrays.density : this->Arrays.pressure, first, this->A);
  if (!this->Arrays.density) {
    this->Read(this->Arrays.temperature, first, this->B);
  }
  schlieren::GasSamples samples;
  samples.dims = {this->Dims[0], this->Dims[1], 1};
  std::vector<double> n;
  try {
    n = this->Index(samples, first);
  } catch (const schlieren::InvalidInput&) {
    if (!rim) {
      throw;
    }
    n.assign(slab, std::nan(""));
  }
  for (std::size_t j = 0; j < ny; ++j) {
    const std::size_t sj = this->Reversed[1] ? ny - 1 - j : j;
    for (std::size_t i = 0; i < nx; ++i) {
      out[j * nx + i] = n[sj * nx + (this->Reversed[0] ? nx - 1 - i : i)];
    }
  }
}

} // namespace schlierenvtk
