#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/medium/IdealGas.h"

#include "schlieren/support/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

using schlieren::canonicalSpeciesName;
using schlieren::gladstoneDaleCoefficient;
using schlieren::GladstoneDaleMixture;
using schlieren::InvalidInput;

namespace {

constexpr double k532 = 532e-9;
constexpr double k589 = 589.3e-9;
constexpr double k633 = 632.8e-9;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// Message of the InvalidInput thrown by f; records a failure if none is thrown.
template <class F> std::string thrownMessage(F f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected schlieren::InvalidInput";
  return {};
}

void expectContains(const std::string& message, const std::vector<std::string>& parts) {
  for (const std::string& part : parts)
    EXPECT_NE(message.find(part), std::string::npos)
        << "message \"" << message << "\" lacks \"" << part << "\"";
}

// |value - table| <= units * (one unit in the table's last printed digit).
void expectRoundsTo(double value, double table, int digits, double units = 0.5) {
  const double unit = std::pow(10.0, std::floor(std::log10(table)) - (digits - 1));
  EXPECT_LE(std::fabs(value - table), units * unit) << "value " << value << " table " << table;
}

} // namespace

// docs/numerics.md section 5, test G1: dry air assembled by mass from its components.
TEST(GladstoneDale, G1DryAirMixtureMatchesCiddorAir) {
  const std::vector<std::string> species = {"N2", "O2", "Ar", "CO2"};
  const std::vector<double> y = {0.75518, 0.23135, 0.01288, 0.00059};
  for (double lambda : {k532, k589, k633}) {
    double mixture = 0.0;
    for (std::size_t k = 0; k < species.size(); ++k)
      mixture += y[k] * gladstoneDaleCoefficient(species[k], lambda);
    const double air = GladstoneDaleMixture::airCoefficient(lambda);
    const double rel = (mixture - air) / air;
    std::cout << "G1 lambda = " << lambda * 1e9 << " nm: K_mix = " << mixture << ", K_air = " << air
              << ", relative difference = " << rel << "\n";
    RecordProperty("G1_rel_diff_" + std::to_string(static_cast<int>(std::lround(lambda * 1e10))),
                   std::to_string(rel));
    EXPECT_LT(std::fabs(rel), 1e-3);

    // The same mixture through refractiveIndex.
    const GladstoneDaleMixture mix(species, lambda);
    const double rho = 1.225;
    std::vector<const double*> fractions;
    for (const double& yk : y)
      fractions.push_back(&yk);
    double n = 0.0;
    mix.refractiveIndex(&rho, fractions, 1, &n);
    EXPECT_NEAR(n - 1.0, rho * mixture, 1e-15);
  }
}

TEST(GladstoneDale, TableValuesMatchReferenceAtThreeWavelengths) {
  struct Row {
    const char* species;
    double k532, k589, k633;
    int digits;
  };
  const Row rows[] = {
      {"air", 2.271e-4, 2.262e-4, 2.257e-4, 4}, {"N2", 2.396e-4, 2.387e-4, 2.382e-4, 4},
      {"O2", 1.904e-4, 1.895e-4, 1.889e-4, 4},  {"H2O", 3.157e-4, 3.140e-4, 3.130e-4, 4},
      {"CO2", 2.296e-4, 2.286e-4, 2.280e-4, 4}, {"Ar", 1.586e-4, 1.580e-4, 1.577e-4, 4},
      {"He", 1.955e-4, 1.951e-4, 1.950e-4, 4},  {"H2", 1.551e-3, 1.543e-3, 1.539e-3, 4},
      {"CH4", 6.26e-4, 6.20e-4, 6.17e-4, 3},
  };
  for (const Row& r : rows) {
    SCOPED_TRACE(r.species);
    // 589.3 nm to the table's rounding. The other columns get one unit: the reference
    // prints H2O at 632.8 nm (3.1295e-4) and He at 532 nm (1.9545e-4) rounded upwards.
    expectRoundsTo(gladstoneDaleCoefficient(r.species, k589), r.k589, r.digits);
    expectRoundsTo(gladstoneDaleCoefficient(r.species, k532), r.k532, r.digits, 1.0);
    expectRoundsTo(gladstoneDaleCoefficient(r.species, k633), r.k633, r.digits, 1.0);
  }
}

TEST(GladstoneDale, AirMatchesCiddorFormulaOverIdealDensity) {
  const double s2 = 1.0 / (0.5893 * 0.5893);
  const double nm1 = 1e-8 * (5792105.0 / (238.0185 - s2) + 167917.0 / (57.362 - s2));
  const double molarMass = 1e-3 * (28.9635 + 12.011e-6 * 50.0);
  const double rho = 101325.0 * molarMass / (8.314462618 * 288.15);
  EXPECT_NEAR(GladstoneDaleMixture::airCoefficient(k589), nm1 / rho, 1e-15);
  EXPECT_DOUBLE_EQ(gladstoneDaleCoefficient("air", k589),
                   GladstoneDaleMixture::airCoefficient(k589));
}

TEST(GladstoneDale, ConstantCoefficientSpeciesHaveNoDispersion) {
  struct Row {
    const char* species;
    double k;
  };
  const Row rows[] = {{"CO", 2.70e-4}, {"NO", 2.21e-4}, {"C2H4", 5.75e-4}, {"N2O", 2.63e-4},
                      {"O", 1.82e-4},  {"N", 3.01e-4},  {"H", 2.6e-3}};
  for (const Row& r : rows) {
    SCOPED_TRACE(r.species);
    EXPECT_DOUBLE_EQ(gladstoneDaleCoefficient(r.species, k589), r.k);
    EXPECT_DOUBLE_EQ(gladstoneDaleCoefficient(r.species, k532), r.k);
  }
  const double oh = gladstoneDaleCoefficient("OH", k589);
  EXPECT_GE(oh, 1.8e-4);
  EXPECT_LE(oh, 2.4e-4);
}

TEST(GladstoneDale, NormalDispersionKDecreasesWithWavelength) {
  EXPECT_GT(gladstoneDaleCoefficient("air", k532), gladstoneDaleCoefficient("air", k633));
  for (const char* s : {"N2", "O2", "H2O", "Ar", "CO2", "CH4", "H2", "He"})
    EXPECT_GT(gladstoneDaleCoefficient(s, k532), gladstoneDaleCoefficient(s, k633)) << s;
}

TEST(GladstoneDale, WavelengthOutsideRangeRejected) {
  for (double lambda : {0.0, -589e-9, 0.1e-6, 2.5e-6, kNaN, kInf}) {
    expectContains(thrownMessage([&] { gladstoneDaleCoefficient("air", lambda); }), {"wavelength"});
    thrownMessage([&] { GladstoneDaleMixture({"N2"}, lambda); });
  }
  EXPECT_NO_THROW(gladstoneDaleCoefficient("air", schlieren::kGladstoneDaleMinWavelength));
  EXPECT_NO_THROW(gladstoneDaleCoefficient("air", schlieren::kGladstoneDaleMaxWavelength));
}

TEST(GladstoneDale, AliasAndArrayNameResolution) {
  const std::pair<const char*, const char*> aliases[] = {
      {"Y_CH4", "CH4"}, {"Y(CH4)", "CH4"},  {"MassFraction_CH4", "CH4"},
      {"ch4", "CH4"},   {"methane", "CH4"}, {"Air", "air"},
      {"AIR", "air"},   {"air", "air"},     {"water", "H2O"},
      {"Y_H2O", "H2O"}, {"y_oh", "OH"},     {"HE", "He"}};
  for (const auto& [alias, name] : aliases)
    EXPECT_EQ(canonicalSpeciesName(alias), name) << alias;
  EXPECT_DOUBLE_EQ(gladstoneDaleCoefficient("Y_CH4", k589), gladstoneDaleCoefficient("CH4", k589));
}

TEST(GladstoneDale, BareYPrefixIsNotStripped) {
  expectContains(thrownMessage([] { canonicalSpeciesName("YCH4"); }), {"YCH4"});
}

TEST(GladstoneDale, UnknownSpeciesErrorNamesSpecies) {
  expectContains(thrownMessage([] { gladstoneDaleCoefficient("Xenon", k589); }),
                 {"Xenon", "N2", "CH4"});
  expectContains(thrownMessage([] { canonicalSpeciesName("Y_Xe"); }), {"Y_Xe"});
}

TEST(GladstoneDale, KnownSpeciesListsTable) {
  const std::vector<std::string> known = schlieren::knownSpecies();
  EXPECT_EQ(known.size(), 17u);
  for (const char* s : {"air", "N2", "O2", "H2O", "Ar", "CO2", "CH4", "H2", "He", "CO", "NO",
                        "C2H4", "N2O", "O", "N", "H", "OH"}) {
    EXPECT_NE(std::find(known.begin(), known.end(), s), known.end()) << s;
    EXPECT_EQ(canonicalSpeciesName(s), s);
  }
}

TEST(GladstoneDaleMixture, ResolvesNamesAndTableCoefficients) {
  const GladstoneDaleMixture mix({"Y_N2", "oxygen", "Y(CH4)"}, k589);
  ASSERT_EQ(mix.size(), 3u);
  EXPECT_EQ(mix.name(0), "N2");
  EXPECT_EQ(mix.name(1), "O2");
  EXPECT_EQ(mix.name(2), "CH4");
  EXPECT_DOUBLE_EQ(mix.coefficient(0), gladstoneDaleCoefficient("N2", k589));
  EXPECT_DOUBLE_EQ(mix.coefficient(2), gladstoneDaleCoefficient("CH4", k589));
  EXPECT_DOUBLE_EQ(mix.wavelength(), k589);
  thrownMessage([&] { mix.coefficient(3); });
}

TEST(GladstoneDaleMixture, OverrideReplacesTableValue) {
  const GladstoneDaleMixture mix({"Y_CH4", "N2"}, k589, {{"methane", 7.0e-4}});
  EXPECT_DOUBLE_EQ(mix.coefficient(0), 7.0e-4);
  EXPECT_DOUBLE_EQ(mix.coefficient(1), gladstoneDaleCoefficient("N2", k589));
}

TEST(GladstoneDaleMixture, OverrideForUnknownSpeciesMakesItUsable) {
  const GladstoneDaleMixture mix({"Y_Xe", "N2"}, k589, {{"Xe", 1.5e-4}});
  EXPECT_EQ(mix.name(0), "Xe");
  EXPECT_DOUBLE_EQ(mix.coefficient(0), 1.5e-4);
  expectContains(thrownMessage([] {
                   GladstoneDaleMixture({"Kr"}, k589, {{"Xe", 1.5e-4}});
                 }),
                 {"Kr"});
}

TEST(GladstoneDaleMixture, InvalidOverrideRejected) {
  expectContains(thrownMessage([] {
                   GladstoneDaleMixture({"N2"}, k589, {{"N2", -1e-4}});
                 }),
                 {"N2", "-0.0001"});
  expectContains(thrownMessage([] {
                   GladstoneDaleMixture({"N2"}, k589, {{"N2", kNaN}});
                 }),
                 {"N2", "nan"});
  expectContains(thrownMessage([] {
                   GladstoneDaleMixture({"N2"}, k589, {{"Xe", kInf}});
                 }),
                 {"Xe", "inf"});
  // Two keys for the same species with different values.
  thrownMessage([] { GladstoneDaleMixture({"H2O"}, k589, {{"H2O", 3e-4}, {"water", 3.1e-4}}); });
}

TEST(GladstoneDaleMixture, HandComputedRefractiveIndex) {
  const GladstoneDaleMixture mix({"A", "B"}, k589, {{"A", 2.0e-4}, {"B", 1.0e-3}});
  const double rho[] = {1.2, 0.0, 2.0};
  const double ya[] = {0.25, 1.0, 0.5};
  const double yb[] = {0.75, 0.0, 0.5};
  double n[3] = {};
  mix.refractiveIndex(rho, {ya, yb}, 3, n);
  EXPECT_NEAR(n[0], 1.0 + 1.2 * (0.25 * 2.0e-4 + 0.75 * 1.0e-3), 1e-15); // 1.00096
  EXPECT_NEAR(n[0], 1.00096, 1e-15);
  EXPECT_DOUBLE_EQ(n[1], 1.0);
  EXPECT_NEAR(n[2], 1.0012, 1e-15);
}

TEST(GladstoneDaleMixture, EmptyMixtureUsesAir) {
  const GladstoneDaleMixture mix({}, k589);
  EXPECT_EQ(mix.size(), 0u);
  const double rho[] = {1.225, 0.5};
  double n[2] = {};
  mix.refractiveIndex(rho, {}, 2, n);
  const double kAir = GladstoneDaleMixture::airCoefficient(k589);
  EXPECT_DOUBLE_EQ(n[0], 1.0 + 1.225 * kAir);
  EXPECT_DOUBLE_EQ(n[1], 1.0 + 0.5 * kAir);

  const GladstoneDaleMixture custom({}, k589, {{"Air", 3.0e-4}});
  custom.refractiveIndex(rho, {}, 1, n);
  EXPECT_DOUBLE_EQ(n[0], 1.0 + 1.225 * 3.0e-4);
}

TEST(GladstoneDaleMixture, NaNDensityRejected) {
  const GladstoneDaleMixture mix({"N2"}, k589);
  const double rho[] = {1.0, 1.1, 1.2, kNaN};
  const double y[] = {1.0, 1.0, 1.0, 1.0};
  double n[4] = {};
  expectContains(thrownMessage([&] { mix.refractiveIndex(rho, {y}, 4, n, "Density"); }),
                 {"'Density'", "index 3", "nan"});
}

TEST(GladstoneDaleMixture, NegativeDensityRejected) {
  const GladstoneDaleMixture mix({}, k589);
  const double rho[] = {1.0, -0.5};
  double n[2] = {};
  expectContains(thrownMessage([&] { mix.refractiveIndex(rho, {}, 2, n, "rho"); }),
                 {"'rho'", "index 1", "-0.5"});
  const double inf[] = {kInf};
  expectContains(thrownMessage([&] { mix.refractiveIndex(inf, {}, 1, n); }),
                 {"'density'", "index 0", "inf"});
}

TEST(GladstoneDaleMixture, InfMassFractionRejected) {
  const GladstoneDaleMixture mix({"N2", "O2"}, k589);
  const double rho[] = {1.0, 1.0, 1.0};
  const double yn2[] = {0.77, 0.77, 0.77};
  const double yo2[] = {0.23, 0.23, kInf};
  double n[3] = {};
  expectContains(thrownMessage([&] {
                   mix.refractiveIndex(rho, {yn2, yo2}, 3, n);
                 }),
                 {"'Y_O2'", "index 2", "inf"});
  expectContains(thrownMessage([&] {
                   mix.refractiveIndex(rho, {yn2, yo2}, 3, n, "density", {"n2", "o2 fraction"});
                 }),
                 {"'o2 fraction'", "index 2"});
}

TEST(GladstoneDaleMixture, MismatchedFractionArrayCountRejected) {
  const GladstoneDaleMixture mix({"N2", "O2", "Ar"}, k589);
  const double rho[] = {1.0};
  const double y[] = {1.0};
  double n[1] = {};
  expectContains(thrownMessage([&] {
                   mix.refractiveIndex(rho, {y, y}, 1, n);
                 }),
                 {"2", "3", "N2", "O2", "Ar"});
  expectContains(
      thrownMessage([&] { GladstoneDaleMixture({}, k589).refractiveIndex(rho, {y}, 1, n); }),
      {"1", "0"});
}

// Physical K >= 0 with rho >= 0 keeps n >= 1, but negative mass fractions (CFD
// undershoots) are accepted and can make n <= 0.
TEST(GladstoneDaleMixture, NonPositiveIndexRejected) {
  const GladstoneDaleMixture mix({"N2"}, k589);
  const double rho[] = {1.0, 1000.0};
  const double y[] = {0.5, -10.0};
  double n[2] = {};
  expectContains(thrownMessage([&] { mix.refractiveIndex(rho, {y}, 2, n); }),
                 {"index 1", "'Y_N2'", "'density'", "<= 0"});
}

TEST(GladstoneDaleMixture, NonFiniteIndexRejected) {
  const GladstoneDaleMixture mix({"H2"}, k589);
  const double rho[] = {1e300};
  const double y[] = {1e300};
  double n[1] = {};
  expectContains(thrownMessage([&] { mix.refractiveIndex(rho, {y}, 1, n); }), {"index 0", "inf"});
}

// The ideal-gas density path against a hand computation.

TEST(IdealGas, DensityFromPressureAndTemperature) {
  // Dry air by its gas constant: 101325 Pa, 288.15 K -> 1.2250 kg/m^3.
  const double p[2] = {101325.0, 2e5}, T[2] = {288.15, 600.0};
  double rho[2];
  schlieren::idealGasDensity(p, T, 2, {}, {}, 287.05, rho);
  EXPECT_NEAR(rho[0], 101325.0 / (287.05 * 288.15), 1e-12);
  EXPECT_NEAR(rho[0], 1.2250, 1e-4);
  // A mixture by mass: half N2, half H2. 1/W = 0.5/28.0134e-3 + 0.5/2.01588e-3.
  const double yN2[2] = {0.5, 1.0}, yH2[2] = {0.5, 0.0};
  schlieren::idealGasDensity(p, T, 2, {"N2", "Y_H2"}, {yN2, yH2}, 0.0, rho);
  const double W =
      1.0 / (0.5 / schlieren::speciesMolarMass("N2") + 0.5 / schlieren::speciesMolarMass("H2"));
  EXPECT_NEAR(rho[0], 101325.0 * W / (8.314462618 * 288.15), 1e-12);
  EXPECT_NEAR(rho[1], 2e5 * schlieren::speciesMolarMass("N2") / (8.314462618 * 600.0), 1e-12);
  std::cout << "[ideal gas] air 101325 Pa 288.15 K: " << 101325.0 / (287.05 * 288.15)
            << " kg/m^3; N2/H2 50/50 by mass: " << rho[0] << " kg/m^3\n";
}

TEST(IdealGas, RejectsBadInput) {
  const double p[1] = {101325.0}, T[1] = {-5.0}, y[1] = {NAN};
  double rho[1];
  try {
    schlieren::idealGasDensity(p, T, 1, {}, {}, 287.05, rho);
    ADD_FAILURE() << "no throw";
  } catch (const schlieren::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("temperature at index 0"), std::string::npos) << e.what();
  }
  const double T2[1] = {300.0};
  EXPECT_THROW(schlieren::idealGasDensity(p, T2, 1, {}, {}, 0.0, rho), schlieren::InvalidInput);
  EXPECT_THROW(schlieren::idealGasDensity(p, T2, 1, {"N2"}, {y}, 0.0, rho),
               schlieren::InvalidInput);
  EXPECT_THROW(schlieren::idealGasDensity(p, T2, 1, {"Xe42"}, {y}, 0.0, rho),
               schlieren::InvalidInput);
}

// Species the table lacks (disk_out_ref's AsH3, GaMe3) need their molar mass
// given; an override also replaces a table value.
TEST(IdealGas, MolarMassOverridesAndPressureOffset) {
  const double p[1] = {1000.0}, T[1] = {500.0}, yA[1] = {0.25}, yH2[1] = {0.75};
  const std::map<std::string, double> W = {{"AsH3", 77.9454e-3}};
  double rho[1];
  schlieren::idealGasDensity(p, T, 1, {"Y_AsH3", "H2"}, {yA, yH2}, 0.0, rho, W, 100325.0);
  const double inverseW = 0.25 / 77.9454e-3 + 0.75 / 2.01588e-3;
  EXPECT_NEAR(rho[0], 101325.0 / (8.314462618 * inverseW * 500.0), 1e-14);
  // Without the override the unknown species is named, with the remedy.
  const std::string message = thrownMessage([&] {
    schlieren::idealGasDensity(p, T, 1, {"AsH3", "H2"}, {yA, yH2}, 0.0, rho);
  });
  expectContains(message, {"AsH3", "molar mass"});
  // Overrides must be positive; they replace the table (H2 at twice its mass).
  EXPECT_THROW(schlieren::speciesMolarMass("AsH3", {{"AsH3", -1.0}}), schlieren::InvalidInput);
  EXPECT_DOUBLE_EQ(schlieren::speciesMolarMass("Y_H2", {{"hydrogen", 4.0e-3}}), 4.0e-3);
  EXPECT_DOUBLE_EQ(schlieren::speciesMolarMass("Y_H2", {{"AsH3", 1.0}}), 2.01588e-3);
  // An offset that leaves a non-positive pressure is named like any bad pressure.
  expectContains(
      thrownMessage([&] { schlieren::idealGasDensity(p, T, 1, {}, {}, 287.05, rho, {}, -2000.0); }),
      {"pressure at index 0", "-1000"});
}
