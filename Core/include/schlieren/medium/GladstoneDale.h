#pragma once
// Gladstone-Dale coefficients K = (n - 1)/rho [m^3/kg] for gases and mixtures.
// For a mixture, n = 1 + rho * sum_k Y_k K_k (Y_k mass fractions), which is exact to
// first order in n - 1, i.e. to ~3e-4 relative for gases.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace schlieren {

// Wavelengths accepted by the coefficient functions [m]. Some dispersion formulas
// were fitted over a narrower band; inside this range they extrapolate smoothly.
constexpr double kGladstoneDaleMinWavelength = 0.2e-6;
constexpr double kGladstoneDaleMaxWavelength = 2.0e-6;

// What a gas or liquid can be. Gladstone-Dale with K >= 0 and rho >= 0 gives
// n >= 1: gases at 1 atm are near 1.0003 and about 1.15 at 1000 bar, liquids
// 1.33 (water) to about 1.8, and no fluid reaches 3. n < 1 comes only from
// negative mass fractions or a plasma's electrons (n - 1 ~ -1e-5). Samples
// outside [0.5, 3] are refused: a solver's fill value (1e30 kg/m^3 of air
// gives n - 1 ~ 2e26) lies many orders beyond either bound.
constexpr double kMinPlausibleIndex = 0.5;
constexpr double kMaxPlausibleIndex = 3.0;
// Mass fractions must lie in [-tol, 1 + tol]: solvers' round-off leaves small
// undershoots, which are used as they are (their share of n - 1 is below
// 1e-5 of it); anything beyond is refused.
constexpr double kMassFractionTolerance = 1e-6;
// The largest K of any species in the table (atomic hydrogen, 2.6e-3 m^3/kg)
// is below this; a larger coefficient is named as a likely cause.
constexpr double kMaxPlausibleCoefficient = 1e-2;

// K [m^3/kg] of a species at a vacuum wavelength [m]. The name may be an alias or an
// array name (see canonicalSpeciesName). Throws InvalidInput for an unknown species
// or a wavelength that is non-finite or outside the accepted range.
double gladstoneDaleCoefficient(const std::string& species, double wavelengthMetres);

// Resolves aliases case-insensitively ("air", "AIR", "water", "ch4") and CFD array
// names of the forms "Y_CH4", "Y(CH4)" and "MassFraction_CH4" to the canonical table
// name. A bare "Y" prefix ("YCH4") is not stripped. Throws InvalidInput if unknown.
std::string canonicalSpeciesName(const std::string& nameOrArrayName);

// Molar mass [kg/mol] of a table species (name resolved as above).
double speciesMolarMass(const std::string& species);
// The same, where `overrides` (kg/mol, keyed by species name and matched like
// GladstoneDaleMixture's overrides) may replace the table or name a species it
// lacks. Throws InvalidInput for an unknown species without an override, or an
// override that is not finite and positive.
double speciesMolarMass(const std::string& species, const std::map<std::string, double>& overrides);

// Canonical names of all species in the built-in table.
std::vector<std::string> knownSpecies();

// Throws InvalidInput naming both entries when two names mean one species
// ("Y_N2" and "N2", "water" and "H2O"): it would be counted twice.
void checkDistinctSpecies(const std::vector<std::string>& namesOrArrayNames);

// The plausibility checks (false for NaN), and what a refused value breaks,
// for messages: "is non-finite or <= 0", "is outside [0.5, 3], ...".
inline bool plausibleIndex(double n) {
  return n >= kMinPlausibleIndex && n <= kMaxPlausibleIndex;
}
inline bool plausibleMassFraction(double y) {
  return y >= -kMassFractionTolerance && y <= 1.0 + kMassFractionTolerance;
}
std::string indexRequirement(double n);
std::string massFractionRequirement(double y);

class GladstoneDaleMixture {
public:
  // Species names may be aliases or array names. Overrides replace table values and
  // are keyed by species name; an override may name a species the table lacks, which
  // makes it usable. Override values must be finite and >= 0. An override keyed
  // "air" also replaces the default used by an empty mixture. Two names for one
  // species are refused (see checkDistinctSpecies).
  GladstoneDaleMixture(const std::vector<std::string>& species, double wavelengthMetres,
                       const std::map<std::string, double>& overrides = {});

  std::size_t size() const { return names_.size(); }
  double coefficient(std::size_t i) const;
  const std::string& name(std::size_t i) const;
  double wavelength() const { return wavelength_; }
  // K of the empty mixture: dry air at the wavelength, or the "air" override.
  double defaultCoefficient() const { return airCoefficient_; }

  // nOut[j] = 1 + density[j] * sum_k massFractions[k][j] K_k for j < count; with no
  // species, nOut[j] = 1 + K_air density[j]. Names label arrays in error messages
  // (default "Y_<species>"). Throws InvalidInput naming array, index and value for a
  // non-finite or negative density, a non-finite mass fraction or one outside
  // [0, 1] (see kMassFractionTolerance), a resulting n that is non-finite or
  // outside [kMinPlausibleIndex, kMaxPlausibleIndex], or a number of fraction
  // arrays different from size().
  void refractiveIndex(const double* density, const std::vector<const double*>& massFractions,
                       std::size_t count, double* nOut, const std::string& densityName = "density",
                       const std::vector<std::string>& fractionNames = {}) const;

  // Ciddor (1996) standard dry air at the given wavelength [m].
  static double airCoefficient(double wavelengthMetres);

private:
  std::vector<std::string> names_;
  std::vector<double> coefficients_;
  double wavelength_;
  double airCoefficient_;
};

} // namespace schlieren
