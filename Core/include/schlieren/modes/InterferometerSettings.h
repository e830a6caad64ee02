#pragma once
// The interferometer's reference wave (Interferometer.h renders the fringes).
#include "schlieren/medium/IndexSettings.h"

#include <array>

namespace schlieren {

struct InterferometerSetup {
  double wavelength = kDefaultWavelength; // vacuum, m (the scene's Wavelength)
  std::array<double, 2> tilt{0, 0}; // the reference wave's, rad (ReferenceTilt; signs: imageAxes)
  // Throws InvalidInput naming Wavelength or ReferenceTilt.
  void validate() const;
};

// Largest |ReferenceTilt| component accepted, rad: beyond it the paraxial
// phase t . x no longer describes a tilted plane wave.
inline constexpr double kMaxReferenceTilt = 0.1;

} // namespace schlieren
