#pragma once
// The density bump of the filter's tests and benchmarks, in SI units:
// rho = rho0 + D exp(-|r - c|^2 / (2 s^2)), 1.2 + 2 kg/m^3 with s = 5 mm
// unless a test says otherwise.
#include "schlieren/medium/AnalyticMedia.h"

namespace schlierentest {

struct Bump {
  double Rho0 = 1.2;            // kg/m^3
  double D = 2.0;               // kg/m^3
  double S = 5e-3;              // m
  double Centre[3] = {0, 0, 0}; // m
  // rho - rho0 at the squared distance r2 (m^2) from the centre.
  double Excess(double r2) const { return this->D * schlieren::gaussianProfile(r2, this->S); }
  double At(const double p[3]) const {
    double r2 = 0;
    for (int a = 0; a < 3; ++a) {
      r2 += (p[a] - this->Centre[a]) * (p[a] - this->Centre[a]);
    }
    return this->Excess(r2);
  }
};

} // namespace schlierentest
