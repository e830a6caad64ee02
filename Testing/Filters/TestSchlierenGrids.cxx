// Tests of vtkSchlierenImageFilter's input routes: curvilinear and rectilinear
// grids against the uniform-image path and the thin-lens law, density from
// pressure and temperature, species coefficients, ParaView's valid-point mask,
// and the errors each route can raise.

#include "FilterTestSupport.h"
#include "vtkSchlierenImageFilter.h"

#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCharArray.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkImageData.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRectilinearGrid.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredGrid.h"
#include "vtkUnstructuredGrid.h"

#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/medium/IdealGas.h"
#include "schlieren/medium/ValidMask.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace schlierentest;

constexpr double kK = 2.3e-4;    // m^3/kg, the Gladstone-Dale coefficient given
constexpr double kScreen = 1.0;  // m from the mid-plane
constexpr double kHalf = 25e-3;  // m: the bump (s = 5 mm) is 2e-5 of its peak at the faces
constexpr int kResolution = 101; // odd: a pixel centre on the axis
const Bump kBump{};

using Map = std::function<void(const double xi[3], double x[3])>;

// Density at a world point: ambient plus the bump.
double Rho(const double p[3]) {
  return kBump.Rho0 + kBump.At(p);
}

vtkSmartPointer<vtkDoubleArray> RhoArray(vtkIdType count) {
  auto rho = vtkSmartPointer<vtkDoubleArray>::New();
  rho->SetName("rho");
  rho->SetNumberOfTuples(count);
  return rho;
}

// The point array rho: Rho at each of the data set's points.
void AddRhoAtPoints(vtkDataSet* data) {
  auto rho = RhoArray(data->GetNumberOfPoints());
  for (vtkIdType id = 0; id < data->GetNumberOfPoints(); ++id) {
    double p[3];
    data->GetPoint(id, p);
    rho->SetValue(id, Rho(p));
  }
  data->GetPointData()->AddArray(rho);
}

// n^3 points evenly over [lo, hi] per axis, point array rho.
vtkSmartPointer<vtkImageData> MakeImage(int n, const double lo[3], const double hi[3]) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  image->SetOrigin(lo[0], lo[1], lo[2]);
  image->SetSpacing((hi[0] - lo[0]) / (n - 1), (hi[1] - lo[1]) / (n - 1),
                    (hi[2] - lo[2]) / (n - 1));
  AddRhoAtPoints(image);
  return image;
}

vtkSmartPointer<vtkImageData> MakeCube(int n) {
  const double lo[3] = {-kHalf, -kHalf, -kHalf}, hi[3] = {kHalf, kHalf, kHalf};
  return MakeImage(n, lo, hi);
}

// n^3 points X(xi) for xi evenly over [-kHalf, kHalf]^3; rho at the points,
// or (cells) at the cell centres as the filter places them: the mean of the
// eight corners.
vtkSmartPointer<vtkStructuredGrid> MakeStructured(int n, const Map& map, bool cells = false,
                                                  bool reverseI = false) {
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  grid->SetDimensions(n, n, n);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const double h = 2 * kHalf / (n - 1);
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const int ii = reverseI ? n - 1 - i : i;
        const double xi[3] = {-kHalf + ii * h, -kHalf + j * h, -kHalf + k * h};
        double x[3];
        map(xi, x);
        points->InsertNextPoint(x);
      }
    }
  }
  grid->SetPoints(points);
  if (!cells) {
    AddRhoAtPoints(grid);
  } else {
    auto rho = RhoArray(grid->GetNumberOfCells());
    vtkIdType id = 0;
    for (int k = 0; k + 1 < n; ++k) {
      for (int j = 0; j + 1 < n; ++j) {
        for (int i = 0; i + 1 < n; ++i, ++id) {
          double c[3] = {0, 0, 0};
          for (int corner = 0; corner < 8; ++corner) {
            const vtkIdType pid =
                (i + (corner & 1)) + n * ((j + ((corner >> 1) & 1)) + n * (k + (corner >> 2)));
            const double* q = points->GetPoint(pid);
            for (int a = 0; a < 3; ++a) {
              c[a] += 0.125 * q[a];
            }
          }
          rho->SetValue(id, Rho(c));
        }
      }
    }
    grid->GetCellData()->AddArray(rho);
  }
  return grid;
}

void Identity(const double xi[3], double x[3]) {
  std::copy(xi, xi + 3, x);
}

// Rotated by 20 degrees about z and 10 about x, sheared by 0.25 (x += 0.25 y):
// a uniform grid in disguise.
void Affine(const double xi[3], double x[3]) {
  const double a = 20 * kPi / 180, b = 10 * kPi / 180;
  const double s[3] = {xi[0] + 0.25 * xi[1], xi[1], xi[2]};
  const double r[3] = {std::cos(a) * s[0] - std::sin(a) * s[1],
                       std::sin(a) * s[0] + std::cos(a) * s[1], s[2]};
  x[0] = r[0];
  x[1] = std::cos(b) * r[1] - std::sin(b) * r[2];
  x[2] = std::sin(b) * r[1] + std::cos(b) * r[2];
}

// A genuinely curved grid: each coordinate waves along another axis with
// amplitude 2 mm (det J = 1 + (a pi / H)^3 c c c > 0 with a pi / H = 0.25).
void Wavy(const double xi[3], double x[3]) {
  const double a = 2e-3, w = kPi / kHalf;
  x[0] = xi[0] + a * std::sin(w * xi[1]);
  x[1] = xi[1] + a * std::sin(w * xi[2]);
  x[2] = xi[2] + a * std::sin(w * xi[0]);
}

vtkSmartPointer<vtkImageData>
Film(vtkDataSet* input, bool cells = false,
     const std::function<void(vtkSchlierenImageFilter*)>& configure = {}) {
  vtkNew<vtkSchlierenImageFilter> f;
  f->SetInputData(input);
  f->SetInputArrayToProcess(0, 0, 0,
                            cells ? vtkDataObject::FIELD_ASSOCIATION_CELLS
                                  : vtkDataObject::FIELD_ASSOCIATION_POINTS,
                            "rho");
  f->SetModeToShadowgraph();
  f->SetGladstoneDaleCoefficient(kK);
  f->SetImageResolution(kResolution, kResolution);
  f->SetScreenDistance(kScreen);
  if (configure) {
    configure(f);
  }
  f->Update();
  auto film = vtkSmartPointer<vtkImageData>::New();
  film->DeepCopy(f->GetOutput(0));
  return film;
}

struct Difference {
  double Max = HUGE_VAL, Rms = HUGE_VAL;
};

// Same pixel grid on the image axes x and y (checked; the +Z view's own axis
// carries the input's mean spacing), then the irradiance differences.
Difference Compare(vtkImageData* a, vtkImageData* b, const std::string& label) {
  Difference d;
  vtkFloatArray* ia = Irradiance(a);
  vtkFloatArray* ib = Irradiance(b);
  EXPECT_TRUE(ia && ib) << label + ": both films have Irradiance";
  if (!ia || !ib || ia->GetNumberOfTuples() != ib->GetNumberOfTuples()) {
    ADD_FAILURE() << label + ": same number of pixels";
    return d;
  }
  for (int c = 0; c < 2; ++c) {
    EXPECT_TRUE(Near(a->GetOrigin()[c], b->GetOrigin()[c], 1e-12) &&
                Near(a->GetSpacing()[c], b->GetSpacing()[c], 1e-12))
        << label + ": same origin and spacing on axis " + std::to_string(c);
  }
  double sum = 0;
  d.Max = 0;
  for (vtkIdType id = 0; id < ia->GetNumberOfTuples(); ++id) {
    const double e = ia->GetValue(id) - ib->GetValue(id);
    d.Max = std::max(d.Max, std::fabs(e));
    sum += e * e;
  }
  d.Rms = std::sqrt(sum / static_cast<double>(ia->GetNumberOfTuples()));
  std::cout << label << ": max |difference| " << d.Max << ", RMS " << d.Rms << "\n";
  return d;
}

// Against 1 / (1 - L Phi0 / s^2)^2 at the centre, and power: light is only
// redistributed within the window.
void CheckThinLens(vtkImageData* film, const std::string& label, double tolerance = 0.01) {
  vtkFloatArray* irradiance = Irradiance(film);
  EXPECT_TRUE(irradiance != nullptr) << label + ": Irradiance array";
  if (!irradiance) {
    return;
  }
  const double centre[3] = {0, 0, film->GetOrigin()[2]};
  const double expected = ThinLensCentre(kK, kBump, kScreen);
  const double got = PixelAt(film, centre);
  double sum = 0;
  for (vtkIdType id = 0; id < irradiance->GetNumberOfTuples(); ++id) {
    sum += irradiance->GetValue(id);
  }
  const double mean = sum / static_cast<double>(irradiance->GetNumberOfTuples());
  std::cout << label << ": centre irradiance " << got << ", thin-lens law " << expected
            << ", relative error " << (got - expected) / expected << "; film mean " << mean << "\n";
  EXPECT_TRUE(std::fabs((got - expected) / expected) < tolerance)
      << label + ": centre irradiance within tolerance of the law";
  EXPECT_TRUE(Near(mean, 1.0, 2e-3)) << label + ": film mean (power) within 0.2% of 1";
}

// The same points as a vtkImageData, as a vtkStructuredGrid: the two paths
// differ only in float against double spline storage.
void StructuredIdentity() {
  const int n = 48;
  auto image = MakeCube(n);
  auto grid = MakeStructured(n, Identity);
  const Difference d = Compare(Film(image), Film(grid), "identity structured grid");
  EXPECT_TRUE(d.Max < 5e-6) << "identity structured grid: equals the image within 5e-6";
  CheckThinLens(Film(grid), "identity structured grid");
}

// Rotated and sheared lattice of the same analytic density against an image
// covering the same bounds: equal to the two grids' discretisation error.
void StructuredAffine() {
  const int n = 48;
  auto grid = MakeStructured(n, Affine);
  double bounds[6];
  grid->GetBounds(bounds);
  const double lo[3] = {bounds[0], bounds[2], bounds[4]}, hi[3] = {bounds[1], bounds[3], bounds[5]};
  auto image = MakeImage(64, lo, hi);
  auto sheared = Film(grid);
  const Difference d = Compare(Film(image), sheared, "sheared and rotated grid");
  EXPECT_TRUE(d.Max < 5e-3 && d.Rms < 5e-4)
      << "sheared and rotated grid: equals the image within 5e-3 (max) and 5e-4 (RMS)";
  CheckThinLens(sheared, "sheared and rotated grid");
}

void Curved(bool cells) {
  const std::string label = cells ? "wavy grid, cell data" : "wavy grid, point data";
  CheckThinLens(Film(MakeStructured(48, Wavy, cells), cells), label);
}

// The i axis reversed: a left-handed grid, reordered by the filter.
void StructuredLeftHanded() {
  const Difference d = Compare(Film(MakeStructured(40, Wavy)),
                               Film(MakeStructured(40, Wavy, false, true)), "left-handed grid");
  EXPECT_TRUE(d.Max < 1e-6) << "left-handed grid: equals the right-handed one within 1e-6";
}

// Options that exist for uniform grids only: a warning, and no effect.
void CurvilinearIgnoresUniformOptions() {
  auto grid = MakeStructured(40, Wavy);
  vtkNew<MessageObserver> warnings;
  auto tuned = Film(grid, false, [&](vtkSchlierenImageFilter* f) {
    f->SetGradientToSpectral();
    f->SetUpsampling(2);
    f->AddObserver(vtkCommand::WarningEvent, warnings);
  });
  EXPECT_TRUE(warnings->Saw("uniform grids"))
      << "curvilinear grid: warns that the options do not apply";
  const Difference d = Compare(Film(grid), tuned, "curvilinear grid, spectral and upsampling");
  EXPECT_TRUE(d.Max == 0) << "curvilinear grid: the options change nothing";
}

vtkSmartPointer<vtkRectilinearGrid> MakeRectilinear(int n, bool stretched) {
  auto grid = vtkSmartPointer<vtkRectilinearGrid>::New();
  grid->SetDimensions(n, n, n);
  // sinh stretching: cells at the centre 1 / cosh(1.5) ... about 2.4 times finer than at the faces.
  const double beta = 1.5;
  vtkNew<vtkDoubleArray> c;
  for (int i = 0; i < n; ++i) {
    const double xi = -1 + 2.0 * i / (n - 1);
    c->InsertNextValue(stretched ? kHalf * std::sinh(beta * xi) / std::sinh(beta) : kHalf * xi);
  }
  grid->SetXCoordinates(c);
  grid->SetYCoordinates(c);
  grid->SetZCoordinates(c);
  AddRhoAtPoints(grid);
  return grid;
}

void Rectilinear() {
  // Evenly spaced: the uniform path, the same image as vtkImageData.
  const Difference even = Compare(Film(MakeCube(48)), Film(MakeRectilinear(48, false)),
                                  "evenly spaced rectilinear grid");
  EXPECT_TRUE(even.Max < 1e-6) << "evenly spaced rectilinear grid: equals the image within 1e-6";
  // Evenly spaced but decreasing along y: still the uniform path, no warning.
  auto decreasing = MakeRectilinear(48, false);
  vtkNew<vtkDoubleArray> down;
  for (vtkIdType i = decreasing->GetYCoordinates()->GetNumberOfTuples() - 1; i >= 0; --i) {
    down->InsertNextValue(decreasing->GetYCoordinates()->GetTuple1(i));
  }
  decreasing->SetYCoordinates(down);
  AddRhoAtPoints(decreasing);
  vtkNew<MessageObserver> warnings;
  auto downFilm = Film(decreasing, false, [&](vtkSchlierenImageFilter* f) {
    f->SetGradientToSpectral();
    f->AddObserver(vtkCommand::WarningEvent, warnings);
  });
  auto upFilm = Film(MakeRectilinear(48, false), false,
                     [](vtkSchlierenImageFilter* f) { f->SetGradientToSpectral(); });
  const Difference flipped = Compare(upFilm, downFilm, "decreasing rectilinear grid");
  EXPECT_TRUE(flipped.Max < 1e-6 && warnings->Messages.empty())
      << "decreasing rectilinear grid: the uniform path (no warning), same image within 1e-6";
  // Stretched: the curvilinear path, against the law and the image.
  auto stretched = Film(MakeRectilinear(48, true));
  CheckThinLens(stretched, "stretched rectilinear grid");
  const Difference d = Compare(Film(MakeCube(48)), stretched, "stretched rectilinear grid");
  EXPECT_TRUE(d.Max < 5e-3) << "stretched rectilinear grid: equals the image within 5e-3";
}

// rho = p / (R T) with T varying: the ideal-gas route equals the density route.
void IdealGas(bool species) {
  const std::string label = species ? "ideal gas, N2 and O2" : "ideal gas, gas constant";
  auto image = MakeCube(48);
  vtkDataArray* rho = image->GetPointData()->GetArray("rho");
  const double yN2 = 0.767, yO2 = 0.233;
  const double R =
      species ? schlieren::kUniversalGasConstant * (yN2 / schlieren::speciesMolarMass("N2") +
                                                    yO2 / schlieren::speciesMolarMass("O2"))
              : 287.05;
  const double background = 101325.0;
  vtkNew<vtkDoubleArray> p, T, y1, y2;
  p->SetName("p_gauge");
  T->SetName("T");
  y1->SetName("Y_N2");
  y2->SetName("Y_O2");
  for (vtkIdType id = 0; id < image->GetNumberOfPoints(); ++id) {
    double x[3];
    image->GetPoint(id, x);
    const double t = 300 + 40 * std::sin(60 * x[0]) * std::cos(40 * x[1]);
    T->InsertNextValue(t);
    p->InsertNextValue(rho->GetTuple1(id) * R * t - background);
    y1->InsertNextValue(yN2);
    y2->InsertNextValue(yO2);
  }
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(p), static_cast<vtkDataArray*>(T),
                          static_cast<vtkDataArray*>(y1), static_cast<vtkDataArray*>(y2)}) {
    image->GetPointData()->AddArray(a);
  }
  auto addFractions = [&](vtkSchlierenImageFilter* f) {
    if (species) {
      f->AddMassFractionArray("Y_N2");
      f->AddMassFractionArray("Y_O2");
    }
  };
  auto reference = Film(image, false, addFractions);
  auto gas = Film(image, false, [&](vtkSchlierenImageFilter* f) {
    addFractions(f);
    f->SetDensitySourceToIdealGas();
    f->SetInputArrayToProcess(1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "p_gauge");
    f->SetInputArrayToProcess(2, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "T");
    f->SetBackgroundPressure(background);
    f->SetGasConstant(species ? 1.0 : R); // ignored with species
  });
  const Difference d = Compare(reference, gas, label);
  EXPECT_TRUE(d.Max < 1e-6) << label + ": equals the density route within 1e-6";
}

// A species the table lacks, given by Species Coefficients, behaves like the
// same coefficient given for the whole gas.
void SpeciesCoefficients() {
  auto image = MakeCube(40);
  vtkNew<vtkFloatArray> y;
  AddPointArray(image, y, "Y_AsH3", 1.0);
  auto reference = Film(image);
  auto species = Film(image, false, [](vtkSchlierenImageFilter* f) {
    f->AddMassFractionArray("Y_AsH3");
    f->SetSpeciesCoefficients("AsH3 2.3e-4 77.945e-3; GaMe3 3.9e-4");
  });
  const Difference d = Compare(reference, species, "species coefficient for AsH3");
  EXPECT_TRUE(d.Max < 1e-6)
      << "species coefficient for AsH3: equals the given coefficient within 1e-6";
}

// vtkValidPointMask = 0 marks samples outside the data: they may hold
// anything (NaN here) and take the core's smooth continuation of the valid
// field. The fill is affine-equivariant (means with weights summing to 1), so
// filling rho here gives the volume the filter must see after n = 1 + K rho.
void ValidPointMask() {
  const int n = 48;
  auto clean = MakeCube(n);
  auto masked = MakeCube(n);
  vtkDataArray* rho = masked->GetPointData()->GetArray("rho");
  vtkNew<vtkCharArray> mask;
  mask->SetName("vtkValidPointMask");
  std::vector<unsigned char> valid;
  std::vector<double> filled;
  for (vtkIdType id = 0; id < masked->GetNumberOfPoints(); ++id) {
    double x[3];
    masked->GetPoint(id, x);
    const bool outside = x[0] > 17e-3 || std::hypot(x[1], x[2]) > 23e-3;
    mask->InsertNextValue(outside ? 0 : 1);
    valid.push_back(outside ? 0 : 1);
    filled.push_back(rho->GetTuple1(id));
  }
  const std::size_t count = schlieren::fillMaskedSamples({n, n, n}, valid.data(), filled.data());
  auto byHand = MakeCube(n);
  for (vtkIdType id = 0; id < masked->GetNumberOfPoints(); ++id) {
    byHand->GetPointData()->GetArray("rho")->SetTuple1(id, filled[static_cast<std::size_t>(id)]);
    if (!valid[static_cast<std::size_t>(id)]) {
      rho->SetTuple1(id, std::nan(""));
    }
  }
  masked->GetPointData()->AddArray(mask);
  const vtkMTimeType before = rho->GetMTime();
  std::cout << "valid-point mask: " << count << " of " << masked->GetNumberOfPoints()
            << " points masked\n";
  auto film = Film(masked);
  const Difference d = Compare(Film(byHand), film, "valid-point mask");
  EXPECT_TRUE(d.Max < 1e-6) << "valid-point mask: equals the volume filled by hand within 1e-6";
  Compare(Film(clean), film, "valid-point mask against the unmasked field (reported only)");
  EXPECT_TRUE(rho->GetMTime() == before &&
              std::isnan(rho->GetTuple1(masked->GetNumberOfPoints() - 1)))
      << "valid-point mask: input unmodified";
}

// A 12^3 cube and a 16 x 16 film: each case spoils one thing of an input
// route and expects the filter to refuse it.
class FilterRefusesInput : public ::testing::Test {
protected:
  void SetUp() override {
    this->F->SetImageResolution(16, 16);
    this->F->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "rho");
  }
  // A point array of that name filled with value, but atValue at index at.
  void Add(const char* arrayName, double value, vtkIdType at = -1, double atValue = 0) {
    vtkNew<vtkDoubleArray> a;
    AddPointArray(this->Input, a, arrayName, value);
    if (at >= 0) {
      a->SetValue(at, atValue);
    }
  }
  // Pressure from "p" and temperature from "T", as point data.
  void IdealGasFromPAndT() {
    this->F->SetDensitySourceToIdealGas();
    this->F->SetInputArrayToProcess(1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "p");
    this->F->SetInputArrayToProcess(2, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "T");
  }
  void ExpectRefused(const std::vector<std::string>& fragments) {
    this->F->SetInputData(this->Input);
    schlierentest::ExpectRefused(this->F, fragments, this->Input->GetPointData()->GetArray("rho"));
  }

  vtkSmartPointer<vtkDataSet> Input = MakeCube(12);
  vtkNew<vtkSchlierenImageFilter> F;
};

} // namespace

TEST(FilterGrids, StructuredIdentityMatchesTheImage) {
  StructuredIdentity();
}
TEST(FilterGrids, StructuredAffineMatchesTheImage) {
  StructuredAffine();
}
TEST(FilterGrids, StructuredCurvedPointData) {
  Curved(false);
}
TEST(FilterGrids, StructuredCurvedCellData) {
  Curved(true);
}
TEST(FilterGrids, StructuredLeftHanded) {
  StructuredLeftHanded();
}
TEST(FilterGrids, CurvilinearIgnoresUniformOptions) {
  CurvilinearIgnoresUniformOptions();
}
TEST(FilterGrids, RectilinearMatchesTheImage) {
  Rectilinear();
}
TEST(FilterGrids, IdealGasWithTheGasConstant) {
  IdealGas(false);
}
TEST(FilterGrids, IdealGasWithSpecies) {
  IdealGas(true);
}
TEST(FilterGrids, SpeciesCoefficientsGivenByName) {
  SpeciesCoefficients();
}
TEST(FilterGrids, HonoursTheValidPointMask) {
  ValidPointMask();
}

// Unstructured grids are reconstructed; one with no volumetric cell has
// nothing to trace through.
TEST_F(FilterRefusesInput, AnUnstructuredGridWithoutCells) {
  auto ug = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(0, 0, 0);
  ug->SetPoints(points);
  this->Input = ug;
  this->ExpectRefused({"vtkUnstructuredGrid holds no volumetric cells", "give the volume"});
}

TEST_F(FilterRefusesInput, IdealGasWithoutPressure) {
  this->F->SetDensitySourceToIdealGas();
  this->ExpectRefused({"No pressure array selected", "SetInputArrayToProcess(1"});
}

TEST_F(FilterRefusesInput, ANegativeTemperature) {
  this->Add("p", 101325.0);
  this->Add("T", 300.0, 5, -1.0);
  this->IdealGasFromPAndT();
  this->ExpectRefused({"temperature at index 5", "'T'"});
}

TEST_F(FilterRefusesInput, PressureAndTemperatureFromOneArray) {
  this->Add("T", 300.0);
  this->F->SetDensitySourceToIdealGas();
  this->F->SetInputArrayToProcess(1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "T");
  this->F->SetInputArrayToProcess(2, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "T");
  this->ExpectRefused({"Pressure and Temperature are the same array 'T'"});
}

TEST_F(FilterRefusesInput, PointPressureWithCellTemperature) {
  this->Add("p", 101325.0);
  vtkNew<vtkDoubleArray> T;
  T->SetName("T");
  T->SetNumberOfTuples(this->Input->GetNumberOfCells());
  T->Fill(300.0);
  this->Input->GetCellData()->AddArray(T);
  this->F->SetDensitySourceToIdealGas();
  this->F->SetInputArrayToProcess(1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "p");
  this->F->SetInputArrayToProcess(2, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "T");
  this->ExpectRefused({"'p' is point data", "'T' is cell data"});
}

TEST_F(FilterRefusesInput, AnUnknownSpeciesWithoutACoefficient) {
  this->Add("Y_AsH3", 1.0);
  this->F->AddMassFractionArray("Y_AsH3");
  this->ExpectRefused({"unknown species 'Y_AsH3'", "Species Coefficients"});
}

TEST_F(FilterRefusesInput, SpeciesCoefficientsThatDoNotParse) {
  this->Add("Y_AsH3", 1.0);
  this->F->AddMassFractionArray("Y_AsH3");
  this->F->SetSpeciesCoefficients("AsH3 abc");
  this->ExpectRefused({"'AsH3 abc'", "coefficient"});
}

TEST_F(FilterRefusesInput, IdealGasSpeciesWithoutAMolarMass) {
  this->Add("p", 101325.0);
  this->Add("T", 300.0);
  this->Add("Y_AsH3", 1.0);
  this->F->AddMassFractionArray("Y_AsH3");
  this->F->SetSpeciesCoefficients("AsH3 2.9e-4");
  this->IdealGasFromPAndT();
  this->ExpectRefused({"Y_AsH3", "molar mass"});
}

TEST_F(FilterRefusesInput, AStructuredGridOfThreePointsAlongK) {
  // Three points along k: no cubic spline.
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  grid->SetDimensions(8, 8, 3);
  vtkNew<vtkPoints> points;
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 8; ++j) {
      for (int i = 0; i < 8; ++i) {
        points->InsertNextPoint(i, j, k);
      }
    }
  }
  grid->SetPoints(points);
  this->Input = grid;
  this->Add("rho", 1.2);
  this->ExpectRefused({"3 points along k", "at least 4"});
}

TEST_F(FilterRefusesInput, AFoldedStructuredGrid) {
  // The j axis turns back on itself half way: not one-to-one.
  this->Input = MakeStructured(12, [](const double xi[3], double x[3]) {
    x[0] = xi[0];
    x[1] = xi[1] < 0 ? xi[1] : -0.5 * xi[1];
    x[2] = xi[2];
  });
  this->ExpectRefused({"det"});
}

namespace {

// n^3 hexahedra over the unit cube with point array rho (a bump); `order`
// maps each hexahedron's 8 corners (VTK's order) to the ones written.
vtkSmartPointer<vtkUnstructuredGrid> HexGrid(int n, const std::array<int, 8>& order,
                                             vtkIdType tangle = -1) {
  auto ug = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  const int m = n + 1;
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        const double x = double(i) / n, y = double(j) / n, z = double(k) / n;
        points->InsertNextPoint(x, y, z);
        const double r2 = (x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5) + (z - 0.5) * (z - 0.5);
        rho->InsertNextValue(1.2 + 0.5 * std::exp(-r2 / 0.02));
      }
  ug->SetPoints(points);
  ug->GetPointData()->AddArray(rho);
  auto id = [m](int i, int j, int k) { return vtkIdType(i + m * (j + m * k)); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::array<vtkIdType, 8> corner = schlierentest::hexCorners(id, i, j, k);
        vtkIdType written[8];
        for (int c = 0; c < 8; ++c)
          written[c] = corner[order[std::size_t(c)]];
        if (ug->GetNumberOfCells() == tangle) {
          std::swap(written[6], written[7]); // the top face's diagonal crossed
        }
        ug->InsertNextCell(VTK_HEXAHEDRON, 8, written);
      }
  return ug;
}

} // namespace

// A hexahedron whose top face is crossed (two corners swapped) folds through
// itself: refused naming the cell. Cells whose nodes all run the other way
// (mirrored, not folded) are sound and render as the ordered ones do.
TEST_F(FilterRefusesInput, ATangledHexahedron) {
  const std::array<int, 8> vtkOrder = {0, 1, 2, 3, 4, 5, 6, 7};
  this->Input = HexGrid(6, vtkOrder, /*tangle=*/37);
  this->ExpectRefused({"cell 37 is tangled", "repair the mesh or blank the cell"});
}

TEST(FilterGrids, HexahedraOfEitherOrientationRenderAlike) {
  auto film = [](vtkUnstructuredGrid* ug) {
    vtkNew<vtkSchlierenImageFilter> f;
    f->SetInputData(ug);
    f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "rho");
    f->SetImageResolution(24, 24);
    f->SetScreenDistance(0.5);
    const schlierentest::UpdateErrors errors = schlierentest::UpdateCollectingErrors(f);
    EXPECT_TRUE(errors.Filter.empty()) << (errors.Filter.empty() ? "" : errors.Filter[0]);
    auto copy = vtkSmartPointer<vtkImageData>::New();
    copy->DeepCopy(f->GetOutput(0));
    return copy;
  };
  // Bottom and top faces swapped: every cell's nodes run the other way round.
  auto ordered = film(HexGrid(6, {0, 1, 2, 3, 4, 5, 6, 7}));
  auto mirrored = film(HexGrid(6, {4, 5, 6, 7, 0, 1, 2, 3}));
  const Difference d = Compare(ordered, mirrored, "mirrored hexahedra");
  EXPECT_TRUE(d.Max == 0) << "mirrored hexahedra: the same film";
}
