// The refractive-index field from solver arrays: plausibility bounds, settings
// named as the filter's properties, species given twice, masks.
#include "schlieren/medium/RefractiveIndex.h"

#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/medium/IdealGas.h"
#include "schlieren/support/Error.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace schlieren;
using schlieren::testing::expectThrowsWith;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const std::array<int, 3> kDims{4, 3, 2}; // 24 samples; sample 17 is (i, j, k) = (1, 1, 1)

struct Arrays {
  std::vector<double> rho = std::vector<double>(24, 1.2);
  std::vector<double> p = std::vector<double>(24, 101325.0);
  std::vector<double> T = std::vector<double>(24, 300.0);
  std::vector<std::vector<double>> y;
  std::vector<std::string> yNames;
  std::vector<unsigned char> valid;

  GasSamples density() const {
    GasSamples s = common();
    s.density = {"rho", rho.data()};
    return s;
  }
  GasSamples idealGas() const {
    GasSamples s = common();
    s.pressure = {"p", p.data()};
    s.temperature = {"T", T.data()};
    return s;
  }
  GasSamples common() const {
    GasSamples s;
    s.dims = kDims;
    for (std::size_t k = 0; k < y.size(); ++k)
      s.massFractions.push_back({yNames[k], y[k].data()});
    s.valid = valid.empty() ? nullptr : valid.data();
    return s;
  }
  void addSpecies(const std::string& name, double value) {
    yNames.push_back(name);
    y.emplace_back(24, value);
  }
};

} // namespace

TEST(RefractiveIndex, DensityAndIdealGasAgreeWithGladstoneDale) {
  Arrays a;
  const double K = GladstoneDaleMixture::airCoefficient(532e-9);
  const IndexField byDensity = refractiveIndexField(a.density(), {});
  EXPECT_DOUBLE_EQ(byDensity.n[5], 1.0 + 1.2 * K);
  const IndexField byGas = refractiveIndexField(a.idealGas(), {});
  EXPECT_DOUBLE_EQ(byGas.n[5], 1.0 + 101325.0 / (287.05 * 300.0) * K);
  EXPECT_TRUE(byDensity.warning.empty());
}

// A solver's fill values: finite, so they passed every check before.
TEST(RefractiveIndex, FillValuesAreRefusedWithTheirSample) {
  for (double fill : {1e30, 9.97e36}) {
    Arrays a;
    a.rho[17] = fill;
    expectThrowsWith([&] { refractiveIndexField(a.density(), {}); },
                     {"n = ", "index 17", "(i, j, k = 1, 1, 1)", "outside [0.5, 3]", "'rho'",
                      "denser than any matter", "fill value"});
  }
  Arrays cold;
  cold.T[3] = 1e-300;
  expectThrowsWith([&] { refractiveIndexField(cold.idealGas(), {}); },
                   {"temperature at index 3", "'T'", "1e-300", "[0.001, 1e+06] K"});
  Arrays hot;
  hot.p[2] = 1e30;
  expectThrowsWith([&] { refractiveIndexField(hot.idealGas(), {}); },
                   {"n = ", "index 2", "1e+30 Pa in 'p'", "'T'", "fill value"});
}

TEST(RefractiveIndex, NonFiniteAndNegativeSamplesAreNamed) {
  Arrays a;
  a.rho[4] = kNaN;
  expectThrowsWith([&] { refractiveIndexField(a.density(), {}); },
                   {"density at index 4", "'rho'", "nan"});
  a.rho[4] = -HUGE_VAL;
  expectThrowsWith([&] { refractiveIndexField(a.density(), {}); }, {"index 4", "-inf"});
  Arrays p;
  p.p[1] = HUGE_VAL;
  expectThrowsWith([&] { refractiveIndexField(p.idealGas(), {}); },
                   {"pressure at index 1", "'p'", "inf"});
  Arrays y;
  y.addSpecies("Y_N2", 1.0);
  y.y[0][9] = kNaN;
  expectThrowsWith([&] { refractiveIndexField(y.density(), {}); },
                   {"mass fraction at index 9", "'Y_N2'", "nan"});
}

TEST(RefractiveIndex, SettingsAreNamedWithTheirRange) {
  const Arrays a;
  IndexSettings s;
  s.wavelength = kNaN;
  expectThrowsWith([&] { refractiveIndexField(a.density(), s); },
                   {"Wavelength", "nan", "[2e-07, 2e-06] m"});
  s = {};
  s.gladstoneDaleCoefficient = -1e-4;
  expectThrowsWith([&] { refractiveIndexField(a.density(), s); },
                   {"GladstoneDaleCoefficient", "-0.0001", ">= 0"});
  s = {};
  s.gasConstant = 0;
  expectThrowsWith([&] { refractiveIndexField(a.idealGas(), s); }, {"GasConstant", "0", "> 0"});
  s = {};
  s.backgroundPressure = kNaN;
  expectThrowsWith([&] { refractiveIndexField(a.idealGas(), s); },
                   {"BackgroundPressure", "nan", "finite"});
  // 0 still means dry air at the wavelength.
  s = {};
  s.wavelength = 633e-9;
  EXPECT_DOUBLE_EQ(refractiveIndexField(a.density(), s).n[0],
                   1.0 + 1.2 * GladstoneDaleMixture::airCoefficient(633e-9));
}

// An absurd coefficient is caught by the bound on n, and the message blames it.
TEST(RefractiveIndex, HugeCoefficientIsNamed) {
  const Arrays a;
  IndexSettings s;
  s.gladstoneDaleCoefficient = 1e308;
  expectThrowsWith(
      [&] { refractiveIndexField(a.density(), s); },
      {"n = ", "index 0", "GladstoneDaleCoefficient is 1e+308 m^3/kg", "far above any gas"});
  Arrays y;
  y.addSpecies("Y_AsH3", 1.0);
  s = {};
  s.speciesCoefficients = "AsH3 5";
  expectThrowsWith([&] { refractiveIndexField(y.density(), s); },
                   {"n = ", "'Y_AsH3'", "SpeciesCoefficients", "K = 5"});
}

TEST(RefractiveIndex, SameSpeciesTwiceIsRefused) {
  Arrays a;
  a.addSpecies("Y_N2", 0.5);
  a.addSpecies("N2", 0.5);
  expectThrowsWith([&] { refractiveIndexField(a.density(), {}); },
                   {"'Y_N2'", "'N2'", "same species", "counted twice"});
  Arrays w;
  w.addSpecies("water", 0.5);
  w.addSpecies("Y(H2O)", 0.5);
  expectThrowsWith([&] { refractiveIndexField(w.idealGas(), {}); }, {"'water'", "'Y(H2O)'"});
  // A species given twice in SpeciesCoefficients (any case): refused, not the
  // last entry used.
  Arrays y;
  y.addSpecies("Y_AsH3", 1.0);
  IndexSettings s;
  s.speciesCoefficients = "AsH3 2.89e-4 77.945e-3; ash3 3e-4";
  expectThrowsWith(
      [&] { refractiveIndexField(y.density(), s); },
      {"SpeciesCoefficients", "'ash3' is given twice", "'AsH3 2.89e-4 77.945e-3'", "'ash3 3e-4'"});
}

// Round-off undershoots pass as they are; anything beyond the tolerance is named.
TEST(RefractiveIndex, NegativeMassFractions) {
  Arrays a;
  a.addSpecies("Y_N2", 1.0);
  a.addSpecies("Y_H2", 0.0);
  a.y[1][6] = -0.5 * kMassFractionTolerance;
  const IndexField ok = refractiveIndexField(a.density(), {});
  const double kN2 = gladstoneDaleCoefficient("N2", 532e-9),
               kH2 = gladstoneDaleCoefficient("H2", 532e-9);
  EXPECT_DOUBLE_EQ(ok.n[6], 1.0 + 1.2 * (kN2 - 0.5 * kMassFractionTolerance * kH2));
  a.y[1][6] = -0.01;
  expectThrowsWith([&] { refractiveIndexField(a.density(), {}); },
                   {"mass fraction at index 6", "'Y_H2'", "-0.01", "[0, 1]"});
  expectThrowsWith([&] { refractiveIndexField(a.idealGas(), {}); },
                   {"index 6", "'Y_H2'", "-0.01", "[0, 1]"});
  a.y[1][6] = 1.5;
  expectThrowsWith([&] { refractiveIndexField(a.density(), {}); }, {"'Y_H2'", "1.5", "[0, 1]"});
}

// Masked samples are neither read nor checked; they take the valid field's continuation.
TEST(RefractiveIndex, MaskedSamplesAreNotRead) {
  Arrays a;
  a.valid.assign(24, 1);
  a.valid[23] = 0;
  a.rho[23] = 1e30;
  a.T[23] = kNaN;
  const IndexField byDensity = refractiveIndexField(a.density(), {});
  EXPECT_EQ(byDensity.masked, 1u);
  EXPECT_DOUBLE_EQ(byDensity.n[23], byDensity.n[0]);
  EXPECT_EQ(refractiveIndexField(a.idealGas(), {}).masked, 1u);
  a.valid.assign(24, 0);
  expectThrowsWith([&] { refractiveIndexField(a.density(), {}); }, {"none of the 24 samples"});
}
