// Hostile inputs through the core's entry points, generated from fixed seeds:
// fields with NaN, Inf, fill values and negative densities, tiny, huge and
// anisotropic spacings, short axes; configurations with empty, thin or huge
// images, NaN distances and steps, impossible benches; settings that run away
// (deep zooms, thin films, refinement without end, tiny dots, vast ramps,
// fringes finer than the pixels). Every case must end in
// schlieren::InvalidInput, or in a finite image whose power budget closes:
// never another exception, a crash or a hang (ctest's TIMEOUT guards that).
// SCHLIEREN_FUZZ_SEED=k shifts every seed by k, to explore beyond the fixed
// cases ctest runs; SCHLIEREN_FUZZ_VERBOSE=1 prints each case before it runs.
#include "schlieren/imager/Imager.h"
#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/medium/RefractiveIndex.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/modes/Bos.h"
#include "schlieren/modes/Interferometer.h"
#include "schlieren/modes/Schlieren.h"
#include "schlieren/modes/Shadowgraph.h"
#include "schlieren/support/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

using namespace schlieren;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// Small budgets keep each accepted case to milliseconds: the fuzz is after
// outcomes, not throughput.
constexpr double kStepBudget = 2e6;

class Fuzzer {
public:
  explicit Fuzzer(std::uint64_t seed) : rng_(seed + offset()) {}
  static std::uint64_t offset() {
    const char* shift = std::getenv("SCHLIEREN_FUZZ_SEED");
    return shift ? std::strtoull(shift, nullptr, 10) : 0;
  }

  // How hostile the current case is: the share of settings and samples that
  // take a hostile value. Drawn per case, so that some cases carry one fault
  // alone and others several at once.
  double rate = 0.1;
  void nextCase() { rate = pick({0.0, 0.02, 0.05, 0.1, 0.3}); }

  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(rng_) < p; }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  template <class T> T pick(std::initializer_list<T> values) {
    return *(values.begin() + integer(0, int(values.size()) - 1));
  }
  // A sane value most of the time, else one of the hostile ones.
  double sometimes(double sane, std::initializer_list<double> hostile) {
    return chance(rate) ? pick(hostile) : sane;
  }

private:
  std::mt19937_64 rng_;
};

// What a case ended in; any other exception is a failure of the test.
struct Tally {
  int cases = 0, refused = 0, rendered = 0;
  std::map<std::string, int> reasons; // a refusal's first words, counted
  ~Tally() {
    std::cout << "[fuzz] " << cases << " cases: " << refused << " refused (InvalidInput), "
              << rendered << " rendered\n";
    for (const auto& r : reasons)
      std::cout << "[fuzz]   " << r.second << " x " << r.first << "\n";
  }
  template <class F> bool run(const std::string& what, F&& f) {
    if (std::getenv("SCHLIEREN_FUZZ_VERBOSE")) std::cout << what << std::endl;
    try {
      f();
      return true;
    } catch (const InvalidInput& e) {
      ++refused;
      std::string reason =
          std::regex_replace(e.what(), std::regex("[-+0-9.e]*[0-9][-+0-9.e]*"), "#");
      ++reasons[reason.substr(0, 56)];
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": " << typeid(e).name() << ": " << e.what();
    } catch (...) {
      ADD_FAILURE() << what << ": an exception that is not a std::exception";
    }
    return false;
  }
};

void expectSound(const ShadowgraphImage& img, const ShadowgraphConfig& c, const std::string& what) {
  ASSERT_EQ(img.irradiance.size(), std::size_t(c.width) * std::size_t(c.height)) << what;
  for (double e : img.irradiance)
    if (!std::isfinite(e)) {
      ADD_FAILURE() << what << ": irradiance " << e;
      break;
    }
  // Impulse sampling reads the irradiance at pixel centres: what it senses
  // is an estimate, so only the box sampling's budget closes.
  if (c.sampling == Sampling::Impulse) return;
  const PowerBudget& p = img.power;
  const double sum = p.sensed + p.outside + p.blocked + p.lost + p.failed;
  EXPECT_TRUE(std::isfinite(p.source) && p.source > 0) << what << ": source " << p.source;
  EXPECT_LE(std::fabs(sum - p.source), 1e-9 * p.source)
      << what << ": source " << p.source << ", sensed " << p.sensed << ", outside " << p.outside
      << ", blocked " << p.blocked << ", lost " << p.lost << ", failed " << p.failed;
}

UniformGrid hostileGrid(Fuzzer& f, std::ostringstream& log) {
  UniformGrid g;
  g.centering = f.chance(0.3) ? Centering::Cell : Centering::Point;
  const double base = f.pick({1e-3, 1.0, 2e-4});
  for (int a = 0; a < 3; ++a) {
    g.dims[a] = f.chance(f.rate) ? f.integer(0, 3) : f.integer(4, 7);
    // Anisotropic cells, tiny and huge spacings, and impossible ones.
    const double h = f.sometimes(base * f.sometimes(1.0, {1e-4, 1e4}),
                                 {0.0, -1.0, kNaN, kInf, 1e-300, 1e-30, 1e30, 1e300, 1e308});
    (a == 0 ? g.spacing.x : a == 1 ? g.spacing.y : g.spacing.z) = h;
    (a == 0   ? g.origin.x
     : a == 1 ? g.origin.y
              : g.origin.z) = f.sometimes(-0.5 * base * g.dims[a], {1e10, -1e300, kNaN, kInf});
  }
  log << "grid " << g.dims[0] << "x" << g.dims[1] << "x" << g.dims[2] << " h (" << g.spacing.x
      << ", " << g.spacing.y << ", " << g.spacing.z << ") o (" << g.origin.x << ", " << g.origin.y
      << ", " << g.origin.z << ")";
  return g;
}

// Values near `typical` with a smooth bump, a few hostile samples mixed in.
std::vector<double> hostileSamples(Fuzzer& f, std::size_t count, double typical,
                                   std::initializer_list<double> hostile) {
  std::vector<double> v(count);
  const double amplitude = f.pick({0.0, 0.01, 0.3});
  for (std::size_t j = 0; j < count; ++j)
    v[j] = typical * (1.0 + amplitude * std::sin(0.7 * double(j)));
  const int bad = f.chance(2 * f.rate) ? f.integer(1, 3) : 0;
  for (int b = 0; b < bad && count > 0; ++b)
    v[std::size_t(f.integer(0, int(count) - 1))] = f.pick(hostile);
  return v;
}

ShadowgraphConfig hostileConfig(Fuzzer& f, double cell, std::ostringstream& log) {
  ShadowgraphConfig c;
  c.axis = f.chance(f.rate) ? f.pick({-1, 3}) : f.integer(0, 2);
  c.negativeDirection = f.chance(0.5);
  c.width = f.integer(1, 16), c.height = f.integer(1, 16);
  if (f.chance(f.rate)) {
    if (f.chance(0.5))
      c.width = f.pick({0, -3, 70000});
    else
      c.width = 1, c.height = 4000; // thin pixels
  }
  c.beamSubdivision = f.chance(f.rate) ? f.pick({0, 64, 1000}) : f.integer(1, 2);
  c.screenDistance = f.sometimes(f.uniform(-0.2, 0.5), {kNaN, kInf, -1e300, 1e300});
  c.sampling = f.chance(0.2) ? Sampling::Impulse : Sampling::Box;
  c.sourceMap = f.chance(0.5);
  c.trace.stepSize = f.sometimes(cell * f.pick({0.5, 2.0}), {0.0, -1.0, kNaN, kInf, 1e-300, 1e300});
  if (f.chance(0.5)) c.trace.tolerance = f.sometimes(1e-7, {kNaN, -1.0, 1e300});
  if (f.chance(0.1)) c.trace.bfec = true; // with a tolerance: refused
  if (f.chance(0.1)) c.trace.system = RaySystem::OpticalVector;
  if (f.chance(f.rate)) c.window = {kNaN, 0, 1, 1};
  c.execution.threads = f.pick({1, 2});
  c.maxRaySteps = kStepBudget;
  log << " | " << c.width << "x" << c.height << " sub " << c.beamSubdivision << " axis " << c.axis
      << " L " << c.screenDistance << (c.sampling == Sampling::Impulse ? " impulse" : "")
      << " step " << c.trace.stepSize << " tol " << c.trace.tolerance;
  return c;
}

SchlierenSetup hostileBench(Fuzzer& f, std::ostringstream& log) {
  SchlierenSetup b;
  b.lens.model = f.chance(0.3) ? LensModel::Thick : LensModel::Ideal;
  b.lens.focalLength = f.sometimes(f.uniform(0.2, 2.0), {0.0, -1.0, kNaN, 1e300});
  b.lens.distance = f.sometimes(1.0, {0.0, kNaN, -1.0});
  b.lens.aperture = f.sometimes(0.0, {0.01, -1.0, kNaN});
  if (f.chance(f.rate)) b.lens.radius1 = -0.5, b.lens.radius2 = 0.5; // diverging
  b.lens.thickness = f.sometimes(0.01, {0.0, kNaN, 10.0});
  b.lens.glassIndex = f.sometimes(1.5, {1.0, 0.5, kNaN});
  b.cutoff.shape = CutoffShape(f.integer(0, 3));
  b.cutoff.angle = f.sometimes(f.uniform(0, 6.3), {kNaN, kInf});
  b.cutoff.blockedFraction = f.sometimes(f.uniform(0, 1), {-0.1, 1.5, kNaN});
  b.cutoff.outerDiameter = f.sometimes(2e-3, {0.0, -1.0, kNaN});
  b.cutoff.innerDiameter = f.sometimes(1e-3, {3e-3, kNaN});
  b.source.shape = f.chance(0.5) ? SourceShape::Circle : SourceShape::Slit;
  b.source.size = f.sometimes(1e-3, {0.0, -1e-3, kNaN, 1e300});
  b.source.model = f.chance(0.3) ? SourceModel::Sampled : SourceModel::Analytic;
  b.source.samples = f.chance(f.rate) ? f.pick({0, 100000, 1000000}) : f.integer(1, 8);
  log << " | bench " << (b.lens.model == LensModel::Thick ? "thick" : "ideal") << " f2 "
      << b.lens.focalLength << " at " << b.lens.distance << " aperture " << b.lens.aperture << " R "
      << b.lens.radius1 << " " << b.lens.radius2 << " t " << b.lens.thickness << " glass "
      << b.lens.glassIndex << " cutoff " << int(b.cutoff.shape) << " angle " << b.cutoff.angle
      << " " << b.cutoff.blockedFraction << " stops " << b.cutoff.outerDiameter << " "
      << b.cutoff.innerDiameter << " source "
      << (b.source.shape == SourceShape::Circle ? "circle " : "slit ") << b.source.size
      << (b.source.model == SourceModel::Sampled ? " sampled x" : " analytic x")
      << b.source.samples;
  return b;
}

// The samples a hostile grid's dims name, a negative one naming none.
std::size_t samplesNamed(const UniformGrid& g) {
  return std::size_t(std::max(0, g.dims[0])) * std::size_t(std::max(0, g.dims[1])) *
         std::size_t(std::max(0, g.dims[2]));
}

double smallestSpacing(const UniformGrid& g) {
  return std::min({std::fabs(g.spacing.x), std::fabs(g.spacing.y), std::fabs(g.spacing.z)});
}

// `cases` cases from `seed`, each with its own hostility: body(f, tally, log)
// builds and runs one, its log begun with "<label> case <c>".
template <class Body>
void fuzzCases(std::uint64_t seed, int cases, const char* label, Body&& body) {
  Tally tally;
  Fuzzer f(seed);
  for (int c = 0; c < cases; ++c, ++tally.cases) {
    f.nextCase();
    std::ostringstream log;
    log << label << " case " << c;
    body(f, tally, log);
  }
}

// The image render() returns must be sound, unless it refuses the case.
template <class Render>
void expectSoundRender(Tally& tally, const std::string& what, const ShadowgraphConfig& cfg,
                       Render&& render) {
  ShadowgraphImage img;
  if (!tally.run(what, [&] { img = render(); })) return;
  ++tally.rendered;
  expectSound(img, cfg, what);
}

} // namespace

// Solver arrays and settings through the refractive-index computation.
TEST(Fuzz, RefractiveIndexField) {
  const char* names[] = {"Y_N2", "Y_O2", "N2", "Y_H2O", "water", "Y_Xe", "Y_CH4"};
  fuzzCases(20240601, 400, "index", [&](Fuzzer& f, Tally& tally, std::ostringstream& log) {
    GasSamples s;
    s.dims = {f.chance(f.rate) ? 0 : f.integer(1, 6), f.integer(1, 6), f.integer(1, 5)};
    const std::size_t count =
        std::size_t(std::max(0, s.dims[0])) * std::size_t(s.dims[1]) * std::size_t(s.dims[2]);
    const std::vector<double> rho =
        hostileSamples(f, count, 1.2, {kNaN, kInf, -kInf, 1e30, 9.97e36, -0.5, 1e300, 0.0});
    const std::vector<double> p =
        hostileSamples(f, count, 101325, {kNaN, kInf, 1e30, 0.0, -1.0, 1e-300});
    const std::vector<double> T =
        hostileSamples(f, count, 300, {kNaN, 1e-300, 0.0, -5.0, 1e30, 1e-2});
    std::vector<std::vector<double>> y;
    const int species = f.chance(0.5) ? f.integer(1, 3) : 0;
    for (int k = 0; k < species; ++k) {
      y.push_back(hostileSamples(f, count, 1.0 / species, {-1e-7, -0.01, 1.5, kNaN, -1e4, 1e300}));
      s.massFractions.push_back({names[f.integer(0, 6)], y.back().data()});
    }
    if (f.chance(0.5)) {
      s.density = {"rho", rho.data()};
    } else {
      s.pressure = {"p", p.data()};
      s.temperature = {"T", T.data()};
    }
    std::vector<unsigned char> valid(count, 1);
    if (f.chance(0.2)) {
      for (auto& v : valid)
        v = f.chance(0.8);
      s.valid = valid.data();
    }
    IndexSettings settings;
    settings.wavelength = f.sometimes(532e-9, {kNaN, 0.0, 1e-3, 2e-6, -1.0});
    settings.gladstoneDaleCoefficient = f.sometimes(0.0, {-1e-4, kNaN, 1e308, 2.3e-4, 5.0});
    settings.gasConstant = f.sometimes(287.05, {0.0, -1.0, kNaN, kInf});
    settings.backgroundPressure = f.sometimes(0.0, {kNaN, -1e6, 1e5, kInf});
    if (f.chance(f.rate))
      settings.speciesCoefficients = f.pick({"Xe 5e-4 0.131", "Xe abc", "Xe 1e5"});
    IndexField field;
    if (!tally.run(log.str(), [&] { field = refractiveIndexField(s, settings); })) return;
    ++tally.rendered;
    ASSERT_EQ(field.n.size(), count) << log.str();
    for (double n : field.n)
      ASSERT_TRUE(n >= kMinPlausibleIndex && n <= kMaxPlausibleIndex) << log.str() << ": n " << n;
  });
}

// Hostile grids and samples of n through the spline medium and a shadowgraph.
TEST(Fuzz, SplineMediumShadowgraph) {
  fuzzCases(7331, 300, "spline", [](Fuzzer& f, Tally& tally, std::ostringstream& log) {
    log << ": ";
    const UniformGrid g = hostileGrid(f, log);
    const std::vector<double> n =
        hostileSamples(f, samplesNamed(g), 1.0003, {kNaN, kInf, 0.0, -1.0, 1e30, 2.3e33, 1e300});
    const double ambient = f.sometimes(1.0003, {kNaN, 0.0, -1.0, 1e30});
    std::unique_ptr<SplineMedium<float>> m;
    if (!tally.run(log.str(), [&] {
          m = std::make_unique<SplineMedium<float>>(
              g, n.data(), n.size(), ambient,
              f.chance(0.2) ? GradientMethod::GridGradient : GradientMethod::SplineDerivative);
        }))
      return;
    const ShadowgraphConfig cfg = hostileConfig(f, smallestSpacing(g), log);
    expectSoundRender(tally, log.str(), cfg, [&] { return renderShadowgraph(*m, cfg); });
  });
}

// A sane medium (a Gaussian bump on 8^3) through hostile configurations and benches.
TEST(Fuzz, Schlieren) {
  UniformGrid g;
  g.dims = {8, 8, 6};
  g.spacing = {1e-3, 1e-3, 1e-3};
  g.origin = {-3.5e-3, -3.5e-3, -2.5e-3};
  std::vector<double> n(g.sampleCount());
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) {
        const Vec3 p = g.worldFromIndex({double(i), double(j), double(k)});
        n[g.linearIndex(i, j, k)] = 1.0 + 3e-4 * std::exp(-dot(p, p) / 4e-6);
      }
  const SplineMedium<float> m(g, n.data(), n.size(), 1.0);
  fuzzCases(90210, 300, "schlieren", [&](Fuzzer& f, Tally& tally, std::ostringstream& log) {
    log << ": ";
    const ShadowgraphConfig cfg = hostileConfig(f, 1e-3, log);
    const SchlierenSetup bench = hostileBench(f, log);
    expectSoundRender(tally, log.str(), cfg, [&] { return renderSchlieren(m, cfg, bench); });
  });
}

// Curvilinear grids: folded, collapsed, NaN or far-off points, hostile n.
TEST(Fuzz, CurvilinearMedium) {
  fuzzCases(4242, 120, "curvilinear", [](Fuzzer& f, Tally& tally, std::ostringstream& log) {
    log << ": ";
    const std::array<int, 3> dims{f.chance(f.rate) ? 3 : f.integer(4, 6), f.integer(4, 6),
                                  f.integer(4, 5)};
    const double h[3] = {f.sometimes(1e-3, {1e-7, 1e3}), 1e-3, 1e-3};
    const double shear = f.pick({0.0, 0.2, 3.0}), fold = f.chance(f.rate) ? -1.0 : 1.0;
    std::vector<double> points;
    for (int k = 0; k < dims[2]; ++k)
      for (int j = 0; j < dims[1]; ++j)
        for (int i = 0; i < dims[0]; ++i) {
          const double x = i * h[0] * (i > dims[0] / 2 ? fold : 1.0) + shear * j * h[1];
          points.insert(points.end(), {x, j * h[1], k * h[2]});
        }
    const int bad = f.chance(2 * f.rate) ? f.integer(0, int(points.size()) - 1) : -1;
    if (bad >= 0) points[std::size_t(bad)] = f.pick({kNaN, kInf, 1e300, points[0]});
    const std::size_t count = points.size() / 3;
    const std::vector<double> n = hostileSamples(f, count, 1.0003, {kNaN, 0.0, 1e30});
    log << dims[0] << "x" << dims[1] << "x" << dims[2] << " h0 " << h[0] << " shear " << shear
        << " fold " << fold << " bad point " << bad;
    std::unique_ptr<CurvilinearMedium> m;
    if (!tally.run(log.str(), [&] {
          m = std::make_unique<CurvilinearMedium>(dims, points.data(), points.size(), n.data(),
                                                  n.size(), 1.0003);
        }))
      return;
    const ShadowgraphConfig cfg = hostileConfig(f, 1e-3, log);
    expectSoundRender(tally, log.str(), cfg, [&] { return renderShadowgraph(*m, cfg); });
  });
}

// The filter's route: solver arrays, the index field, the medium, the render.
TEST(Fuzz, ArraysToImage) {
  fuzzCases(1999, 200, "end-to-end", [](Fuzzer& f, Tally& tally, std::ostringstream& log) {
    log << ": ";
    const UniformGrid g = hostileGrid(f, log);
    const std::vector<double> rho =
        hostileSamples(f, samplesNamed(g), 1.2, {kNaN, kInf, 1e30, 9.97e36, -0.5});
    GasSamples s;
    s.dims = g.dims;
    s.density = {"rho", rho.data()};
    IndexSettings settings;
    settings.gladstoneDaleCoefficient = f.sometimes(0.0, {-1.0, 1e308, kNaN});
    IndexField field;
    std::unique_ptr<SplineMedium<float>> m;
    if (!tally.run(log.str(), [&] {
          field = refractiveIndexField(s, settings);
          m = std::make_unique<SplineMedium<float>>(g, field.n.data(), field.n.size(),
                                                    field.n.front());
        }))
      return;
    const ShadowgraphConfig cfg = hostileConfig(f, smallestSpacing(g), log);
    expectSoundRender(tally, log.str(), cfg, [&] { return renderShadowgraph(*m, cfg); });
  });
}

// Settings that can run away: a deep ImageWindow over light from the whole
// projection, thin films, a refinement tolerance nothing meets up to 12
// levels, tiny BOS dots, vast graded ramps, fringes finer than the pixels.
// Each must be refused up front or render within its budget, counted in
// rays: no ray beyond the step budget's share (every ray costs at least its
// launch).
TEST(Fuzz, RunawaySettings) {
  UniformGrid g;
  g.dims = {8, 8, 6};
  g.spacing = {1e-3, 1e-3, 1e-3};
  g.origin = {-3.5e-3, -3.5e-3, -2.5e-3};
  std::vector<double> n(g.sampleCount());
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) {
        const Vec3 p = g.worldFromIndex({double(i), double(j), double(k)});
        n[g.linearIndex(i, j, k)] = 1.0 + 3e-3 * std::exp(-dot(p, p) / 4e-6);
      }
  const SplineMedium<float> m(g, n.data(), n.size(), 1.0);
  fuzzCases(2611, 200, "runaway", [&](Fuzzer& f, Tally& tally, std::ostringstream& log) {
    ShadowgraphConfig c;
    c.width = f.integer(1, 12);
    c.height = f.integer(1, 12);
    if (f.chance(0.2)) (f.chance(0.5) ? c.width : c.height) = f.pick({200, 1000, 4000});
    c.trace.stepSize = 1e-3;
    c.sourceMap = f.chance(0.5);
    c.maxRaySteps = kStepBudget;
    c.beamSubdivision = f.pick({1, 2, 4, 16});
    if (f.chance(0.3)) {
      const double w = f.pick({1e-7, 1e-5, 1e-4, 1e-3});
      c.window = {-0.5 * w, -0.5 * w, 0.5 * w, 0.5 * w};
      c.maxDisplacement = f.pick({kNaN, kInf});
    } else if (f.chance(0.1)) {
      c.window = {-1e300, -1e300, 1e300, 1e300};
    }
    if (f.chance(0.5)) {
      c.refinement.mode = BeamRefinementMode::Adaptive;
      c.refinement.tolerance = f.pick({1e-12, 1e-6, 1e-3, 0.03});
      c.refinement.maxLevels = f.integer(0, 12);
    }
    const int mode = f.integer(0, 3);
    log << ": mode " << mode << " " << c.width << "x" << c.height << " sub " << c.beamSubdivision
        << " window " << c.window[2] - c.window[0] << " refine "
        << (c.refinement.mode == BeamRefinementMode::Adaptive ? c.refinement.tolerance : 0.0) << "/"
        << c.refinement.maxLevels;
    ShadowgraphImage img;
    int directions = 1;
    const bool done = tally.run(log.str(), [&] {
      if (mode == 0) {
        img = renderShadowgraph(m, c);
      } else if (mode == 1) {
        SchlierenSetup b;
        b.cutoff.shape = CutoffShape::GradedFilter;
        b.cutoff.gradedWidth = f.pick({1e-4, 1e-3, 1e3, 1e9, 1e300});
        b.source.model = f.chance(0.5) ? SourceModel::Sampled : SourceModel::Analytic;
        b.source.samples = f.integer(1, 8);
        directions = b.source.model == SourceModel::Sampled ? b.source.samples : 1;
        log << " graded " << b.cutoff.gradedWidth;
        img = renderSchlieren(m, c, b);
      } else if (mode == 2) {
        BosSetup b;
        b.backgroundDistance = f.pick({0.5, 1e3, 1e300});
        b.pattern.dotSize = f.pick({0.0, 1e-4, 1.3e-6, 1e-8, 1e-300});
        log << " bos " << b.backgroundDistance << " dots " << b.pattern.dotSize;
        img = renderBos(m, c, b);
      } else {
        InterferometerSetup s;
        s.tilt = {f.pick({0.0, 1e-3, 0.09}), 0.0};
        log << " tilt " << s.tilt[0];
        img = renderInterferogram(m, c, s);
      }
    });
    if (!done) return;
    ++tally.rendered;
    expectSound(img, c, log.str());
    EXPECT_LE(double(img.tracedRays), c.maxRaySteps / RenderWork::kLaunchSteps * directions)
        << log.str() << ": rays within the step budget";
  });
}
