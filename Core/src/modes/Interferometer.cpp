#include "schlieren/modes/Interferometer.h"
#include "support/Describe.h"

#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/support/Error.h"

#include <cmath>
#include <sstream>

namespace schlieren {

void InterferometerSetup::validate() const {
  if (!(wavelength >= kGladstoneDaleMinWavelength && wavelength <= kGladstoneDaleMaxWavelength)) {
    std::ostringstream s;
    s << "Wavelength must be in " << kGladstoneDaleMinWavelength << " .. "
      << kGladstoneDaleMaxWavelength << " m, got " << detail::formatValue(wavelength);
    throw InvalidInput(s.str());
  }
  for (double t : tilt)
    if (!(std::fabs(t) <= kMaxReferenceTilt)) {
      std::ostringstream s;
      s << "ReferenceTilt must be two angles in -" << kMaxReferenceTilt << " .. "
        << kMaxReferenceTilt << " rad, got " << detail::formatValue(tilt[0]) << " "
        << detail::formatValue(tilt[1]);
      throw InvalidInput(s.str());
    }
}

} // namespace schlieren
