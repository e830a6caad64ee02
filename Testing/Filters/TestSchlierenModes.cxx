// The filter's outputs of the colour wheel (Colour), the interferometer and
// background-oriented schlieren (ReferenceIrradiance, a PNG background, written
// to SCHLIEREN_TEST_TEMP, a folder CMake names).
#include "FilterTestSupport.h"

#include "vtkDoubleArray.h"
#include "vtkPNGWriter.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"

#include <cmath>
#include <string>

namespace {

// A Gaussian density bump in a 24^3 point grid of +-20 mm.
vtkSmartPointer<vtkImageData> BumpVolume() {
  return schlierentest::BumpVolume<vtkDoubleArray>(24, 20e-3);
}

vtkSmartPointer<vtkSchlierenImageFilter> Filter(vtkImageData* input) {
  auto f = vtkSmartPointer<vtkSchlierenImageFilter>::New();
  f->SetInputData(input);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "rho");
  f->SetImageResolution(32, 32);
  f->SetAccuracyToDraft();
  return f;
}

vtkDataArray* Array(vtkImageData* film, const char* name) {
  return film->GetPointData()->GetArray(name);
}

void ColourWheel() {
  vtkSmartPointer<vtkImageData> input = BumpVolume();
  auto f = Filter(input);
  f->SetModeToSchlieren();
  f->SetCutoffShapeToColourWheel();
  f->SetSourceShapeToCircle();
  f->SetSourceSize(2e-4);
  f->SetColourWheelRadius(2e-4);
  f->Update();
  vtkImageData* film = f->GetOutput(0);
  vtkDataArray* colour = Array(film, "Colour");
  EXPECT_TRUE(colour && colour->GetNumberOfComponents() == 3 &&
              colour->GetNumberOfTuples() == film->GetNumberOfPoints())
      << "Colour: RGB per pixel";
  if (!colour) {
    return;
  }
  double lo = 1, hi = 0, spread = 0;
  for (vtkIdType k = 0; k < colour->GetNumberOfTuples(); ++k) {
    const double* c = colour->GetTuple3(k);
    lo = std::min({lo, c[0], c[1], c[2]});
    hi = std::max({hi, c[0], c[1], c[2]});
    spread = std::max(spread, std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]}));
  }
  EXPECT_TRUE(lo >= 0 && hi <= 1) << "Colour in 0 .. 1";
  EXPECT_TRUE(spread > 0.5) << "Colour: saturated hues around the bump";
  // Undisturbed: neutral, the source image's colours averaged around the centre.
  const double* corner = colour->GetTuple3(0);
  EXPECT_TRUE(std::fabs(corner[0] - corner[1]) < 1e-5 && std::fabs(corner[1] - corner[2]) < 1e-5 &&
              corner[0] > 0.5)
      << "Colour: neutral background";
}

void Interferometry() {
  vtkSmartPointer<vtkImageData> input = BumpVolume();
  auto f = Filter(input);
  f->SetModeToInterferometry();
  f->Update();
  vtkFloatArray* I = schlierentest::Irradiance(f->GetOutput(0));
  EXPECT_TRUE(I != nullptr) << "Interferometry: Irradiance";
  if (!I) {
    return;
  }
  double lo = 1e300, hi = -1e300;
  for (vtkIdType k = 0; k < I->GetNumberOfTuples(); ++k) {
    lo = std::min(lo, double(I->GetValue(k)));
    hi = std::max(hi, double(I->GetValue(k)));
  }
  EXPECT_TRUE(std::fabs(I->GetValue(0) - 1.0) < 1e-4)
      << "Interferometry: undisturbed light in phase is 1";
  EXPECT_TRUE(lo < 0.2 && hi > 0.9) << "Interferometry: dark and bright fringes over the bump";
  f->SetReferenceTilt(2e-3, 0);
  f->Update();
  EXPECT_TRUE(std::fabs(schlierentest::Irradiance(f->GetOutput(0))->GetValue(0) - 1.0) > 1e-3)
      << "Interferometry: a tilted reference moves the fringes";
}

void Bos(const std::string& image) {
  vtkSmartPointer<vtkImageData> input = BumpVolume();
  auto f = Filter(input);
  f->SetModeToBackgroundOrientedSchlieren();
  f->SetBackgroundDistance(0.5);
  f->SetBackgroundImage(image.c_str());
  f->Update();
  vtkImageData* film = f->GetOutput(0);
  vtkDataArray* I = Array(film, "Irradiance");
  vtkDataArray* R = Array(film, "ReferenceIrradiance");
  EXPECT_TRUE(I && R && R->GetNumberOfTuples() == film->GetNumberOfPoints())
      << "BOS: Irradiance and ReferenceIrradiance";
  if (!I || !R) {
    return;
  }
  double differs = 0;
  for (vtkIdType k = 0; k < I->GetNumberOfTuples(); ++k) {
    differs = std::max(differs, std::fabs(I->GetTuple1(k) - R->GetTuple1(k)));
  }
  EXPECT_TRUE(differs > 0.05) << "BOS: the bump moves the background";
  EXPECT_TRUE(std::fabs(I->GetTuple1(0) - R->GetTuple1(0)) < 1e-3) << "BOS: undisturbed corner";
}

// A 4 x 2 grey PNG: the reference shows it stretched over the film.
void BosImage(const std::string& folder) {
  const std::string file = folder + "/background.png";
  vtkNew<vtkImageData> grey;
  grey->SetDimensions(4, 2, 1);
  grey->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  const unsigned char levels[8] = {0, 64, 128, 255, 255, 255, 255, 255};
  for (int k = 0; k < 8; ++k) {
    static_cast<unsigned char*>(grey->GetScalarPointer())[k] = levels[k];
  }
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(file.c_str());
  writer->SetInputData(grey);
  writer->Write();
  Bos(file);
  vtkSmartPointer<vtkImageData> input = BumpVolume();
  auto f = Filter(input);
  f->SetModeToBackgroundOrientedSchlieren();
  f->SetBackgroundImage(file.c_str());
  f->SetViewAxisToPlusZ(); // image u, v = x, y
  f->Update();
  vtkDataArray* R = Array(f->GetOutput(0), "ReferenceIrradiance");
  EXPECT_TRUE(R && std::fabs(R->GetTuple1(0) - 0.0) < 1e-6 &&
              std::fabs(R->GetTuple1(31) - 1.0) < 1e-6 &&
              std::fabs(R->GetTuple1(8) - 64.0 / 255.0) < 1e-6)
      << "BOS: the PNG stretched over the film";
}

} // namespace

TEST(FilterModes, ColourWheelColoursTheDeflection) {
  ColourWheel();
}
TEST(FilterModes, InterferometryShowsFringes) {
  Interferometry();
}
TEST(FilterModes, BosShiftsTheGeneratedPattern) {
  Bos("");
}
TEST(FilterModes, BosShiftsABackgroundImage) {
  BosImage(SCHLIEREN_TEST_TEMP);
}
