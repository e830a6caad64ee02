// The filter's camera: ImageWindow (a zoom that reproduces the full film's
// pixels, in dataset units, for any view axis), the Camera sensor's Counts
// (type, scalars, statistics, the same for any thread count and seed-
// dependent), a 16-bit PNG round trip of the counts in the x-y plane, the fill
// factor, and every bad camera setting refused. The PNG goes to
// SCHLIEREN_TEST_TEMP, a folder CMake names.
#include "FilterTestSupport.h"

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGReader.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"

#include <tbb/global_control.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>

using namespace schlierentest;

namespace {

// A Gaussian density bump (D = 2 kg/m^3, s = 5 mm) off-centre in a 40 mm cube
// of 48^3 points given in millimetres and centred at (100, -50, 20) mm, so
// that ImageWindow's dataset units, LengthScale and the centre all matter.
const double kCentre[3] = {100, -50, 20};
vtkSmartPointer<vtkImageData> Volume(double density = 2.0) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  const int n = 48;
  const double h = 40.0 / (n - 1);
  image->SetDimensions(n, n, n);
  image->SetSpacing(h, h, h);
  image->SetOrigin(kCentre[0] - 20, kCentre[1] - 20, kCentre[2] - 20);
  vtkNew<vtkFloatArray> rho;
  rho->SetName("rho");
  rho->SetNumberOfTuples(vtkIdType(n) * n * n);
  Bump bump;
  bump.D = density;
  for (vtkIdType id = 0; id < rho->GetNumberOfTuples(); ++id) {
    double p[3];
    image->GetPoint(id, p);
    double r2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = (p[a] - kCentre[a] - (a == 0 ? 4.0 : 0.0)) * 1e-3;
      r2 += d * d;
    }
    rho->SetValue(id, static_cast<float>(bump.Rho0 + bump.Excess(r2)));
  }
  image->GetPointData()->AddArray(rho);
  return image;
}

vtkSmartPointer<vtkSchlierenImageFilter> Filter(vtkImageData* input, int view, int w, int h) {
  auto f = vtkSmartPointer<vtkSchlierenImageFilter>::New();
  f->SetInputData(input);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "rho");
  f->SetModeToShadowgraph();
  f->SetLengthScale(1e-3);
  f->SetViewAxis(view);
  f->SetImageResolution(w, h);
  f->SetScreenDistance(2.5);
  f->SetGladstoneDaleCoefficient(2.3e-4);
  f->SetAccuracyToDraft();
  return f;
}

// A 24 x 20 pixel window of a 96 x 80 film, starting at pixel (i0, j0): its
// pixels must be the full film's, where it must place them. At 2.5 m the bump
// bends light by up to 4 pixels.
void CompareWindow(int view, int i0, int j0, const std::string& label) {
  vtkSmartPointer<vtkImageData> input = Volume();
  auto full = Filter(input, view, 96, 80);
  full->SetAccuracyToStandard();
  full->Update();
  vtkImageData* a = full->GetOutput(0);
  const int axis = view / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double du = a->GetSpacing()[u], dv = a->GetSpacing()[v];
  const double u0 = a->GetOrigin()[u] - 0.5 * du + i0 * du,
               v0 = a->GetOrigin()[v] - 0.5 * dv + j0 * dv;
  auto part = Filter(input, view, 24, 20);
  part->SetAccuracyToStandard();
  part->SetImageWindow(u0, v0, u0 + 24 * du, v0 + 20 * dv);
  part->Update();
  vtkImageData* b = part->GetOutput(0);
  EXPECT_TRUE(b->GetNumberOfPoints() == 480) << label + ": 24 x 20 pixels";
  double worst = 0, placement = 0, brightest = 0;
  for (vtkIdType id = 0; id < b->GetNumberOfPoints(); ++id) {
    double p[3];
    b->GetPoint(id, p);
    const vtkIdType match = a->FindPoint(p);
    double q[3];
    a->GetPoint(match, q);
    placement = std::max({placement, std::fabs(p[u] - q[u]), std::fabs(p[v] - q[v])});
    const double x = Irradiance(b)->GetValue(id), y = Irradiance(a)->GetValue(match);
    worst = std::max(worst, std::fabs(x - y) / y);
    brightest = std::max(brightest, std::fabs(y - 1));
  }
  std::cout << label << ": window pixels against the full film's: largest difference " << worst
            << " (the film departs from 1 by up to " << brightest << "), placement within "
            << placement << " mm\n";
  EXPECT_TRUE(placement < 1e-9 * du) << label + ": the window's pixels sit on the full film's";
  EXPECT_TRUE(brightest > 0.05) << label + ": the window sees the bump's light";
  EXPECT_TRUE(worst < 2e-3) << label + ": the window reproduces the full film's pixels";
}

void Window() {
  // Beside the bump (its light bent into the window from outside) and on it.
  CompareWindow(vtkSchlierenImageFilter::PLUS_Z, 62, 30, "+Z beside");
  CompareWindow(vtkSchlierenImageFilter::PLUS_Z, 46, 30, "+Z over");
}

void WindowViews() {
  CompareWindow(vtkSchlierenImageFilter::MINUS_X, 40, 40, "-X");
  CompareWindow(vtkSchlierenImageFilter::PLUS_Y, 20, 56, "+Y");
}

template <class ArrayT> ArrayT* Counts(vtkImageData* film) {
  return ArrayT::SafeDownCast(film->GetPointData()->GetArray("Counts"));
}

void Counts() {
  vtkSmartPointer<vtkImageData> input = Volume();
  auto f = Filter(input, vtkSchlierenImageFilter::PLUS_Z, 48, 40);
  f->SetSensorToCamera();
  f->SetReadNoise(5);
  std::vector<unsigned short> runs[3];
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    f->Modified();
    f->Update();
    vtkImageData* film = f->GetOutput(0);
    auto* counts = Counts<vtkUnsignedShortArray>(film);
    EXPECT_TRUE(counts != nullptr) << "12 bits: unsigned short Counts";
    if (!counts) {
      return;
    }
    EXPECT_TRUE(film->GetPointData()->GetScalars() == counts) << "Counts are the active scalars";
    EXPECT_TRUE(Irradiance(film) != nullptr) << "Irradiance beside the counts";
    runs[threads].assign(counts->GetPointer(0),
                         counts->GetPointer(0) + counts->GetNumberOfTuples());
  }
  EXPECT_TRUE(runs[1] == runs[2]) << "the same counts on 1 and 2 threads";
  // Counts against 0.5 x 4095 x I, with shot and read noise of variance
  // gain^2 (10000 I + 25) and rounding's 1/12 (gain = 4095 / 20000 counts per
  // electron), wherever the film is below saturation.
  vtkImageData* film = f->GetOutput(0);
  const double gain = 4095.0 / 20000.0;
  double residual = 0, variance = 0;
  int n = 0;
  for (vtkIdType id = 0; id < film->GetNumberOfPoints(); ++id) {
    const double I = Irradiance(film)->GetValue(id);
    if (I < 1.8) {
      residual += runs[1][std::size_t(id)] - 2047.5 * I;
      variance += gain * gain * (10000 * I + 25) + 1.0 / 12;
      ++n;
    }
  }
  const double z = residual / std::sqrt(variance);
  std::cout << n << " pixels below saturation: counts - 2047.5 I average " << residual / n << " ("
            << z << " standard errors)\n";
  EXPECT_TRUE(n > 1000 && std::fabs(z) < 5) << "counts follow 0.5 x 4095 x irradiance";
  f->SetNoiseSeed(7);
  f->Update();
  auto* other = Counts<vtkUnsignedShortArray>(f->GetOutput(0));
  int differ = 0;
  for (vtkIdType id = 0; other && id < other->GetNumberOfTuples(); ++id) {
    differ += other->GetValue(id) != runs[1][std::size_t(id)];
  }
  EXPECT_TRUE(differ > 1700) << "another seed, other counts (" + std::to_string(differ) +
                                    " of 1920 differ)";
  f->SetBitDepth(8);
  f->Update();
  auto* bytes = Counts<vtkUnsignedCharArray>(f->GetOutput(0));
  EXPECT_TRUE(bytes != nullptr && bytes->GetRange()[1] <= 255) << "8 bits: unsigned char Counts";
  f->SetSensorToIrradiance();
  f->Update();
  vtkDataArray* scalars = f->GetOutput(0)->GetPointData()->GetScalars();
  EXPECT_TRUE(f->GetOutput(0)->GetPointData()->GetArray("Counts") == nullptr &&
              Irradiance(f->GetOutput(0)) != nullptr && scalars &&
              std::string(scalars->GetName()) == "Grey8")
      << "the irradiance sensor: no Counts, Irradiance beside Grey8, the scalars";
}

// The counts of a +Y view, in the x-y plane, through vtkPNGWriter's 16 bits and back.
void PngRoundTrip(const std::string& dir) {
  vtkSmartPointer<vtkImageData> input = Volume();
  auto f = Filter(input, vtkSchlierenImageFilter::PLUS_Y, 48, 40);
  f->SetSensorToCamera();
  f->SetBitDepth(16);
  f->SetGamma(0.8);
  f->SetFilmPlaneToXYPlane();
  f->Update();
  vtkImageData* film = f->GetOutput(0);
  int dims[3];
  film->GetDimensions(dims);
  EXPECT_TRUE(dims[0] == 48 && dims[1] == 40 && dims[2] == 1) << "XY Plane: 48 x 40 x 1";
  EXPECT_TRUE(film->GetOrigin()[2] == 0) << "XY Plane: at z = 0";
  // The same pixels as on the focus plane, u along x.
  auto g = Filter(input, vtkSchlierenImageFilter::PLUS_Y, 48, 40);
  g->Update();
  vtkImageData* placed = g->GetOutput(0);
  bool same = true;
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 48; ++i) {
      // +Y: u = z (VTK's slowest axis), v = x.
      same = same && Irradiance(film)->GetValue(j * 48 + i) ==
                         Irradiance(placed)->GetValue(vtkIdType(i) * 40 + j);
    }
  }
  EXPECT_TRUE(same) << "XY Plane holds the focus plane's pixels, u along x and v along y";
  EXPECT_TRUE(Near(film->GetOrigin()[0], placed->GetOrigin()[2], 1e-12) &&
              Near(film->GetOrigin()[1], placed->GetOrigin()[0], 1e-12))
      << "XY Plane keeps the u and v coordinates";
  const std::string path = dir + "/counts16.png";
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(film);
  writer->Write();
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* back = reader->GetOutput();
  auto* read = vtkUnsignedShortArray::SafeDownCast(back->GetPointData()->GetScalars());
  auto* counts = Counts<vtkUnsignedShortArray>(film);
  EXPECT_TRUE(read && counts && read->GetNumberOfTuples() == counts->GetNumberOfTuples())
      << "the PNG reads back as 16-bit values, one per pixel";
  int mismatches = 0;
  for (vtkIdType id = 0; read && counts && id < counts->GetNumberOfTuples(); ++id) {
    mismatches += read->GetValue(id) != counts->GetValue(id);
  }
  std::cout << "16-bit PNG: counts " << counts->GetRange()[0] << " .. " << counts->GetRange()[1]
            << ", " << mismatches << " mismatches after the round trip\n";
  EXPECT_TRUE(mismatches == 0 && counts->GetRange()[1] > 255) << "16-bit PNG round trip, exact";
}

void FillFactor() {
  // Uniform gas: every pixel's sensitive square sees undisturbed light.
  vtkSmartPointer<vtkImageData> input = Volume(0.0);
  auto f = Filter(input, vtkSchlierenImageFilter::PLUS_Z, 24, 20);
  f->SetSensorToCamera();
  f->SetFillFactor(0.3);
  f->SetShotNoise(false);
  f->SetBackgroundLevel(0.6); // 2457 counts
  f->Update();
  vtkImageData* film = f->GetOutput(0);
  auto* counts = Counts<vtkUnsignedShortArray>(film);
  const double* range = Irradiance(film)->GetRange();
  std::cout << "fill factor 0.3 on uniform light: irradiance " << range[0] << " .. " << range[1]
            << ", counts " << (counts ? counts->GetRange()[0] : -1) << " .. "
            << (counts ? counts->GetRange()[1] : -1) << "\n";
  EXPECT_TRUE(counts && Near(range[0], 1, 1e-6) && Near(range[1], 1, 1e-6) &&
              counts->GetRange()[0] == 2457 && counts->GetRange()[1] == 2457)
      << "fill factor 0.3: irradiance 1 and 2457 counts everywhere";
}

void BadSettings() {
  struct Case {
    const char* property;
    const char* value;
    std::function<void(vtkSchlierenImageFilter*)> set;
  };
  const Case cases[] = {
      {"BitDepth", "7", [](vtkSchlierenImageFilter* f) { f->SetBitDepth(7); }},
      {"BitDepth", "9", [](vtkSchlierenImageFilter* f) { f->SetBitDepth(9); }},
      {"FullWellCapacity", "-1", [](vtkSchlierenImageFilter* f) { f->SetFullWellCapacity(-1); }},
      {"BackgroundLevel", "1.5", [](vtkSchlierenImageFilter* f) { f->SetBackgroundLevel(1.5); }},
      {"FillFactor", "0", [](vtkSchlierenImageFilter* f) { f->SetFillFactor(0); }},
      {"Gamma", "0", [](vtkSchlierenImageFilter* f) { f->SetGamma(0); }},
      {"ReadNoise", "-3", [](vtkSchlierenImageFilter* f) { f->SetReadNoise(-3); }},
      {"Sensor", "4", [](vtkSchlierenImageFilter* f) { f->SetSensor(4); }},
      {"FilmPlane", "3", [](vtkSchlierenImageFilter* f) { f->SetFilmPlane(3); }},
      {"ImageWindow", "90 -60 80 -40",
       [](vtkSchlierenImageFilter* f) { f->SetImageWindow(90, -60, 80, -40); }},
      {"ImageWindow", "inf",
       [](vtkSchlierenImageFilter* f) { f->SetImageWindow(0, 0, HUGE_VAL, 1); }},
  };
  for (const Case& c : cases) {
    vtkSmartPointer<vtkImageData> input = Volume();
    auto f = Filter(input, vtkSchlierenImageFilter::PLUS_Z, 8, 8);
    f->SetSensorToCamera();
    c.set(f);
    SCOPED_TRACE(std::string("bad ") + c.property + " = " + c.value);
    ExpectRefused(f, {c.property, c.value}, input->GetPointData()->GetArray("rho"));
  }
  // The irradiance sensor does not look at the camera's settings.
  vtkSmartPointer<vtkImageData> input = Volume();
  auto f = Filter(input, vtkSchlierenImageFilter::PLUS_Z, 8, 8);
  f->SetBitDepth(7);
  f->Update();
  EXPECT_TRUE(f->GetOutput(0)->GetNumberOfPoints() == 64)
      << "Irradiance sensor: BitDepth not checked";
  // PrintSelf names every new setting, with its value.
  f->SetImageWindow(90, -60, 110, -40);
  std::ostringstream os;
  f->Print(os);
  for (const char* field :
       {"ImageWindow: 90 -60 110 -40", "FilmPlane: Focus Plane", "Sensor: Irradiance",
        "BitDepth: 7", "FullWellCapacity: 20000", "BackgroundLevel: 0.5", "Gamma: 1",
        "ReadNoise: 0", "ShotNoise: On", "NoiseSeed: 0", "FillFactor: 1"}) {
    EXPECT_TRUE(os.str().find(field) != std::string::npos)
        << std::string("PrintSelf shows ") + field;
  }
}

} // namespace

TEST(FilterCamera, WindowReproducesTheFullFilmsPixels) {
  Window();
}
TEST(FilterCamera, WindowForEveryViewAxis) {
  WindowViews();
}
TEST(FilterCamera, CountsAreReproducibleAndSeedDependent) {
  Counts();
}
TEST(FilterCamera, CountsSurviveA16BitPngRoundTrip) {
  PngRoundTrip(SCHLIEREN_TEST_TEMP);
}
TEST(FilterCamera, FillFactorLeavesUniformLightUniform) {
  FillFactor();
}
TEST(FilterCamera, RefusesEveryBadCameraSetting) {
  BadSettings();
}
