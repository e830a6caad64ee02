#include "SchlierenRefractiveIndex.h"

#include "vtkArrayDispatch.h"
#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"
#include "vtkDoubleArray.h"

#include "schlieren/support/Error.h"

#include <algorithm>
#include <sstream>

namespace schlierenvtk {

namespace {

using schlieren::InvalidInput;

struct CopyToDouble {
  template <class ArrayT> void operator()(ArrayT* array, double* out) const {
    const auto values = vtk::DataArrayValueRange<1>(array);
    std::copy(values.cbegin(), values.cend(), out);
  }
};

std::string NameOf(vtkDataArray* array) {
  return array->GetName() ? array->GetName() : "";
}

// VTK arrays as the core's spans of doubles: a double array's own memory, a
// converted copy of any other type (kept here for as long as the spans live).
class ArrayReader {
public:
  explicit ArrayReader(std::size_t count) : Count(count) {}

  schlieren::NamedSamples Read(vtkDataArray* array, const std::string& name, const char* role) {
    CheckIndexArray(array, name, role, this->Count);
    schlieren::NamedSamples out;
    out.name = name;
    if (auto* d = vtkDoubleArray::SafeDownCast(array)) {
      out.values = d->GetPointer(0);
      return out;
    }
    this->Copies.push_back(this->Copy(array));
    out.values = this->Copies.back().data();
    return out;
  }

  // 1 where the sample holds data: 0 or 1 on points, a share on cells
  // (after Point Data to Cell Data), valid from one half.
  std::vector<unsigned char> ReadMask(vtkDataArray* mask) {
    if (!mask) {
      return {};
    }
    CheckIndexArray(mask, NameOf(mask), "Valid-point mask", this->Count);
    const std::vector<double> m = this->Copy(mask);
    std::vector<unsigned char> valid(this->Count);
    std::transform(m.begin(), m.end(), valid.begin(), [](double v) { return v >= 0.5; });
    return valid;
  }

private:
  std::vector<double> Copy(vtkDataArray* array) const {
    std::vector<double> out(this->Count);
    if (!vtkArrayDispatch::Dispatch::Execute(array, CopyToDouble{}, out.data())) {
      CopyToDouble{}(array, out.data());
    }
    return out;
  }

  std::size_t Count;
  std::vector<std::vector<double>> Copies; // moving a vector keeps its data in place
};

} // namespace

void CheckIndexArray(vtkDataArray* array, const std::string& name, const char* role,
                     std::size_t count) {
  if (array->GetNumberOfComponents() != 1) {
    std::ostringstream s;
    s << role << " array '" << name << "' has " << array->GetNumberOfComponents()
      << " components; expected 1";
    throw InvalidInput(s.str());
  }
  if (static_cast<std::size_t>(array->GetNumberOfTuples()) != count) {
    std::ostringstream s;
    s << role << " array '" << name << "' has " << array->GetNumberOfTuples()
      << " values; the grid has " << count;
    throw InvalidInput(s.str());
  }
}

IndexField ComputeRefractiveIndex(const IndexArrays& arrays, const IndexSettings& settings,
                                  const std::array<int, 3>& dims,
                                  std::vector<unsigned char>* unfilled) {
  ArrayReader reader(static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]) *
                     static_cast<std::size_t>(dims[2]));
  schlieren::GasSamples samples;
  samples.dims = dims;
  if (arrays.density) {
    samples.density = reader.Read(arrays.density, arrays.densityName, "Density");
  } else {
    samples.pressure = reader.Read(arrays.pressure, arrays.pressureName, "Pressure");
    samples.temperature = reader.Read(arrays.temperature, arrays.temperatureName, "Temperature");
  }
  for (vtkDataArray* y : arrays.fractions) {
    samples.massFractions.push_back(reader.Read(y, NameOf(y), "Mass fraction"));
  }
  std::vector<unsigned char> valid = reader.ReadMask(arrays.validMask);
  samples.valid = valid.empty() ? nullptr : valid.data();
  samples.fillMasked = !unfilled;
  IndexField field = schlieren::refractiveIndexField(samples, settings);
  if (unfilled) {
    valid.resize(field.n.size(), 1);
    *unfilled = std::move(valid);
  }
  return field;
}

} // namespace schlierenvtk
