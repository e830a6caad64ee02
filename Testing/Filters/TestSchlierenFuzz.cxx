// Hostile inputs and settings through vtkSchlierenImageFilter, generated from
// fixed seeds: fill values, NaN and Inf samples, negative densities, degenerate
// and anisotropic grids, far-away coordinates, wrong arrays, and every
// property set to NaN, Inf, zero, negative or absurd values. Each case must end
// either in an error with both outputs empty, or in a finite film whose power
// budget closes; the input is never modified. ctest's TIMEOUT is the hang guard.
// Broken BackgroundImage files (a whole PNG truncated, its bytes flipped, its
// chunk lengths spoilt) and settings that run away (refinement without end,
// tiny dots, a window of 1e300 m, vast graded ramps) go through the same judge.
#include "FilterTestSupport.h"

#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace schlierentest;

// A 4 GB per-process budget (unless one is set), as a batch system's limit:
// cases beyond it must be refused by the memory check, one of the outcomes
// judged here, instead of rendering 13 GB beside the suite's other tests (one
// seed took 144 s and 13 GB without it, 24 s and 0.26 GB with it).
const bool kBudgetSet = setenv("SCHLIEREN_MEMORY_BUDGET", "4000000000", /*overwrite=*/0) == 0;

const double kNaN = std::nan("");
const double kInf = HUGE_VAL;

// Values a careless user or a solver's output might hold.
const double kHostile[] = {kNaN, kInf, -kInf, 0.0, -1.0, 1e-300, 1e30, 9.97e36, 1e308, -1e-3};

struct Case {
  std::string what; // for messages
  vtkSmartPointer<vtkImageData> input;
  vtkSmartPointer<vtkSchlierenImageFilter> filter;
};

std::string Str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

class Generator {
public:
  explicit Generator(unsigned seed) : Random(seed) {}

  int Int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(this->Random); }
  double Uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(this->Random);
  }
  bool Chance(double p) { return this->Uniform(0, 1) < p; }
  double Hostile() { return kHostile[this->Int(0, int(std::size(kHostile)) - 1)]; }
  // A plausible value most of the time, a hostile one otherwise.
  double Maybe(double good) { return this->Chance(0.8) ? good : this->Hostile(); }

  vtkSmartPointer<vtkImageData> Volume(std::string& what) {
    auto image = vtkSmartPointer<vtkImageData>::New();
    int n[3];
    double h[3];
    for (int a = 0; a < 3; ++a) {
      n[a] = this->Chance(0.05) ? this->Int(1, 3) : this->Int(4, 10);
      h[a] = this->Chance(0.05) ? this->Hostile() : 1e-3 * this->Uniform(0.5, 2.0);
    }
    if (this->Chance(0.1)) {
      // Cells 1e-2 x 1 x 1. Steps follow the smallest spacing, so a ray
      // crossing 1e-4 x 1 x 1 cells takes 1e5 steps: a valid render of
      // minutes within the step budget, too slow for 60 cases.
      h[this->Int(0, 2)] = 1e-5;
      what += " anisotropic";
    }
    const double far = this->Chance(0.1) ? 1e10 : 0.0;
    image->SetExtent(0, n[0] - 1, 0, n[1] - 1, 0, n[2] - 1);
    image->SetSpacing(h);
    image->SetOrigin(far, -far, far);
    vtkNew<vtkDoubleArray> rho;
    rho->SetName("rho");
    rho->SetNumberOfTuples(image->GetNumberOfPoints());
    for (vtkIdType i = 0; i < rho->GetNumberOfTuples(); ++i) {
      rho->SetValue(i, 1.2 + 0.3 * std::sin(0.7 * double(i)));
    }
    const int spoilt = this->Chance(0.3) ? this->Int(1, 3) : 0;
    for (int k = 0; k < spoilt; ++k) {
      rho->SetValue(this->Int(0, int(rho->GetNumberOfTuples()) - 1), this->Hostile());
    }
    image->GetPointData()->AddArray(rho);
    what += " volume " + std::to_string(n[0]) + "x" + std::to_string(n[1]) + "x" +
            std::to_string(n[2]) + ", spacing " + Str(h[0]) + " " + Str(h[1]) + " " + Str(h[2]) +
            ", " + std::to_string(spoilt) + " spoilt samples";
    return image;
  }

  void Settings(vtkSchlierenImageFilter* f, std::string& what) {
    using F = vtkSchlierenImageFilter;
    // Name is the log's name and the filter's Set name at once.
#define SCHLIEREN_SETTER(Name) std::make_pair(#Name, [f](auto v) { f->Set##Name(v); })
    const std::vector<std::pair<const char*, std::function<void(double)>>> doubles = {
        SCHLIEREN_SETTER(Wavelength),
        SCHLIEREN_SETTER(GladstoneDaleCoefficient),
        SCHLIEREN_SETTER(ScreenDistance),
        SCHLIEREN_SETTER(LengthScale),
        SCHLIEREN_SETTER(StepSize),
        SCHLIEREN_SETTER(FocalLength),
        SCHLIEREN_SETTER(KnifeEdgeAngle),
        SCHLIEREN_SETTER(Cutoff),
        SCHLIEREN_SETTER(StopDiameter),
        SCHLIEREN_SETTER(SourceSize),
        SCHLIEREN_SETTER(LensDistance),
        SCHLIEREN_SETTER(LensThickness),
        SCHLIEREN_SETTER(GlassIndex),
        SCHLIEREN_SETTER(LensAperture),
        SCHLIEREN_SETTER(GradedWidth),
        SCHLIEREN_SETTER(ColourWheelRadius),
        {"ReferenceTilt", [f](double v) { f->SetReferenceTilt(v, 0); }},
        SCHLIEREN_SETTER(BackgroundDistance),
        SCHLIEREN_SETTER(DotSize),
        SCHLIEREN_SETTER(DotDensity),
    };
    const std::vector<std::pair<const char*, std::function<void(int)>>> ints = {
        SCHLIEREN_SETTER(Mode),          SCHLIEREN_SETTER(ViewAxis),
        SCHLIEREN_SETTER(Accuracy),      SCHLIEREN_SETTER(BeamSubdivision),
        SCHLIEREN_SETTER(SourceSamples), SCHLIEREN_SETTER(CutoffShape),
        SCHLIEREN_SETTER(SourceModel),   SCHLIEREN_SETTER(LensModel),
        SCHLIEREN_SETTER(Upsampling),    SCHLIEREN_SETTER(Gradient),
        SCHLIEREN_SETTER(PatternSeed),
    };
#undef SCHLIEREN_SETTER
    f->SetImageResolution(this->Int(1, 16), this->Int(1, 16));
    if (this->Chance(0.05)) {
      f->SetImageResolution(1, 4000);
    }
    f->SetViewAxis(this->Int(0, 5));
    f->SetAccuracy(this->Chance(0.5) ? F::DRAFT : F::CUSTOM);
    f->SetMode(this->Chance(0.5) ? F::SHADOWGRAPH : F::SCHLIEREN);
    f->SetScreenDistance(this->Uniform(-0.2, 0.2));
    const int spoilt = this->Int(0, 2);
    for (int k = 0; k < spoilt; ++k) {
      if (this->Chance(0.6)) {
        const auto& [name, set] = doubles[std::size_t(this->Int(0, int(doubles.size()) - 1))];
        const double v = this->Hostile();
        set(v);
        what += std::string(", ") + name + " = " + Str(v);
      } else {
        const auto& [name, set] = ints[std::size_t(this->Int(0, int(ints.size()) - 1))];
        const int v = this->Chance(0.5) ? this->Int(-3, 12) : this->Int(-1000000, 1000000);
        set(v);
        what += std::string(", ") + name + " = " + std::to_string(v);
      }
    }
  }

private:
  std::mt19937 Random;
};

bool Empty(vtkImageData* image) {
  return image->GetNumberOfPoints() == 0 && image->GetPointData()->GetNumberOfArrays() == 0;
}

double Checksum(vtkDataArray* a) {
  double sum = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) {
    const double v = a->GetTuple1(i);
    sum += std::isnan(v) ? 0.5 : std::isinf(v) ? 0.25 : v * double(i % 7 + 1);
  }
  return sum;
}

// Error with empty outputs, or a finite film whose power budget closes.
void Judge(const Case& c, int& errors, int& images) {
  vtkDataArray* rho = c.input->GetPointData()->GetArray("rho");
  const double before = Checksum(rho);
  const vtkMTimeType mtime = rho->GetMTime();
  const UpdateErrors reported = UpdateCollectingErrors(c.filter);
  EXPECT_TRUE(Checksum(rho) == before && rho->GetMTime() == mtime) << c.what + ": input unmodified";
  vtkImageData* film = c.filter->GetOutput(0);
  vtkImageData* map = c.filter->GetOutput(1);
  if (!reported.Filter.empty()) {
    ++errors;
    EXPECT_TRUE(Empty(film) && Empty(map)) << c.what + ": outputs empty after an error";
    return;
  }
  ++images;
  vtkFloatArray* irradiance = Irradiance(film);
  EXPECT_TRUE(irradiance != nullptr) << c.what + ": a film without an error";
  if (!irradiance) {
    return;
  }
  bool finite = true;
  for (vtkIdType i = 0; i < irradiance->GetNumberOfTuples(); ++i) {
    finite = finite && std::isfinite(irradiance->GetValue(i));
  }
  EXPECT_TRUE(finite) << c.what + ": finite irradiance";
  vtkDataArray* power = film->GetFieldData()->GetArray("PowerBudget");
  EXPECT_TRUE(power && power->GetNumberOfComponents() == 6) << c.what + ": power budget";
  if (power) {
    double parts = 0;
    for (int k = 1; k < 6; ++k) {
      parts += power->GetComponent(0, k);
    }
    const double source = power->GetComponent(0, 0);
    EXPECT_TRUE(std::isfinite(source) && source > 0 && std::fabs(parts - source) <= 1e-6 * source)
        << c.what + ": the power budget closes (" + Str(parts) + " of " + Str(source) + ")";
  }
}

} // namespace

// 60 generated cases for each seed.
class FilterFuzz : public ::testing::TestWithParam<unsigned> {};

TEST_P(FilterFuzz, RefusesOrRendersASoundFilm) {
  const unsigned seed = GetParam();
  const int count = 60;
  Generator g(seed);
  int errors = 0, images = 0;
  for (int k = 0; k < count; ++k) {
    Case c;
    c.what = "seed " + std::to_string(seed) + " case " + std::to_string(k) + ":";
    c.input = g.Volume(c.what);
    c.filter = vtkSmartPointer<vtkSchlierenImageFilter>::New();
    c.filter->SetInputData(c.input);
    // Mostly the right array; sometimes a missing one.
    c.filter->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS,
                                     g.Chance(0.95) ? "rho" : "density");
    g.Settings(c.filter, c.what);
    std::cout << c.what << "\n" << std::flush;
    Judge(c, errors, images);
  }
  std::cout << "seed " << seed << ": " << count << " cases, " << errors << " refused, " << images
            << " rendered\n";
}

INSTANTIATE_TEST_SUITE_P(Seeds, FilterFuzz, ::testing::Values(1u, 2u, 3u, 4u),
                         [](const ::testing::TestParamInfo<unsigned>& seed) {
                           return "Seed" + std::to_string(seed.param);
                         });

namespace {

// A whole 24 x 16 grey PNG, as bytes.
std::vector<char> WholePng(const std::string& file) {
  vtkNew<vtkImageData> grey;
  grey->SetDimensions(24, 16, 1);
  grey->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* pixels = static_cast<unsigned char*>(grey->GetScalarPointer());
  for (int k = 0; k < 24 * 16; ++k) {
    pixels[k] = static_cast<unsigned char>((k * 53) % 241);
  }
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(file.c_str());
  writer->SetInputData(grey);
  writer->Write();
  std::ifstream in(file, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

} // namespace

// Broken backgrounds and runaway settings, from a fixed seed: each case ends in
// an error with empty outputs or a sound film, and the process survives.
TEST(FilterFuzz, BrokenBackgroundsAndRunawaySettings) {
  std::mt19937 random(2611);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random); };
  const std::string folder = SCHLIEREN_TEST_TEMP;
  const std::vector<char> png = WholePng(folder + "/fuzz_whole.png");
  ASSERT_GT(png.size(), 60u);
  int errors = 0, images = 0;
  for (int k = 0; k < 40; ++k) {
    Case c;
    c.what = "broken case " + std::to_string(k) + ":";
    Generator g(unsigned(100 + k));
    c.input = g.Volume(c.what);
    c.filter = vtkSmartPointer<vtkSchlierenImageFilter>::New();
    c.filter->SetInputData(c.input);
    c.filter->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "rho");
    c.filter->SetImageResolution(pick(1, 12), pick(1, 12));
    c.filter->SetAccuracyToDraft();
    const int kind = pick(0, 5);
    if (kind <= 2) {
      // A spoilt copy of the whole file: cut short, bytes flipped, or a
      // chunk length changed; a quarter of them left whole.
      std::vector<char> bytes = png;
      const int how = pick(0, 3);
      if (how == 0) {
        bytes.resize(std::size_t(pick(0, int(png.size()) - 1)));
      } else if (how == 1) {
        for (int f = pick(1, 8); f > 0; --f) {
          bytes[std::size_t(pick(8, int(png.size()) - 1))] ^= char(1 << pick(0, 7));
        }
      } else if (how == 2) {
        bytes[std::size_t(pick(8, 40))] = char(pick(0, 255));
      }
      const std::string file = folder + "/fuzz_" + std::to_string(k) + ".png";
      std::ofstream(file, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
      c.filter->SetModeToBackgroundOrientedSchlieren();
      c.filter->SetBackgroundImage(file.c_str());
      c.what += " PNG spoilt by " + std::to_string(how);
    } else if (kind == 3) {
      c.filter->SetAccuracyToCustom();
      c.filter->SetBeamRefinementToAdaptive();
      c.filter->SetRefinementTolerance(1e-12);
      c.filter->SetMaxRefinementLevels(pick(10, 12));
      c.what += " refinement to 1e-12 over 10 .. 12 levels";
    } else if (kind == 4) {
      c.filter->SetModeToBackgroundOrientedSchlieren();
      c.filter->SetDotSize(1.3e-6);
      c.filter->SetImageWindow(-1e300, -1e300, 1e300, 1e300);
      if (pick(0, 1) == 0) {
        c.filter->SetImageWindow(0, 0, 0, 0);
      }
      c.what += " dots of 1.3e-6 m";
    } else {
      c.filter->SetModeToSchlieren();
      c.filter->SetCutoffShapeToGradedFilter();
      c.filter->SetGradedWidth(1e9);
      c.filter->SetSourceModel(pick(0, 1));
      c.what += " graded ramp of 1e9 m";
    }
    std::cout << c.what << "\n" << std::flush;
    Judge(c, errors, images);
  }
  std::cout << "broken: 40 cases, " << errors << " refused, " << images << " rendered\n";
  EXPECT_GT(errors, 10);
  EXPECT_GT(images, 5);
}
