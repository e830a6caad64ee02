#include "schlieren/medium/IdealGas.h"

#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/support/Error.h"
#include "support/Describe.h"

#include <cmath>
#include <sstream>

namespace schlieren {

namespace {
[[noreturn]] void bad(const std::string& array, std::size_t index, double value,
                      const std::string& what) {
  throw InvalidInput("ideal-gas density: " + array + " at index " + std::to_string(index) + " is " +
                     detail::formatValue(value) + " (" + what + ")");
}
} // namespace

std::string temperatureRequirement() {
  return "must be finite and within [" + detail::formatValue(kMinPlausibleTemperature) + ", " +
         detail::formatValue(kMaxPlausibleTemperature) + "] K";
}

void idealGasDensity(const double* pressure, const double* temperature, std::size_t count,
                     const std::vector<std::string>& species,
                     const std::vector<const double*>& massFractions, double specificGasConstant,
                     double* rhoOut, const std::map<std::string, double>& molarMasses,
                     double pressureOffset) {
  if (!pressure || !temperature || !rhoOut)
    throw InvalidInput("ideal-gas density: pressure, temperature and output arrays are required");
  if (species.size() != massFractions.size())
    throw InvalidInput("ideal-gas density: one mass-fraction array is needed per species");
  checkDistinctSpecies(species);
  std::vector<double> inverseMolarMass;
  for (const std::string& name : species)
    inverseMolarMass.push_back(1.0 / speciesMolarMass(name, molarMasses));
  if (species.empty() && !(std::isfinite(specificGasConstant) && specificGasConstant > 0)) {
    std::ostringstream s;
    s << "ideal-gas density: without species a positive specific gas constant is needed, got "
      << specificGasConstant;
    throw InvalidInput(s.str());
  }
  if (!std::isfinite(pressureOffset)) {
    std::ostringstream s;
    s << "ideal-gas density: the pressure offset is " << pressureOffset << " (must be finite, Pa)";
    throw InvalidInput(s.str());
  }
  for (std::size_t j = 0; j < count; ++j) {
    const double p = pressure[j] + pressureOffset, T = temperature[j];
    if (!std::isfinite(p) || !(p > 0)) bad("pressure", j, p, "must be finite and positive, Pa");
    if (!plausibleTemperature(T)) bad("temperature", j, T, temperatureRequirement());
    double R = specificGasConstant;
    if (!species.empty()) {
      double sum = 0;
      for (std::size_t k = 0; k < species.size(); ++k) {
        const double y = massFractions[k][j];
        if (!plausibleMassFraction(y)) bad("Y_" + species[k], j, y, massFractionRequirement(y));
        sum += y * inverseMolarMass[k];
      }
      if (!(sum > 0)) bad("sum of Y_k / W_k", j, sum, "must be positive");
      R = kUniversalGasConstant * sum;
    }
    rhoOut[j] = p / (R * T);
  }
}

} // namespace schlieren
