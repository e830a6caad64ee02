#include "schlieren/medium/GladstoneDale.h"

#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"
#include "support/Describe.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <sstream>

namespace schlieren {
namespace {

constexpr double kAtmosphere = 101325.0; // Pa
constexpr double kZeroCelsius = 273.15;  // K

// Refractivity n - 1 at the formula's own (p, T) as a function of sigma2 = 1/lambda^2
// with lambda in micrometres. Formulas as collected in the Met Office UM radiation
// module refract_re_ccf (from refractiveindex.info); primary sources per entry below.
using Refractivity = double (*)(double sigma2);

// Ciddor, Appl. Opt. 35, 1566 (1996): standard dry air, 15 C, 101325 Pa, 450 ppm CO2.
double airRefractivity(double s2) {
  return 1e-8 * (5792105.0 / (238.0185 - s2) + 167917.0 / (57.362 - s2));
}
// Peck & Khanna, JOSA 56, 1059 (1966); 0 C, 1 atm.
double n2Refractivity(double s2) {
  return 6.8552e-5 + 3.243157e-2 / (144.0 - s2);
}
// Zhang, Lu & Wang, Appl. Opt. 47, 3143 (2008) (+ Kren 2011); 20 C, 1 atm.
double o2Refractivity(double s2) {
  return 1.181494e-4 + 9.708931e-3 / (75.4 - s2);
}
// Ciddor (1996) water vapour; 20 C, 1333 Pa.
double h2oRefractivity(double s2) {
  return 1.022e-8 * (295.235 + s2 * (2.6422 + s2 * (-0.032380 + s2 * 0.004028)));
}
// Bideau-Mehu et al., JQSRT 25, 395 (1981); 0 C, 1 atm.
double arRefractivity(double s2) {
  return 2.50141e-3 / (91.012 - s2) + 5.00283e-4 / (87.892 - s2) + 5.22343e-2 / (214.02 - s2);
}
// Bideau-Mehu et al., Opt. Commun. 9, 432 (1973); 0 C, 1 atm.
double co2Refractivity(double s2) {
  return 6.99100e-2 / (166.175 - s2) + 1.44720e-3 / (79.609 - s2) + 6.42941e-5 / (56.3064 - s2) +
         5.21306e-5 / (46.0196 - s2) + 1.46847e-6 / (0.0584738 - s2);
}
// Loria, Ann. Phys. 334, 605 (1909). Read as 0 C, 1 atm: the 20 C label found with it
// disagrees with Kaye & Laby (n - 1 = 4.44e-4 at 0 C) and with the CH4 polarisability.
double ch4Refractivity(double s2) {
  return 4.2607e-4 + 6.1396687e-6 * s2;
}
// Peck & Hung, JOSA 67, 1550 (1977); 0 C, 1 atm.
double h2Refractivity(double s2) {
  return 0.0148956 / (180.7 - s2) + 0.0049037 / (92.0 - s2);
}
// Cuthbertson & Cuthbertson, Proc. R. Soc. A 135, 40 (1936); 0 C, 1 atm.
double heRefractivity(double s2) {
  return 0.014755297 / (426.2974 - s2);
}

struct Species {
  const char* name;
  const char* aliases;       // "|"-separated; matched case-insensitively like the name
  double molarMass;          // kg/mol
  Refractivity refractivity; // nullptr: no dispersion data, constantK applies
  double pressure;           // Pa, reference pressure of the formula
  double temperature;        // K, reference temperature of the formula
  double constantK;          // m^3/kg at 589.3 nm, only without a formula
};

// Ciddor's molar mass of dry air, 1e-3 [28.9635 + 12.011e-6 (x_CO2 - 400)], at 450 ppm.
constexpr double kAirMolarMass = 1e-3 * (28.9635 + 12.011e-6 * (450.0 - 400.0));

// Entries without a formula carry one constant K at 589.3 nm: they have no dispersion and
// are approximate (a few percent; H and OH to ~25%). Their mass fractions are small in most
// flames, so the effect on n - 1 is usually below 0.3%.
const Species kSpecies[] = {
    {"air", "dry air|dryair", kAirMolarMass, airRefractivity, kAtmosphere, kZeroCelsius + 15.0,
     0.0},
    {"N2", "nitrogen", 28.0134e-3, n2Refractivity, kAtmosphere, kZeroCelsius, 0.0},
    {"O2", "oxygen", 31.9988e-3, o2Refractivity, kAtmosphere, kZeroCelsius + 20.0, 0.0},
    {"H2O", "water|water vapour|water vapor", 18.01528e-3, h2oRefractivity, 1333.0,
     kZeroCelsius + 20.0, 0.0},
    {"Ar", "argon", 39.948e-3, arRefractivity, kAtmosphere, kZeroCelsius, 0.0},
    {"CO2", "carbon dioxide", 44.0095e-3, co2Refractivity, kAtmosphere, kZeroCelsius, 0.0},
    {"CH4", "methane", 16.04246e-3, ch4Refractivity, kAtmosphere, kZeroCelsius, 0.0},
    {"H2", "hydrogen", 2.01588e-3, h2Refractivity, kAtmosphere, kZeroCelsius, 0.0},
    {"He", "helium", 4.002602e-3, heRefractivity, kAtmosphere, kZeroCelsius, 0.0},
    // Kaye & Laby: n - 1 = 3.38e-4 (0 C, 1 atm, 589.3 nm), rho = 1.2497 kg/m^3.
    {"CO", "carbon monoxide", 28.0101e-3, nullptr, 0.0, 0.0, 2.70e-4},
    // Karl et al., AIAA 2003-4252 (CRC n - 1 = 2.97e-4 gives 2.22e-4).
    {"NO", "nitric oxide", 30.0061e-3, nullptr, 0.0, 0.0, 2.21e-4},
    // CRC n - 1 = 7.20e-4 at 0 C over the ideal-gas density 1.2517 kg/m^3.
    {"C2H4", "ethylene|ethene", 28.05316e-3, nullptr, 0.0, 0.0, 5.75e-4},
    // Kaye & Laby: n - 1 = 5.16e-4 (0 C, 1 atm).
    {"N2O", "nitrous oxide", 44.0128e-3, nullptr, 0.0, 0.0, 2.63e-4},
    // Alpher & White, Phys. Fluids 2, 153 (1959), alpha = 0.77 A^3; Karl et al. (2003).
    {"O", "atomic oxygen", 15.9994e-3, nullptr, 0.0, 0.0, 1.82e-4},
    // Karl et al. (2003); Alpher & White alpha = 1.13 A^3 gives 3.05e-4.
    {"N", "atomic nitrogen", 14.0067e-3, nullptr, 0.0, 0.0, 3.01e-4},
    // Exact static polarisability 4.5 a0^3 (2.50e-3) plus ~3.5% dynamic increase at 589 nm.
    {"H", "atomic hydrogen", 1.00794e-3, nullptr, 0.0, 0.0, 2.6e-3},
    // Midpoint of 1.8e-4 (additivity H2O - H) and 2.4e-4 (alpha ~ 1.07 A^3); uncertain.
    {"OH", "hydroxyl", 17.00734e-3, nullptr, 0.0, 0.0, 2.1e-4},
};

constexpr std::size_t kSpeciesCount = sizeof(kSpecies) / sizeof(kSpecies[0]);
constexpr std::size_t kAirIndex = 0;
constexpr std::size_t kNotFound = SIZE_MAX;

std::string toLower(const std::string& s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

bool startsWithIgnoreCase(const std::string& s, const char* prefix) {
  const std::string p(prefix);
  return s.size() > p.size() && toLower(s.substr(0, p.size())) == toLower(p);
}

std::size_t lookupExact(const std::string& name) {
  const std::string wanted = toLower(name);
  for (std::size_t i = 0; i < kSpeciesCount; ++i) {
    if (toLower(kSpecies[i].name) == wanted) return i;
    const std::string aliases = toLower(kSpecies[i].aliases);
    for (std::size_t begin = 0; begin <= aliases.size();) {
      const std::size_t bar = std::min(aliases.find('|', begin), aliases.size());
      if (bar > begin && aliases.compare(begin, bar - begin, wanted) == 0) return i;
      begin = bar + 1;
    }
  }
  return kNotFound;
}

// "Y_CH4", "Y(CH4)", "MassFraction_CH4" -> "CH4"; anything else unchanged. A bare "Y"
// prefix is left alone: stripping it would guess at names that merely start with Y.
std::string stripArrayWrapper(const std::string& name) {
  if (startsWithIgnoreCase(name, "MassFraction_")) return name.substr(13);
  if (startsWithIgnoreCase(name, "Y_")) return name.substr(2);
  if (name.size() > 3 && (name[0] == 'Y' || name[0] == 'y') && name[1] == '(' && name.back() == ')')
    return name.substr(2, name.size() - 3);
  return name;
}

// Whole name first, so a species whose name looks like a wrapper still resolves.
std::size_t lookup(const std::string& name) {
  const std::size_t i = lookupExact(name);
  return i != kNotFound ? i : lookupExact(stripArrayWrapper(name));
}

std::string knownList() {
  std::string out;
  for (std::size_t i = 0; i < kSpeciesCount; ++i) {
    if (i > 0) out += ", ";
    out += kSpecies[i].name;
  }
  return out;
}

[[noreturn]] void throwUnknown(const std::string& name, const char* hint) {
  throw InvalidInput("unknown species '" + name + "' (known species: " + knownList() + ")" + hint);
}

using detail::formatValue;

void checkWavelength(double wavelength) {
  if (!(wavelength >= kGladstoneDaleMinWavelength && wavelength <= kGladstoneDaleMaxWavelength))
    throw InvalidInput("Gladstone-Dale wavelength (Wavelength) " + formatValue(wavelength) +
                       " m is outside the supported range [" +
                       formatValue(kGladstoneDaleMinWavelength) + ", " +
                       formatValue(kGladstoneDaleMaxWavelength) + "] m");
}

// Caller has validated the wavelength.
double tableCoefficient(std::size_t index, double wavelength) {
  const Species& s = kSpecies[index];
  if (s.refractivity == nullptr) return s.constantK;
  const double microns = wavelength * 1e6;
  const double idealDensity = s.pressure * s.molarMass / (kUniversalGasConstant * s.temperature);
  return s.refractivity(1.0 / (microns * microns)) / idealDensity;
}

[[noreturn]] void throwBadElement(const std::string& array, std::size_t index, double value,
                                  const char* requirement) {
  throw InvalidInput("refractive index: array '" + array + "' at index " + std::to_string(index) +
                     " has value " + formatValue(value) + " (" + requirement + ")");
}

[[noreturn]] void throwBadRefractiveIndex(const std::string& densityName,
                                          const std::vector<std::string>& fractionNames,
                                          const std::vector<std::string>& speciesNames,
                                          std::size_t index, double rho, double n) {
  std::string arrays = "'" + densityName + "'";
  for (std::size_t k = 0; k < speciesNames.size(); ++k)
    arrays += ", '" + (fractionNames.empty() ? "Y_" + speciesNames[k] : fractionNames[k]) + "'";
  throw InvalidInput("refractive index: n = " + formatValue(n) + " at index " +
                     std::to_string(index) + " " + indexRequirement(n) + " (from arrays " + arrays +
                     ", density " + formatValue(rho) + ")");
}

} // namespace

double gladstoneDaleCoefficient(const std::string& species, double wavelengthMetres) {
  const std::size_t i = lookup(species);
  if (i == kNotFound) throwUnknown(species, "");
  checkWavelength(wavelengthMetres);
  return tableCoefficient(i, wavelengthMetres);
}

std::string canonicalSpeciesName(const std::string& nameOrArrayName) {
  const std::size_t i = lookup(nameOrArrayName);
  if (i == kNotFound) throwUnknown(nameOrArrayName, "");
  return kSpecies[i].name;
}

double speciesMolarMass(const std::string& species) {
  const std::size_t i = lookup(species);
  if (i == kNotFound) throwUnknown(species, "");
  return kSpecies[i].molarMass;
}

double speciesMolarMass(const std::string& species,
                        const std::map<std::string, double>& overrides) {
  const std::size_t i = lookup(species);
  const std::string wanted =
      toLower(i != kNotFound ? kSpecies[i].name : stripArrayWrapper(species));
  for (const auto& entry : overrides) {
    const std::size_t j = lookup(entry.first);
    if (toLower(j != kNotFound ? kSpecies[j].name : stripArrayWrapper(entry.first)) != wanted)
      continue;
    if (!(entry.second > 0.0 && entry.second <= DBL_MAX))
      throw InvalidInput("molar mass override for '" + entry.first + "' has value " +
                         formatValue(entry.second) + " (must be finite and > 0, kg/mol)");
    return entry.second;
  }
  if (i == kNotFound) throwUnknown(species, "; give its molar mass to use it");
  return kSpecies[i].molarMass;
}

void checkDistinctSpecies(const std::vector<std::string>& names) {
  auto species = [](const std::string& name) {
    const std::size_t i = lookup(name);
    return i != kNotFound ? std::string(kSpecies[i].name) : stripArrayWrapper(name);
  };
  for (std::size_t a = 0; a < names.size(); ++a)
    for (std::size_t b = a + 1; b < names.size(); ++b)
      if (toLower(species(names[a])) == toLower(species(names[b])))
        throw InvalidInput("mass fractions: '" + names[a] + "' and '" + names[b] +
                           "' are the same species (" + species(names[a]) +
                           "), which would be counted twice: give one of them");
}

std::string indexRequirement(double n) {
  if (!(n > 0.0 && n <= DBL_MAX)) return "is non-finite or <= 0";
  return "is outside [" + formatValue(kMinPlausibleIndex) + ", " + formatValue(kMaxPlausibleIndex) +
         "], implausible for a gas or liquid";
}

std::string massFractionRequirement(double y) {
  if (!std::isfinite(y)) return "mass fraction must be finite";
  return "mass fraction must lie in [0, 1] within " + formatValue(kMassFractionTolerance) +
         " (a solver's round-off)";
}

std::vector<std::string> knownSpecies() {
  std::vector<std::string> out;
  out.reserve(kSpeciesCount);
  for (const Species& s : kSpecies)
    out.emplace_back(s.name);
  return out;
}

double GladstoneDaleMixture::airCoefficient(double wavelengthMetres) {
  checkWavelength(wavelengthMetres);
  return tableCoefficient(kAirIndex, wavelengthMetres);
}

GladstoneDaleMixture::GladstoneDaleMixture(const std::vector<std::string>& species,
                                           double wavelengthMetres,
                                           const std::map<std::string, double>& overrides)
    : wavelength_(wavelengthMetres), airCoefficient_(0.0) {
  checkWavelength(wavelengthMetres);
  checkDistinctSpecies(species);

  // Known names key by canonical name so "water" and "H2O" meet; others by stripped name.
  auto key = [](const std::string& name) {
    const std::size_t i = lookup(name);
    return i != kNotFound ? std::string(kSpecies[i].name) : stripArrayWrapper(name);
  };
  std::map<std::string, double> resolved; // lower-cased key -> K
  for (const auto& entry : overrides) {
    const double k = entry.second;
    if (!(k >= 0.0 && k <= DBL_MAX))
      throw InvalidInput("Gladstone-Dale override for '" + entry.first + "' has value " +
                         formatValue(k) + " (must be finite and >= 0)");
    const auto inserted = resolved.emplace(toLower(key(entry.first)), k);
    if (!inserted.second && inserted.first->second != k)
      throw InvalidInput("Gladstone-Dale overrides give species '" + key(entry.first) +
                         "' two different values");
  }

  const auto airOverride = resolved.find("air");
  airCoefficient_ = airOverride != resolved.end() ? airOverride->second
                                                  : tableCoefficient(kAirIndex, wavelengthMetres);

  names_.reserve(species.size());
  coefficients_.reserve(species.size());
  for (const std::string& s : species) {
    const std::size_t i = lookup(s);
    const std::string name = key(s);
    const auto found = resolved.find(toLower(name));
    double k = 0.0;
    if (found != resolved.end())
      k = found->second;
    else if (i != kNotFound)
      k = tableCoefficient(i, wavelengthMetres);
    else
      throwUnknown(s, "; give a coefficient override to use it");
    names_.push_back(name);
    coefficients_.push_back(k);
  }
}

double GladstoneDaleMixture::coefficient(std::size_t i) const {
  if (i >= coefficients_.size())
    throw InvalidInput("Gladstone-Dale mixture has no species index " + std::to_string(i));
  return coefficients_[i];
}

const std::string& GladstoneDaleMixture::name(std::size_t i) const {
  if (i >= names_.size())
    throw InvalidInput("Gladstone-Dale mixture has no species index " + std::to_string(i));
  return names_[i];
}

void GladstoneDaleMixture::refractiveIndex(const double* density,
                                           const std::vector<const double*>& massFractions,
                                           std::size_t count, double* nOut,
                                           const std::string& densityName,
                                           const std::vector<std::string>& fractionNames) const {
  const std::size_t m = coefficients_.size();
  if (massFractions.size() != m) {
    std::string list;
    for (std::size_t k = 0; k < m; ++k)
      list += (k > 0 ? ", " : "") + names_[k];
    throw InvalidInput("refractive index: got " + std::to_string(massFractions.size()) +
                       " mass-fraction arrays for a mixture of " + std::to_string(m) +
                       " species (" + list + ")");
  }
  if (!fractionNames.empty() && fractionNames.size() != m)
    throw InvalidInput("refractive index: got " + std::to_string(fractionNames.size()) +
                       " mass-fraction array names for " + std::to_string(m) + " arrays");
  if (count == 0) return;
  if (density == nullptr)
    throw InvalidInput("refractive index: array '" + densityName + "' is null");
  if (nOut == nullptr) throw InvalidInput("refractive index: output array is null");
  for (std::size_t k = 0; k < m; ++k)
    if (massFractions[k] == nullptr)
      throw InvalidInput("refractive index: array '" +
                         (fractionNames.empty() ? "Y_" + names_[k] : fractionNames[k]) +
                         "' is null");

  const double* K = coefficients_.data();
  const double* const* Y = massFractions.data();
  for (std::size_t j = 0; j < count; ++j) {
    const double rho = density[j];
    // One comparison pair rejects NaN, negative values and +Inf.
    if (!(rho >= 0.0 && rho <= DBL_MAX))
      throwBadElement(densityName, j, rho, "density must be finite and >= 0");
    double sum = m == 0 ? airCoefficient_ : 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      const double y = Y[k][j];
      if (!std::isfinite(y))
        throwBadElement(fractionNames.empty() ? "Y_" + names_[k] : fractionNames[k], j, y,
                        "mass fraction must be finite");
      sum += y * K[k];
    }
    const double n = 1.0 + rho * sum;
    // n first: a fraction far out of range usually shows as an n that is not
    // a gas's, and that message names every array involved.
    if (!plausibleIndex(n)) throwBadRefractiveIndex(densityName, fractionNames, names_, j, rho, n);
    for (std::size_t k = 0; k < m; ++k)
      if (!plausibleMassFraction(Y[k][j]))
        throwBadElement(fractionNames.empty() ? "Y_" + names_[k] : fractionNames[k], j, Y[k][j],
                        massFractionRequirement(Y[k][j]).c_str());
    nOut[j] = n;
  }
}

} // namespace schlieren
