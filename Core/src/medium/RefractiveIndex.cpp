#include "schlieren/medium/RefractiveIndex.h"

#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/medium/IdealGas.h"
#include "schlieren/medium/ValidMask.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Memory.h"
#include "support/Describe.h"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <map>
#include <memory>
#include <new>
#include <sstream>

namespace schlieren {

namespace {

using detail::formatShort;
using detail::formatValue;
using detail::sampleLabel;

// Denser than any matter (osmium: 22.6e3 kg/m^3): a density beyond this is
// named as a likely fill value.
constexpr double kDensestMatter = 1e5;

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r\n");
  const auto end = s.find_last_not_of(" \t\r\n");
  return begin == std::string::npos ? std::string() : s.substr(begin, end - begin + 1);
}

[[noreturn]] void badSetting(const char* property, double value, const char* unit,
                             const std::string& requirement) {
  throw InvalidInput(std::string(property) + " is " + formatValue(value) + " " + unit + "; " +
                     requirement);
}

// What the samples are made of, resolved once before any sample is read.
struct Composition {
  std::vector<std::string> arrays;      // the mass-fraction arrays' names
  std::vector<const double*> fractions; // their values
  std::vector<double> K;                // m^3/kg per species
  std::vector<double> inverseMolarMass; // 1 / W_k, ideal gas with species only
  double defaultK = 0;                  // m^3/kg without species
  std::string defaultOrigin;            // where defaultK comes from, for messages
  bool userCoefficient = false;         // defaultK is the GladstoneDaleCoefficient
};

// The lattice messages place a sample in (see GasSamples::wholeDims).
std::array<int, 3> labelDims(const GasSamples& s) {
  return s.wholeDims[0] > 0 ? s.wholeDims : s.dims;
}

std::size_t checkedCount(const GasSamples& s) {
  std::size_t count = 1;
  for (int a = 0; a < 3; ++a) {
    if (s.dims[a] < 1)
      throw InvalidInput("refractive index: the samples' lattice has " + std::to_string(s.dims[a]) +
                         " samples along axis " + std::to_string(a));
    count *= std::size_t(s.dims[a]);
  }
  auto require = [](const NamedSamples& a, const char* role) {
    if (!a.values) throw InvalidInput(std::string("refractive index: no ") + role + " array");
  };
  if (!s.density.values) {
    require(s.pressure, "pressure");
    require(s.temperature, "temperature");
  }
  for (const NamedSamples& y : s.massFractions)
    require(y, "mass-fraction");
  return count;
}

Composition resolveComposition(const GasSamples& s, const IndexSettings& settings) {
  Composition c;
  for (const NamedSamples& y : s.massFractions) {
    c.arrays.push_back(y.name);
    c.fractions.push_back(y.values);
  }
  checkDistinctSpecies(c.arrays);
  const SpeciesCoefficients table = parseSpeciesCoefficients(settings.speciesCoefficients);
  std::map<std::string, double> coefficients = table.gladstoneDale;
  c.userCoefficient = c.arrays.empty() && settings.gladstoneDaleCoefficient > 0;
  if (c.userCoefficient) coefficients["air"] = settings.gladstoneDaleCoefficient;
  try {
    const GladstoneDaleMixture mixture(c.arrays, settings.wavelength, coefficients);
    for (std::size_t k = 0; k < mixture.size(); ++k)
      c.K.push_back(mixture.coefficient(k));
    c.defaultK = mixture.defaultCoefficient();
    if (!s.density.values)
      for (const std::string& name : c.arrays)
        c.inverseMolarMass.push_back(1.0 / speciesMolarMass(name, table.molarMass));
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string("mass fractions: ") + e.what() +
                       " (Species Coefficients gives one as 'NAME K [W]')");
  }
  const bool tableAir = c.defaultK != GladstoneDaleMixture::airCoefficient(settings.wavelength);
  c.defaultOrigin = c.userCoefficient ? "GladstoneDaleCoefficient"
                    : tableAir        ? "SpeciesCoefficients' entry for air"
                                      : "standard dry air at the Wavelength";
  return c;
}

std::size_t countMasked(const unsigned char* valid, std::size_t count) {
  if (!valid) return 0;
  return std::size_t(std::count(valid, valid + count, static_cast<unsigned char>(0)));
}

[[noreturn]] void badSample(const char* what, const std::string& array, std::size_t j,
                            const std::array<int, 3>& dims, double value,
                            const std::string& requirement) {
  throw InvalidInput(std::string(what) + " at " + sampleLabel(j, dims) + " in array '" + array +
                     "' is " + formatValue(value) + " (" + requirement + ")");
}

// rho = (p + BackgroundPressure) / (R T), R from the mass fractions or the
// GasConstant; masked samples get 0.
std::vector<double> idealGasDensity(const GasSamples& s, const IndexSettings& settings,
                                    const Composition& c, std::size_t count) {
  std::vector<double> rho(count, 0.0);
  const double* p = s.pressure.values;
  const double* T = s.temperature.values;
  for (std::size_t j = 0; j < count; ++j) {
    if (s.valid && !s.valid[j]) continue;
    const double pj = p[j] + settings.backgroundPressure;
    if (!(pj > 0.0 && pj <= DBL_MAX))
      badSample("ideal-gas density: pressure", s.pressure.name, s.firstIndex + j, labelDims(s),
                p[j],
                settings.backgroundPressure == 0
                    ? "must be finite and positive, Pa"
                    : "with the BackgroundPressure of " + formatValue(settings.backgroundPressure) +
                          " Pa added, must be finite and positive, Pa");
    if (!plausibleTemperature(T[j]))
      badSample("ideal-gas density: temperature", s.temperature.name, s.firstIndex + j,
                labelDims(s), T[j], temperatureRequirement());
    double R = settings.gasConstant;
    if (!c.arrays.empty()) {
      double sum = 0;
      for (std::size_t k = 0; k < c.arrays.size(); ++k) {
        const double y = c.fractions[k][j];
        if (!plausibleMassFraction(y))
          badSample("ideal-gas density: mass fraction", c.arrays[k], s.firstIndex + j, labelDims(s),
                    y, massFractionRequirement(y));
        sum += y * c.inverseMolarMass[k];
      }
      if (!(sum > 0))
        badSample("ideal-gas density: sum of Y_k / W_k", "(the mass fractions)", s.firstIndex + j,
                  labelDims(s), sum, "must be positive");
      R = kUniversalGasConstant * sum;
    }
    rho[j] = pj / (R * T[j]);
  }
  return rho;
}

// The most likely reason for an implausible n at sample j.
std::string likelyCause(const Composition& c, std::size_t j, double rho) {
  for (std::size_t k = 0; k < c.arrays.size(); ++k)
    if (!plausibleMassFraction(c.fractions[k][j]))
      return "the mass fraction in '" + c.arrays[k] + "' is " + formatValue(c.fractions[k][j]) +
             ", outside [0, 1]";
  const std::string farAbove = " m^3/kg, far above any gas's (the table's largest, atomic "
                               "hydrogen's, is 2.6e-3 m^3/kg)";
  if (c.arrays.empty() && c.defaultK > kMaxPlausibleCoefficient)
    return "the " + c.defaultOrigin + " is " + formatShort(c.defaultK) + farAbove;
  for (std::size_t k = 0; k < c.arrays.size(); ++k)
    if (c.K[k] > kMaxPlausibleCoefficient)
      return "SpeciesCoefficients gives the species of '" + c.arrays[k] +
             "' K = " + formatShort(c.K[k]) + farAbove;
  if (rho > kDensestMatter)
    return "a density of " + formatShort(rho) +
           " kg/m^3 is denser than any matter: a solver's fill value for samples outside the "
           "flow? (mark them with vtkValidPointMask = 0, or replace them)";
  return "check the units (kg/m^3, Pa, K) and the Gladstone-Dale coefficients";
}

[[noreturn]] void implausibleIndex(const GasSamples& s, const IndexSettings& settings,
                                   const Composition& c, std::size_t j, double rho, double n) {
  std::ostringstream m;
  m << "refractive index: n = " << formatShort(n) << " at "
    << sampleLabel(s.firstIndex + j, labelDims(s)) << " " << indexRequirement(n)
    << "; it comes from ";
  if (s.density.values) {
    m << "the density " << formatValue(rho) << " kg/m^3 in array '" << s.density.name << "'";
  } else {
    m << "the ideal-gas density " << formatShort(rho) << " kg/m^3 of the pressure "
      << formatValue(s.pressure.values[j]) << " Pa in '" << s.pressure.name << "'";
    if (settings.backgroundPressure != 0)
      m << " (plus the BackgroundPressure " << formatValue(settings.backgroundPressure) << " Pa)";
    m << " and the temperature " << formatValue(s.temperature.values[j]) << " K in '"
      << s.temperature.name << "'";
  }
  if (c.arrays.empty())
    m << " and K = " << formatShort(c.defaultK) << " m^3/kg (" << c.defaultOrigin << ")";
  for (std::size_t k = 0; k < c.arrays.size(); ++k)
    m << (k == 0 ? " and the mass fractions " : ", ") << "'" << c.arrays[k]
      << "' = " << formatValue(c.fractions[k][j]) << " (K = " << formatShort(c.K[k]) << " m^3/kg)";
  m << "; likely cause: " << likelyCause(c, j, rho);
  throw InvalidInput(m.str());
}

// n = 1 + rho sum_k Y_k K_k at every valid sample; masked samples get 1.
std::vector<double> indexSamples(const GasSamples& s, const IndexSettings& settings,
                                 const Composition& c, const std::vector<double>& idealRho,
                                 std::size_t count) {
  std::vector<double> n(count, 1.0);
  const std::size_t m = c.arrays.size();
  for (std::size_t j = 0; j < count; ++j) {
    if (s.valid && !s.valid[j]) continue;
    double rho = 0;
    if (s.density.values) {
      rho = s.density.values[j];
      // One comparison pair rejects NaN, negative values and +Inf.
      if (!(rho >= 0.0 && rho <= DBL_MAX))
        badSample("refractive index: density", s.density.name, s.firstIndex + j, labelDims(s), rho,
                  "must be finite and >= 0, kg/m^3");
    } else {
      rho = idealRho[j];
    }
    double sum = m == 0 ? c.defaultK : 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      const double y = c.fractions[k][j];
      if (!std::isfinite(y))
        badSample("refractive index: mass fraction", c.arrays[k], s.firstIndex + j, labelDims(s), y,
                  "must be finite");
      sum += y * c.K[k];
    }
    n[j] = 1.0 + rho * sum;
    // n first: a fraction far out of range shows as an n no gas has, and that
    // message names every array involved.
    if (!plausibleIndex(n[j])) implausibleIndex(s, settings, c, j, rho, n[j]);
    for (std::size_t k = 0; k < m; ++k)
      if (!plausibleMassFraction(c.fractions[k][j]))
        badSample("refractive index: mass fraction", c.arrays[k], s.firstIndex + j, labelDims(s),
                  c.fractions[k][j], massFractionRequirement(c.fractions[k][j]));
  }
  return n;
}

// Mass fractions that do not add up to 1 leave part of the gas without a
// coefficient: worth saying, not an error (solvers often omit the carrier).
std::string fractionSumWarning(const GasSamples& s, const Composition& c, std::size_t count) {
  if (c.arrays.empty()) return "";
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (std::size_t j = 0; j < count; ++j) {
    if (s.valid && !s.valid[j]) continue;
    double sum = 0;
    for (const double* y : c.fractions)
      sum += y[j];
    lo = std::min(lo, sum);
    hi = std::max(hi, sum);
  }
  if (lo >= 0.99 && hi <= 1.01) return "";
  std::ostringstream m;
  m << "the mass fractions add up to between " << lo << " and " << hi
    << ", not 1: species not listed contribute nothing to the refractive index"
    << (!s.density.values ? ", and the ideal gas's molar mass (1/W = sum Y_k / W_k) is wrong by "
                            "the same share, so is its density: list every species, or give no "
                            "mass fractions and a Gas Constant"
                          : "");
  return m.str();
}

} // namespace

IndexField refractiveIndexField(const GasSamples& samples, const IndexSettings& settings) {
  settings.validate();
  const std::size_t count = checkedCount(samples);
  const Composition composition = resolveComposition(samples, settings);
  IndexField field;
  field.masked = countMasked(samples.valid, count);
  try {
    std::vector<double> rho;
    if (!samples.density.values) rho = idealGasDensity(samples, settings, composition, count);
    field.n = indexSamples(samples, settings, composition, rho, count);
    rho = {};
    if (field.masked && samples.fillMasked)
      fillMaskedSamples(samples.dims, samples.valid, field.n.data());
  } catch (const std::bad_alloc&) {
    throwOutOfMemory("the refractive-index samples and their masked-sample fill",
                     double(count) * 24.0);
  }
  field.warning = fractionSumWarning(samples, composition, count);
  return field;
}

void IndexSettings::validate() const {
  if (!(wavelength >= kGladstoneDaleMinWavelength && wavelength <= kGladstoneDaleMaxWavelength))
    badSetting("Wavelength", wavelength, "m",
               "it must lie in [" + formatValue(kGladstoneDaleMinWavelength) + ", " +
                   formatValue(kGladstoneDaleMaxWavelength) + "] m (vacuum wavelength)");
  if (!(gladstoneDaleCoefficient >= 0.0 && gladstoneDaleCoefficient <= DBL_MAX))
    badSetting("GladstoneDaleCoefficient", gladstoneDaleCoefficient, "m^3/kg",
               "it must be finite and >= 0 (0: standard dry air at the Wavelength)");
  if (!(gasConstant > 0.0 && gasConstant <= DBL_MAX))
    badSetting("GasConstant", gasConstant, "J/(kg K)", "it must be finite and > 0 (air: 287.05)");
  if (!std::isfinite(backgroundPressure))
    badSetting("BackgroundPressure", backgroundPressure, "Pa", "it must be finite");
}

SpeciesCoefficients parseSpeciesCoefficients(const std::string& text) {
  SpeciesCoefficients out;
  std::string entries = text;
  std::replace(entries.begin(), entries.end(), '\n', ';');
  std::istringstream list(entries);
  std::string entry;
  std::map<std::string, std::string> seen; // lower-cased name -> its entry
  while (std::getline(list, entry, ';')) {
    entry = trim(entry);
    if (entry.empty()) continue;
    std::istringstream fields(entry);
    std::string name, k, w, extra;
    fields >> name >> k >> w >> extra;
    auto number = [&](const std::string& field, const char* what) {
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(field, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != field.size() || !std::isfinite(v) || v < 0)
        throw InvalidInput("species coefficients (SpeciesCoefficients): entry '" + entry +
                           "': " + what + " '" + field + "' is not a finite number >= 0");
      return v;
    };
    if (k.empty() || !extra.empty())
      throw InvalidInput("species coefficients (SpeciesCoefficients): entry '" + entry +
                         "' must read 'NAME K [W]' (K in m^3/kg, W in kg/mol)");
    std::string lower = name;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    const auto first = seen.emplace(lower, entry);
    if (!first.second)
      throw InvalidInput("species coefficients (SpeciesCoefficients): species '" + name +
                         "' is given twice, in '" + first.first->second + "' and '" + entry +
                         "'; give each species once");
    if (k != "-") out.gladstoneDale[name] = number(k, "coefficient");
    if (!w.empty()) out.molarMass[name] = number(w, "molar mass");
  }
  return out;
}

} // namespace schlieren
