#pragma once
// Density from what many solvers write instead: pressure and temperature, by
// the ideal-gas law rho = p W / (R T), with the mixture's molar mass W from its
// mass fractions (1/W = sum_k Y_k / W_k) or a given specific gas constant.
#include "schlieren/Constants.h"

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace schlieren {

// rhoOut[j] = p[j] / (R_specific T[j]). With species (names resolved as in
// GladstoneDale.h) R_specific = R / W(Y) per point; without them,
// specificGasConstant (J/(kg K), e.g. 287.05 for air) is used. Throws
// InvalidInput naming the array, index and value for non-finite or
// non-positive pressure or temperature, a non-finite mass fraction, a mixture
// whose sum_k Y_k / W_k is not positive, or a missing gas constant.
// molarMasses (kg/mol, by species name) replace the table's or supply species
// it lacks (see speciesMolarMass). pressureOffset (Pa) is added to every
// pressure first, for solvers that write gauge or offset pressure.
void idealGasDensity(const double* pressure, const double* temperature, std::size_t count,
                     const std::vector<std::string>& species,
                     const std::vector<const double*>& massFractions, double specificGasConstant,
                     double* rhoOut, const std::map<std::string, double>& molarMasses = {},
                     double pressureOffset = 0.0);

} // namespace schlieren
