#pragma once
// How densities become refractive indices, as a user sets it
// (RefractiveIndex.h computes the field).
#include <string>

namespace schlieren {

// Wavelength's default, vacuum, m (a frequency-doubled Nd:YAG laser's green).
inline constexpr double kDefaultWavelength = 532e-9;

// The settings, under the names of the filter's properties.
struct IndexSettings {
  double wavelength = kDefaultWavelength; // Wavelength: vacuum, m, 0.2e-6 .. 2e-6
  double gladstoneDaleCoefficient = 0.0; // GladstoneDaleCoefficient: m^3/kg without species; 0: air
  double gasConstant = 287.05;           // GasConstant: J/(kg K), ideal gas without species
  double backgroundPressure = 0.0;       // BackgroundPressure: Pa added to the pressure
  std::string speciesCoefficients;       // SpeciesCoefficients: see parseSpeciesCoefficients
  // Throws InvalidInput naming the property, its range and the value.
  void validate() const;
};

} // namespace schlieren
