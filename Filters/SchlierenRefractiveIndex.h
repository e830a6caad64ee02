#pragma once
// The refractive-index samples vtkSchlierenImageFilter traces through, from
// the arrays a solver writes: density, or pressure and temperature (ideal
// gas), with optional species mass fractions, and ParaView's valid-point mask.
// The physics and every check are the core's (schlieren/RefractiveIndex.h);
// this only reads the VTK arrays. Internal to the filter.
#include "schlieren/medium/RefractiveIndex.h"

#include <array>
#include <string>
#include <vector>

class vtkDataArray;

namespace schlierenvtk {

struct IndexArrays {
  // Either density, or pressure and temperature (then density = p / (R T)).
  vtkDataArray* density = nullptr;
  vtkDataArray* pressure = nullptr;
  vtkDataArray* temperature = nullptr;
  std::string densityName, pressureName, temperatureName;
  std::vector<vtkDataArray*> fractions; // species by array name
  vtkDataArray* validMask = nullptr;    // non-zero where the sample holds data
};

using IndexSettings = schlieren::IndexSettings; // wavelength, coefficients, gas constant, ...
using IndexField = schlieren::IndexField;       // n per sample, masked count, warning

// Throws schlieren::InvalidInput naming the array, index and value for bad
// data, the setting for a bad setting, and the entry for a bad species table.
// The arrays are only read.
// Throws InvalidInput unless `array` has one component and `count` values.
void CheckIndexArray(vtkDataArray* array, const std::string& name, const char* role,
                     std::size_t count);

// unfilled given: masked samples are left unfilled (GasSamples::fillMasked)
// and it receives the samples' valid marks (1 everywhere without a mask).
IndexField ComputeRefractiveIndex(const IndexArrays& arrays, const IndexSettings& settings,
                                  const std::array<int, 3>& dims,
                                  std::vector<unsigned char>* unfilled = nullptr);

using SpeciesCoefficients = schlieren::SpeciesCoefficients;
inline SpeciesCoefficients ParseSpeciesCoefficients(const std::string& text) {
  return schlieren::parseSpeciesCoefficients(text);
}

} // namespace schlierenvtk
