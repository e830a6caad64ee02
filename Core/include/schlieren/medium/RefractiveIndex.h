#pragma once
// The refractive-index samples a render traces through, from the arrays a
// solver writes: density, or pressure and temperature (ideal gas), with
// optional species mass fractions and a mask of samples outside the data.
// Every sample is held to what a gas or liquid can be (the bounds in
// GladstoneDale.h and IdealGas.h), so that a solver's fill value is named in
// an error rather than traced.
#include "schlieren/medium/IndexSettings.h"

#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace schlieren {

// One array of samples as its owner holds it.
struct NamedSamples {
  std::string name;               // the array's name, for messages
  const double* values = nullptr; // one per sample, x fastest; only read
};

struct GasSamples {
  std::array<int, 3> dims{0, 0, 0};        // samples per axis, >= 1 (messages give i, j, k)
  NamedSamples density;                    // kg/m^3; when its values are null, the ideal gas:
  NamedSamples pressure;                   // Pa, plus IndexSettings::backgroundPressure
  NamedSamples temperature;                // K
  std::vector<NamedSamples> massFractions; // species by array name (see canonicalSpeciesName)
  // 0 where a sample lies outside the data (ParaView's vtkValidPointMask): its
  // values are neither read nor checked, and it takes a smooth continuation of
  // the valid field (ValidMask.h). Null: every sample is valid.
  const unsigned char* valid = nullptr;
  // false: masked samples are left as computed (anything, NaN included), for a
  // lattice in pieces whose masked samples are filled over the whole of it
  // (fillMaskedNodes).
  bool fillMasked = true;
  // Messages count these samples as part of a larger lattice of wholeDims
  // (unset: dims) that they enter at index firstIndex: a slab of a volume.
  std::size_t firstIndex = 0;
  std::array<int, 3> wholeDims{0, 0, 0};
};

struct IndexField {
  std::vector<double> n;  // one per sample, the arrays' order
  std::size_t masked = 0; // samples outside the data, given the continuation
  std::string warning;    // something the user should know; empty if none
};

// n = 1 + rho sum_k Y_k K_k (or 1 + K rho without species), rho from the
// density or from p / (R T). Throws InvalidInput naming the array, the sample
// (index and i, j, k), the value and the likely cause for data that no gas or
// liquid has (NaN, Inf, a negative density, a fill value, a mass fraction
// outside [0, 1]); the setting for bad settings; both arrays for one species
// given twice; the entry for a bad species table.
IndexField refractiveIndexField(const GasSamples& samples, const IndexSettings& settings);

struct SpeciesCoefficients {
  std::map<std::string, double> gladstoneDale; // m^3/kg
  std::map<std::string, double> molarMass;     // kg/mol
};

// "AsH3 2.9e-4 77.95e-3; GaMe3 3.9e-4 114.8e-3": per species (';' or newline
// between entries) its name, Gladstone-Dale coefficient in m^3/kg and
// optionally its molar mass in kg/mol (needed for the ideal-gas route when the
// built-in table lacks the species). A coefficient of "-" keeps the table's.
SpeciesCoefficients parseSpeciesCoefficients(const std::string& text);

} // namespace schlieren
