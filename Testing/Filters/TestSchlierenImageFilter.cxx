// Tests of vtkSchlierenImageFilter on analytic vtkImageData: the thin-lens law
// for a Gaussian density bump (with each accuracy preset), output geometry for
// every view axis and for inputs whose extent does not start at 0, knife-edge
// and dark-field schlieren of a calibration lens, a headless image baseline,
// progress and abort, and every bad-input case (error reported, outputs empty,
// input untouched). The baseline's path and a temporary folder come from
// CMake (SCHLIEREN_BASELINE_PNG, SCHLIEREN_TEST_TEMP).

#include "FilterTestSupport.h"
#include "vtkSchlierenImageFilter.h"

#include "vtkCallbackCommand.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkHyperTreeGrid.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPNGReader.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkShortArray.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTable.h"
#include "vtkTesting.h"
#include "vtkTrivialProducer.h"
#include "vtkUniformGrid.h"
#include "vtkUnsignedCharArray.h"

#include "schlieren/medium/GladstoneDale.h"
#include "schlieren/optics/Optics.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace schlierentest;

struct VolumeSpec {
  int N = 64;
  int First = 0;
  double HalfWidth = 20e-3; // m
  double LengthScale = 1.0; // m per dataset unit
  bool CellData = false;
  std::vector<Bump> Bumps{Bump{}};
};

vtkSmartPointer<vtkImageData> MakeVolume(const VolumeSpec& v) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  const int points = v.CellData ? v.N + 1 : v.N;
  const double h = 2 * v.HalfWidth / (points - 1) / v.LengthScale;
  const double lo = -v.HalfWidth / v.LengthScale;
  image->SetExtent(v.First, v.First + points - 1, v.First, v.First + points - 1, v.First,
                   v.First + points - 1);
  image->SetSpacing(h, h, h);
  // World position of index i is origin + i * spacing: the first point sits at lo.
  image->SetOrigin(lo - v.First * h, lo - v.First * h, lo - v.First * h);

  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  rho->SetNumberOfTuples(static_cast<vtkIdType>(v.N) * v.N * v.N);
  const double c = v.CellData ? 0.5 : 0.0;
  vtkIdType id = 0;
  for (int k = 0; k < v.N; ++k) {
    for (int j = 0; j < v.N; ++j) {
      for (int i = 0; i < v.N; ++i, ++id) {
        const double p[3] = {(lo + (i + c) * h) * v.LengthScale, (lo + (j + c) * h) * v.LengthScale,
                             (lo + (k + c) * h) * v.LengthScale};
        double value = v.Bumps.empty() ? 1.2 : v.Bumps.front().Rho0;
        for (const Bump& b : v.Bumps) {
          value += b.At(p);
        }
        rho->SetValue(id, value);
      }
    }
  }
  if (v.CellData) {
    image->GetCellData()->AddArray(rho);
  } else {
    image->GetPointData()->AddArray(rho);
  }
  return image;
}

vtkSmartPointer<vtkSchlierenImageFilter> MakeFilter(vtkImageData* input, bool cells = false) {
  auto f = vtkSmartPointer<vtkSchlierenImageFilter>::New();
  f->SetInputData(input);
  f->SetInputArrayToProcess(0, 0, 0,
                            cells ? vtkDataObject::FIELD_ASSOCIATION_CELLS
                                  : vtkDataObject::FIELD_ASSOCIATION_POINTS,
                            "rho");
  f->SetModeToShadowgraph();
  return f;
}

// Centre irradiance against 1 / (1 - L Phi0 / s^2)^2; mean over the far field
// and over the whole film (light is only redistributed).
enum class Coefficient {
  Given,   // Gladstone Dale Coefficient set to k
  Species, // air as N2 and O2 mass fractions, mixture coefficient k
  Default  // the property left at 0: air at the wavelength, k
};

void ThinLens(const VolumeSpec& spec, double k, Coefficient how, const char* label) {
  const bool species = how == Coefficient::Species;
  vtkSmartPointer<vtkImageData> input = MakeVolume(spec);
  vtkDataArray* rho = spec.CellData ? input->GetCellData()->GetArray("rho")
                                    : input->GetPointData()->GetArray("rho");
  if (species) {
    // Air as its two main species; a bare name and an array name.
    const double fractions[2] = {0.7670, 0.2330};
    const char* names[2] = {"Y_N2", "O2"};
    for (int s = 0; s < 2; ++s) {
      vtkNew<vtkFloatArray> y;
      y->SetName(names[s]);
      y->SetNumberOfTuples(rho->GetNumberOfTuples());
      y->Fill(fractions[s]);
      (spec.CellData ? static_cast<vtkDataSetAttributes*>(input->GetCellData())
                     : static_cast<vtkDataSetAttributes*>(input->GetPointData()))
          ->AddArray(y);
    }
  }
  const vtkMTimeType inputTime = rho->GetMTime();
  const double rhoBefore = rho->GetTuple1(rho->GetNumberOfTuples() / 2);

  const double screen = 1.0; // m
  auto f = MakeFilter(input, spec.CellData);
  f->SetImageResolution(101, 101); // odd: a pixel centre on the axis
  f->SetScreenDistance(screen);
  f->SetLengthScale(spec.LengthScale);
  if (species) {
    f->AddMassFractionArray("Y_N2");
    f->AddMassFractionArray("O2");
  } else if (how == Coefficient::Given) {
    f->SetGladstoneDaleCoefficient(k);
  }
  f->Update();
  vtkImageData* film = f->GetOutput(0);
  EXPECT_TRUE(Irradiance(film) != nullptr) << std::string(label) + ": Irradiance array";
  if (!Irradiance(film)) {
    return;
  }

  const double centre[3] = {0, 0, film->GetOrigin()[2]};
  const double expected = ThinLensCentre(k, spec.Bumps.front(), screen);
  const double got = PixelAt(film, centre);
  const double error = (got - expected) / expected;
  std::cout << label << ": centre irradiance " << got << ", thin-lens law " << expected
            << ", relative error " << error << "\n";
  EXPECT_TRUE(std::fabs(error) < 0.01) << std::string(label) + ": centre irradiance within 1%";

  // Far field: pixels farther than 3.5 s from the axis; and the whole film.
  double farSum = 0, sum = 0;
  vtkIdType farCount = 0;
  const double s = spec.Bumps.front().S / spec.LengthScale;
  for (vtkIdType id = 0; id < film->GetNumberOfPoints(); ++id) {
    double p[3];
    film->GetPoint(id, p);
    const double value = Irradiance(film)->GetValue(id);
    sum += value;
    if (std::hypot(p[0], p[1]) > 3.5 * s) {
      farSum += value;
      ++farCount;
    }
  }
  const double farMean = farSum / farCount, mean = sum / film->GetNumberOfPoints();
  std::cout << label << ": far-field mean " << farMean << " over " << farCount
            << " pixels, film mean " << mean << "\n";
  EXPECT_TRUE(Near(farMean, 1.0, 0.01)) << std::string(label) + ": far-field mean within 1% of 1";
  EXPECT_TRUE(Near(mean, 1.0, 2e-3)) << std::string(label) + ": film mean (power) within 0.2% of 1";

  // The beam mesh's rays and refinement levels are published.
  auto* traced = vtkDoubleArray::SafeDownCast(film->GetFieldData()->GetArray("TracedRays"));
  auto* levels = film->GetFieldData()->GetArray("RefinementLevels");
  EXPECT_TRUE(traced && traced->GetNumberOfTuples() == 1 && traced->GetValue(0) > 0 && levels &&
              levels->GetNumberOfTuples() == 1 && levels->GetComponent(0, 0) >= 0)
      << std::string(label) + ": TracedRays and RefinementLevels field data";

  // The published budget closes, and nearly all the light is on the film.
  auto* budget = vtkDoubleArray::SafeDownCast(film->GetFieldData()->GetArray("PowerBudget"));
  EXPECT_TRUE(budget && budget->GetNumberOfComponents() == 6 && budget->GetNumberOfTuples() == 1)
      << std::string(label) + ": PowerBudget field data (6 components)";
  if (budget && budget->GetNumberOfComponents() == 6) {
    const double source = budget->GetComponent(0, 0);
    double parts = 0;
    for (int c = 1; c < 6; ++c) {
      parts += budget->GetComponent(0, c);
    }
    std::cout << label << ": power budget source " << source << " m^2, sensed share "
              << budget->GetComponent(0, 1) / source << ", closure " << (parts - source) / source
              << "\n";
    EXPECT_TRUE(source > 0 && std::fabs(parts - source) <= 1e-12 * source)
        << std::string(label) + ": budget closes to 1e-12";
    // Sensed power = the film's mean irradiance times its area (m^2).
    int dims[3];
    film->GetDimensions(dims);
    const double* h = film->GetSpacing();
    const double area = dims[0] * h[0] * dims[1] * h[1] * spec.LengthScale * spec.LengthScale;
    EXPECT_TRUE(Near(budget->GetComponent(0, 1) / (mean * area), 1.0, 1e-6))
        << std::string(label) + ": sensed power = mean irradiance x film area, to 1e-6";
    EXPECT_TRUE(std::string(budget->GetComponentName(5)) == "Failed" &&
                budget->GetComponent(0, 5) == 0)
        << std::string(label) + ": no failed traces";
  }

  // The source-plane map: a converging lens deflects towards the axis.
  vtkImageData* map = f->GetOutput(1);
  auto* deflection = vtkFloatArray::SafeDownCast(map->GetPointData()->GetArray("Deflection"));
  auto* opd = vtkFloatArray::SafeDownCast(map->GetPointData()->GetArray("OpticalPathDifference"));
  EXPECT_TRUE(deflection && deflection->GetNumberOfComponents() == 2 && opd)
      << std::string(label) + ": source-plane arrays";
  if (deflection && opd) {
    const double nInf = 1 + k * spec.Bumps.front().Rho0;
    const double phi0 = k * spec.Bumps.front().D * std::sqrt(2 * kPi) * spec.Bumps.front().S / nInf;
    const double onAxis[3] = {0, 0, map->GetOrigin()[2]};
    const vtkIdType id = map->FindPoint(const_cast<double*>(onAxis));
    // OPD on the axis: (n_inf * Phi0); the deflection there vanishes.
    const double opdExpected = nInf * phi0;
    std::cout << label << ": axis OPD " << opd->GetValue(id) << " m, expected " << opdExpected
              << "\n";
    EXPECT_TRUE(std::fabs(opd->GetValue(id) / opdExpected - 1) < 0.01)
        << std::string(label) + ": axis OPD within 1%";
    EXPECT_TRUE(std::fabs(deflection->GetTypedComponent(id, 0)) < 1e-9 &&
                std::fabs(deflection->GetTypedComponent(id, 1)) < 1e-9)
        << std::string(label) + ": no deflection on the axis";
  }

  EXPECT_TRUE(rho->GetMTime() == inputTime &&
              rho->GetTuple1(rho->GetNumberOfTuples() / 2) == rhoBefore)
      << std::string(label) + ": input unmodified";
}

// Output extent, origin and spacing for an input whose extent starts at 10,
// announced in RequestInformation and matched by the data.
void NonZeroExtent() {
  VolumeSpec spec;
  spec.First = 10;         // extent [10,73]^3
  spec.LengthScale = 1e-3; // dataset in millimetres
  vtkSmartPointer<vtkImageData> input = MakeVolume(spec);
  auto f = MakeFilter(input);
  f->SetImageResolution(60, 40);
  f->SetScreenDistance(0.25);
  f->SetLengthScale(1e-3);
  f->UpdateInformation();
  vtkInformation* info = f->GetOutputInformation(0);
  int whole[6];
  double origin[3], spacing[3];
  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  info->Get(vtkDataObject::ORIGIN(), origin);
  info->Get(vtkDataObject::SPACING(), spacing);
  f->Update();
  vtkImageData* film = f->GetOutput(0);

  // The input spans [-20, 20] mm on every axis.
  const int extent[6] = {0, 59, 0, 39, 0, 0};
  const double du = 40.0 / 60, dv = 40.0 / 40;
  const double expectedOrigin[3] = {-20 + du / 2, -20 + dv / 2, 0 + 250};
  const double expectedSpacing[2] = {du, dv};
  for (int a = 0; a < 6; ++a) {
    EXPECT_TRUE(whole[a] == extent[a] && film->GetExtent()[a] == extent[a])
        << "extent " + std::to_string(a);
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_TRUE(Near(origin[a], expectedOrigin[a], 1e-9) &&
                Near(film->GetOrigin()[a], origin[a], 1e-9))
        << "origin " + std::to_string(a) + ": info " + std::to_string(origin[a]) + ", data " +
               std::to_string(film->GetOrigin()[a]) + ", expected " +
               std::to_string(expectedOrigin[a]);
  }
  for (int a = 0; a < 2; ++a) {
    EXPECT_TRUE(Near(spacing[a], expectedSpacing[a], 1e-12) &&
                Near(film->GetSpacing()[a], spacing[a], 1e-12))
        << "spacing " + std::to_string(a);
  }
  // The source-plane map lies where the light enters: z = -20 mm.
  double mapOrigin[3];
  f->GetOutputInformation(1)->Get(vtkDataObject::ORIGIN(), mapOrigin);
  EXPECT_TRUE(Near(mapOrigin[2], -20, 1e-9) && Near(f->GetOutput(1)->GetOrigin()[2], -20, 1e-9))
      << "source-plane map at the entry face";
  EXPECT_TRUE(f->GetOutput(1)->GetNumberOfPoints() == 60 * 40) << "source-plane map size";
  std::cout << "non-zero extent: origin " << film->GetOrigin()[0] << " " << film->GetOrigin()[1]
            << " " << film->GetOrigin()[2] << ", spacing " << film->GetSpacing()[0] << " "
            << film->GetSpacing()[1] << "\n";
}

// A vtkUniformGrid's blanked points are samples outside the data, as
// vtkValidPointMask = 0 marks them: both give the same film. The blanked
// points hold NaN, which would be refused if they were read.
void UniformGridBlanking() {
  VolumeSpec spec;
  spec.N = 24;
  vtkSmartPointer<vtkImageData> masked = MakeVolume(spec);
  vtkNew<vtkUniformGrid> blanked;
  blanked->DeepCopy(masked);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("vtkValidPointMask");
  mask->SetNumberOfTuples(masked->GetNumberOfPoints());
  mask->Fill(1);
  vtkDataArray* rho = blanked->GetPointData()->GetArray("rho");
  int hidden = 0;
  for (vtkIdType id = 0; id < masked->GetNumberOfPoints(); ++id) {
    double p[3];
    masked->GetPoint(id, p);
    if (p[0] > 0.01 && p[1] > 0.01) { // a corner column outside the data
      mask->SetValue(id, 0);
      blanked->BlankPoint(id);
      rho->SetTuple1(id, std::nan(""));
      ++hidden;
    }
  }
  masked->GetPointData()->AddArray(mask);
  vtkSmartPointer<vtkImageData> films[2];
  vtkImageData* inputs[2] = {masked, blanked};
  for (int c = 0; c < 2; ++c) {
    auto f = MakeFilter(inputs[c]);
    f->SetImageResolution(32, 32);
    f->SetScreenDistance(0.5);
    f->Update();
    films[c] = f->GetOutput(0);
  }
  vtkDataArray* a = Irradiance(films[0]);
  vtkDataArray* b = Irradiance(films[1]);
  EXPECT_TRUE(hidden > 0 && a && b) << "blanking: both films rendered";
  if (!a || !b) {
    return;
  }
  double worst = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) {
    worst = std::max(worst, std::fabs(a->GetTuple1(i) - b->GetTuple1(i)));
  }
  std::cout << "blanking: " << hidden << " points hidden, max difference " << worst << "\n";
  EXPECT_TRUE(worst == 0) << "blanking: the film of a blanked grid equals the masked one";
}

// The same volume far from the origin gives the same image: positions are
// taken relative to the volume's centre before they meet the core.
void FarFromOrigin() {
  VolumeSpec spec;
  spec.N = 32;
  auto render = [&](double offset) {
    vtkSmartPointer<vtkImageData> input = MakeVolume(spec);
    double origin[3];
    input->GetOrigin(origin);
    input->SetOrigin(origin[0] + offset, origin[1] + offset, origin[2] + offset);
    auto f = MakeFilter(input);
    f->SetImageResolution(48, 48);
    f->SetScreenDistance(0.5);
    f->Update();
    vtkSmartPointer<vtkImageData> out = f->GetOutput(0);
    EXPECT_TRUE(Near(out->GetOrigin()[2], offset + 0.5, 1e-6 * std::max(1.0, offset)))
        << "far from origin: the film lies on the focus plane";
    return out;
  };
  vtkSmartPointer<vtkImageData> near = render(0.0);
  for (double offset : {1e10, 1e12}) {
    vtkSmartPointer<vtkImageData> far = render(offset);
    vtkDataArray* a = Irradiance(near);
    vtkDataArray* b = Irradiance(far);
    EXPECT_TRUE(a && b && a->GetNumberOfTuples() == b->GetNumberOfTuples())
        << "far from origin: film";
    if (!a || !b) {
      return;
    }
    double worst = 0, centre = a->GetTuple1(24 * 48 + 24);
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) {
      worst = std::max(worst, std::fabs(a->GetTuple1(i) - b->GetTuple1(i)));
    }
    std::cout << "offset " << offset << ": max irradiance difference " << worst << " (centre "
              << centre << ")\n";
    // 1e10 m: positions keep ~2e-6 m of the 4e-2 m volume; 1e12: ~1e-4 m.
    EXPECT_TRUE(worst < (offset < 1e11 ? 1e-3 : 2e-2)) << "far from origin: the same image";
  }
}

// For every view axis: the output's extent, origin, spacing and plane, and the
// bright focus of an off-centre bump at the bump's projected world position.
void ViewAxes() {
  VolumeSpec spec;
  spec.N = 48;
  spec.Bumps.front().Centre[0] = 6e-3;
  spec.Bumps.front().Centre[1] = -4e-3;
  spec.Bumps.front().Centre[2] = 2.5e-3;
  spec.Bumps.front().S = 3e-3;
  vtkSmartPointer<vtkImageData> input = MakeVolume(spec);
  const char* names[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  const int w = 48, h = 40;
  const double screen = 0.5;
  for (int view = vtkSchlierenImageFilter::PLUS_X; view <= vtkSchlierenImageFilter::MINUS_Z;
       ++view) {
    auto f = MakeFilter(input);
    f->SetViewAxis(view);
    f->SetImageResolution(w, h);
    f->SetScreenDistance(screen);
    f->Update();
    vtkImageData* film = f->GetOutput(0);
    const std::string name = names[view];
    const int axis = view / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
    const double sign = view % 2 ? -1 : 1;
    int expectedExtent[6] = {0, 0, 0, 0, 0, 0};
    expectedExtent[2 * u + 1] = w - 1;
    expectedExtent[2 * v + 1] = h - 1;
    int whole[6];
    f->GetOutputInformation(0)->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
    for (int a = 0; a < 6; ++a) {
      EXPECT_TRUE(film->GetExtent()[a] == expectedExtent[a] && whole[a] == expectedExtent[a])
          << name + ": extent";
    }
    const double half = spec.HalfWidth;
    EXPECT_TRUE(Near(film->GetSpacing()[u], 2 * half / w, 1e-12) &&
                Near(film->GetSpacing()[v], 2 * half / h, 1e-12))
        << name + ": spacing";
    EXPECT_TRUE(Near(film->GetOrigin()[u], -half + half / w, 1e-12) &&
                Near(film->GetOrigin()[v], -half + half / h, 1e-12))
        << name + ": origin on the image axes";
    EXPECT_TRUE(Near(film->GetOrigin()[axis], sign * screen, 1e-12)) << name + ": focus plane";
    double infoOrigin[3];
    f->GetOutputInformation(0)->Get(vtkDataObject::ORIGIN(), infoOrigin);
    EXPECT_TRUE(Near(infoOrigin[axis], film->GetOrigin()[axis], 1e-12) &&
                Near(infoOrigin[u], film->GetOrigin()[u], 1e-12) &&
                Near(infoOrigin[v], film->GetOrigin()[v], 1e-12))
        << name + ": information matches data";

    // The brightest pixel images the bump's centre.
    vtkFloatArray* irradiance = Irradiance(film);
    if (!irradiance) {
      ADD_FAILURE() << name + ": Irradiance array";
      continue;
    }
    vtkIdType best = 0;
    for (vtkIdType id = 1; id < irradiance->GetNumberOfTuples(); ++id) {
      if (irradiance->GetValue(id) > irradiance->GetValue(best)) {
        best = id;
      }
    }
    double p[3];
    film->GetPoint(best, p);
    const double* c = spec.Bumps.front().Centre;
    std::cout << name << ": peak " << irradiance->GetValue(best) << " at (" << p[u] << ", " << p[v]
              << "), bump at (" << c[u] << ", " << c[v] << ")\n";
    EXPECT_TRUE(Near(p[u], c[u], 1.01 * film->GetSpacing()[u]) &&
                Near(p[v], c[v], 1.01 * film->GetSpacing()[v]))
        << name + ": peak at the bump's projection";
  }
}

// Irradiance mapped to grey, 3-component unsigned char (what vtkTesting compares).
vtkSmartPointer<vtkImageData> GreyImage(vtkImageData* film) {
  int dims[3];
  film->GetDimensions(dims);
  auto grey = vtkSmartPointer<vtkImageData>::New();
  grey->SetDimensions(dims[0], dims[1], 1);
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(film->GetNumberOfPoints());
  rgb->SetName("grey");
  vtkFloatArray* irradiance = Irradiance(film);
  for (vtkIdType id = 0; id < film->GetNumberOfPoints(); ++id) {
    // Irradiance 0 .. 2 onto 0 .. 255 (undisturbed light mid-grey).
    const double g = std::clamp(irradiance->GetValue(id) * 127.5, 0.0, 255.0);
    for (int c = 0; c < 3; ++c) {
      rgb->SetTypedComponent(id, c, static_cast<unsigned char>(std::lround(g)));
    }
  }
  grey->GetPointData()->SetScalars(rgb);
  return grey;
}

// A dense and a light bump, +Z view, compared with Testing/Baseline/.
void Baseline() {
  const std::string baseline = SCHLIEREN_BASELINE_PNG, tempDir = SCHLIEREN_TEST_TEMP;
  // The schlieren_regenerate_baselines target sets it, after a deliberate change.
  const bool write = std::getenv("SCHLIEREN_WRITE_BASELINE") != nullptr;
  VolumeSpec spec;
  spec.N = 48;
  Bump dense, light;
  dense.D = 1.5;
  dense.S = 3e-3;
  dense.Centre[0] = -7e-3;
  dense.Centre[1] = 3e-3;
  light.D = -0.8;
  light.S = 4e-3;
  light.Centre[0] = 7e-3;
  light.Centre[1] = -4e-3;
  spec.Bumps = {dense, light};
  vtkSmartPointer<vtkImageData> input = MakeVolume(spec);
  auto f = MakeFilter(input);
  f->SetImageResolution(96, 64);
  f->SetScreenDistance(1.0);
  f->Update();
  if (!Irradiance(f->GetOutput(0))) {
    ADD_FAILURE() << "baseline: Irradiance array";
    return;
  }
  vtkSmartPointer<vtkImageData> grey = GreyImage(f->GetOutput(0));
  if (write) {
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(baseline.c_str());
    writer->SetInputData(grey);
    writer->Write();
    std::cout << "wrote " << baseline << "\n";
    return;
  }

  vtkNew<vtkTrivialProducer> producer;
  producer->SetOutput(grey);
  vtkNew<vtkTesting> testing;
  testing->AddArgument("-V");
  testing->AddArgument(baseline.c_str());
  testing->AddArgument("-T");
  testing->AddArgument(tempDir.c_str());
  EXPECT_TRUE(testing->RegressionTest(producer, 0.05) == vtkTesting::PASSED)
      << "baseline: vtkTesting regression test";

  // vtkTesting forgives small differences per pixel; grey levels are checked
  // here too, with a tolerance for floating-point differences between machines.
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(baseline.c_str());
  reader->Update();
  vtkImageData* valid = reader->GetOutput();
  vtkDataArray* expected = valid->GetPointData()->GetScalars();
  vtkDataArray* got = grey->GetPointData()->GetScalars();
  if (!expected || expected->GetNumberOfTuples() != got->GetNumberOfTuples()) {
    ADD_FAILURE() << "baseline: image sizes differ";
    return;
  }
  double maxDiff = 0, sumDiff = 0;
  for (vtkIdType id = 0; id < got->GetNumberOfTuples(); ++id) {
    const double d = std::fabs(got->GetComponent(id, 0) - expected->GetComponent(id, 0));
    maxDiff = std::max(maxDiff, d);
    sumDiff += d;
  }
  const double meanDiff = sumDiff / got->GetNumberOfTuples();
  std::cout << "baseline: max grey difference " << maxDiff << ", mean " << meanDiff << "\n";
  EXPECT_TRUE(maxDiff <= 3 && meanDiff <= 0.1) << "baseline: grey levels within 3 (mean 0.1)";
}

// A weak spherical calibration lens for the schlieren cases: rho = rho_a +
// w(z) L(r), r the distance from the z axis. L = A - c r^2 inside R1, blended
// to 0 at R2 by a quintic matching value, slope and curvature; w = 1 for
// |z| < Z1, to 0 at Z2 by a C2 smoothstep. So n - 1 falls parabolically
// off-axis in the middle (deflection linear in the ray's height, eps = -G r,
// G ~ 2 K c (Z1 + Z2)), and light enters and leaves through ambient air.
struct CalibrationLens {
  double K = 2.3e-4;             // m^3/kg
  double Rho0 = 1.2;             // kg/m^3
  double C = 8361.0;             // kg/m^3 per m^2: G about 0.1 1/m
  double R1 = 10e-3, R2 = 16e-3; // m
  double Z1 = 10e-3, Z2 = 16e-3; // m
  int N = 64;
  double HalfWidth = 20e-3; // m

  double Radial(double r) const {
    const double d = this->R2 - this->R1;
    const double p0 = this->C * this->R1 * d; // value at R1: a gentle blend
    if (r <= this->R1) {
      return p0 + this->C * (this->R1 * this->R1 - r * r);
    }
    if (r >= this->R2) {
      return 0.0;
    }
    const double t = (r - this->R1) / d, t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
    const double h0 = 1 - 10 * t3 + 15 * t4 - 6 * t5, h1 = t - 6 * t3 + 8 * t4 - 3 * t5,
                 h2 = 0.5 * (t2 - 3 * t3 + 3 * t4 - t5);
    return p0 * h0 + d * (-2 * this->C * this->R1) * h1 + d * d * (-2 * this->C) * h2;
  }
  double Axial(double z) const {
    const double t = std::clamp((std::fabs(z) - this->Z1) / (this->Z2 - this->Z1), 0.0, 1.0);
    return 1 - t * t * t * (10 - 15 * t + 6 * t * t);
  }
};

vtkSmartPointer<vtkImageData> MakeCalibrationLens(const CalibrationLens& lens) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  const int n = lens.N;
  const double h = 2 * lens.HalfWidth / (n - 1), lo = -lens.HalfWidth;
  image->SetDimensions(n, n, n);
  image->SetSpacing(h, h, h);
  image->SetOrigin(lo, lo, lo);
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  rho->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  vtkIdType id = 0;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i, ++id) {
        const double x = lo + i * h, y = lo + j * h, z = lo + k * h;
        rho->SetValue(id, lens.Rho0 + lens.Axial(z) * lens.Radial(std::hypot(x, y)));
      }
    }
  }
  image->GetPointData()->AddArray(rho);
  return image;
}

vtkSmartPointer<vtkSchlierenImageFilter> MakeSchlierenFilter(vtkImageData* input,
                                                             const CalibrationLens& lens) {
  auto f = MakeFilter(input);
  f->SetModeToSchlieren();
  f->SetGladstoneDaleCoefficient(lens.K);
  f->SetImageResolution(81, 81);
  f->SetFocalLength(1.0);
  f->SetSourceSize(1e-3);
  return f;
}

// One pixel of a schlieren film with its source-plane map.
struct SchlierenPixel {
  double U, V;   // image coordinates, m
  double E;      // irradiance
  double Eps[2]; // deflection towards +u, +v, rad
};

std::vector<SchlierenPixel> Pixels(vtkSchlierenImageFilter* f) {
  std::vector<SchlierenPixel> pixels;
  vtkImageData* film = f->GetOutput(0);
  vtkImageData* map = f->GetOutput(1);
  vtkFloatArray* irradiance = Irradiance(film);
  auto* deflection = vtkFloatArray::SafeDownCast(map->GetPointData()->GetArray("Deflection"));
  if (!irradiance || !deflection ||
      deflection->GetNumberOfTuples() != irradiance->GetNumberOfTuples()) {
    return pixels;
  }
  const int axis = f->GetViewAxis() / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
  for (vtkIdType id = 0; id < film->GetNumberOfPoints(); ++id) {
    double p[3];
    film->GetPoint(id, p);
    pixels.push_back(
        {p[u],
         p[v],
         irradiance->GetValue(id),
         {deflection->GetTypedComponent(id, 0), deflection->GetTypedComponent(id, 1)}});
  }
  return pixels;
}

// Least-squares line y = a + b x; returns the RMS residual.
double FitLine(const std::vector<double>& x, const std::vector<double>& y, double& a, double& b) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  a = (sy - b * sx) / n;
  double sq = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sq += std::pow(y[k] - a - b * x[k], 2);
  }
  return std::sqrt(sq / n);
}

// Knife edge on the calibration lens: the undisturbed background is 1 - c;
// the contrast C = I / (1 - c) - 1 is a ramp along the edge normal whose slope
// is f2 (d eps_n / d q) / a, a = (1 - c) h, with d eps_n / d q taken from the
// filter's own Deflection map; past C = -1 it saturates (no light).
void SchlierenKnifeEdge(double angleDeg, int view) {
  const CalibrationLens lens;
  vtkSmartPointer<vtkImageData> input = MakeCalibrationLens(lens);
  const double f2 = 1.0, h = 1e-3, c = 0.4, a = (1 - c) * h;
  auto f = MakeSchlierenFilter(input, lens);
  f->SetViewAxis(view);
  f->SetCutoffShapeToKnifeEdge();
  f->SetKnifeEdgeAngle(angleDeg);
  f->SetCutoff(c);
  f->SetSourceShapeToSlit();
  f->SetSourceModelToAnalytic();
  const auto start = std::chrono::steady_clock::now();
  f->Update();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<SchlierenPixel> pixels = Pixels(f);
  const std::string label = "knife " + std::to_string(static_cast<int>(angleDeg)) + " deg, " +
                            (view == vtkSchlierenImageFilter::PLUS_Z ? "+Z" : "-Z");
  EXPECT_TRUE(!pixels.empty()) << label + ": film and Deflection map";
  if (pixels.empty()) {
    return;
  }
  const double angle = angleDeg * kPi / 180;
  const double nu = -std::sin(angle), nv = std::cos(angle); // the open side's normal
  const double saturated = c / (1 - c);
  double background = 0, worstBackground = 0, worstDark = 0;
  int backgroundCount = 0, darkCount = 0;
  std::vector<double> q, contrast, epsN;
  for (const SchlierenPixel& p : pixels) {
    const double r = std::hypot(p.U, p.V), C = p.E / (1 - c) - 1;
    const double en = p.Eps[0] * nu + p.Eps[1] * nv, predicted = f2 * en / a;
    if (r > lens.R2 + 2e-3) {
      background += p.E;
      ++backgroundCount;
      worstBackground = std::max(worstBackground, std::fabs(p.E - (1 - c)));
    } else if (r < lens.R1 - 1e-3 && predicted > -0.8 && predicted < 0.8 * saturated) {
      q.push_back(p.U * nu + p.V * nv);
      contrast.push_back(C);
      epsN.push_back(en);
    } else if (r < lens.R1 && predicted < -1.3) {
      worstDark = std::max(worstDark, std::fabs(C + 1));
      ++darkCount;
    }
  }
  background /= std::max(1, backgroundCount);
  double c0 = 0, slope = 0, e0 = 0, gradient = 0;
  const double rms = FitLine(q, contrast, c0, slope);
  FitLine(q, epsN, e0, gradient);
  const double expected = f2 * gradient / a, error = slope / expected - 1;
  std::cout << label << ": background " << background << " over " << backgroundCount
            << " pixels (1 - Cutoff = " << 1 - c << ", worst |I - (1 - c)| " << worstBackground
            << "); deflection gradient " << gradient << " rad/m; contrast slope " << slope
            << " 1/m over " << q.size() << " pixels, f2 grad / a = " << expected
            << ", relative error " << error << ", offset " << c0 << ", RMS residual " << rms
            << "; saturated " << darkCount << " pixels, worst |C + 1| " << worstDark << "; "
            << seconds << " s\n";
  EXPECT_TRUE(backgroundCount > 100 && worstBackground < 5e-5) << label + ": background 1 - Cutoff";
  EXPECT_TRUE(q.size() > 200) << label + ": pixels on the ramp";
  // A converging lens deflects towards the axis, so eps_n falls along the
  // normal and the knife darkens the normal's side: C falls with q.
  EXPECT_TRUE(gradient < 0 && slope < 0) << label + ": contrast falls towards the edge normal";
  EXPECT_TRUE(std::fabs(error) < 0.01) << label + ": slope within 1% of f2 grad / a";
  EXPECT_TRUE(std::fabs(c0) < 0.01 && rms < 0.01) << label + ": a straight ramp through 0";
  EXPECT_TRUE(darkCount > 50 && worstDark < 1e-6) << label + ": saturated at C = -1";

  // The sign, in words: angle 0 blocks from -v, so +v (where the lens sends
  // light towards -v) is dark; angle 90 blocks from +u, so +u (light sent
  // towards -u) is bright.
  auto at = [&](double u, double v) {
    double best = 1e300, e = 0;
    for (const SchlierenPixel& p : pixels) {
      const double d = std::hypot(p.U - u, p.V - v);
      if (d < best) {
        best = d;
        e = p.E;
      }
    }
    return e / (1 - c) - 1;
  };
  const double d = 3e-3;
  if (angleDeg == 0) {
    std::cout << label << ": C at v = +3 mm " << at(0, d) << ", at v = -3 mm " << at(0, -d) << "\n";
    EXPECT_TRUE(at(0, d) < -0.3 && at(0, -d) > 0.3) << label + ": +v dark, -v bright";
  } else if (angleDeg == 90) {
    std::cout << label << ": C at u = +3 mm " << at(d, 0) << ", at u = -3 mm " << at(-d, 0) << "\n";
    EXPECT_TRUE(at(d, 0) > 0.3 && at(-d, 0) < -0.3) << label + ": +u bright, -u dark";
  }
}

// Dark field: a circular stop larger than the circular source's image blocks
// all undisturbed light; elsewhere the film shows the passing share of the
// shifted source image, predicted from the Deflection map.
void SchlierenDarkField() {
  const CalibrationLens lens;
  vtkSmartPointer<vtkImageData> input = MakeCalibrationLens(lens);
  const double f2 = 1.0, h = 1e-3, D = 1.2e-3;
  auto f = MakeSchlierenFilter(input, lens);
  f->SetCutoffShapeToCircularStop();
  f->SetStopDiameter(D);
  f->SetSourceShapeToCircle();
  f->SetSourceSize(h);
  f->Update();
  const std::vector<SchlierenPixel> pixels = Pixels(f);
  EXPECT_TRUE(!pixels.empty()) << "dark field: film and Deflection map";
  if (pixels.empty()) {
    return;
  }
  double undisturbed = 0, brightest = 0, worst = 0;
  int undisturbedCount = 0;
  for (const SchlierenPixel& p : pixels) {
    const double r = std::hypot(p.U, p.V);
    brightest = std::max(brightest, p.E);
    if (r > lens.R2 + 2e-3) {
      undisturbed = std::max(undisturbed, p.E);
      ++undisturbedCount;
    } else {
      const double shift = f2 * std::hypot(p.Eps[0], p.Eps[1]);
      const double passing =
          1 - schlieren::diskLensArea(0.5 * h, 0.5 * D, shift) / (kPi * 0.25 * h * h);
      worst = std::max(worst, std::fabs(p.E - passing));
    }
  }
  std::cout << "dark field: brightest undisturbed pixel " << undisturbed << " over "
            << undisturbedCount << " pixels; brightest pixel " << brightest
            << "; worst |I - passing fraction| " << worst << "\n";
  EXPECT_TRUE(undisturbedCount > 100 && undisturbed == 0)
      << "dark field: undisturbed light stopped";
  EXPECT_TRUE(brightest > 0.5) << "dark field: the lens's deflected light passes";
  // The pixel-centre prediction misses the variation across a pixel where the
  // source image straddles the stop's rim.
  EXPECT_TRUE(worst < 0.05) << "dark field: passing fraction of the shifted source (within 0.05)";
}

// The presets reach the thin-lens law; they ignore the Custom numerics, and
// Custom uses them.
void AccuracyPresets() {
  VolumeSpec spec;
  vtkSmartPointer<vtkImageData> input = MakeVolume(spec);
  const double k = 2.3e-4, screen = 1.0;
  const double expected = ThinLensCentre(k, spec.Bumps.front(), screen);
  const char* names[] = {"Draft", "Standard", "Reference", "Custom"};
  auto render = [&](int accuracy, double stepSize) {
    auto f = MakeFilter(input);
    f->SetGladstoneDaleCoefficient(k);
    f->SetImageResolution(101, 101);
    f->SetScreenDistance(screen);
    f->SetAccuracy(accuracy);
    f->SetStepSize(stepSize);
    f->Update();
    std::vector<float> e;
    if (vtkFloatArray* irradiance = Irradiance(f->GetOutput(0))) {
      e.assign(irradiance->GetPointer(0),
               irradiance->GetPointer(0) + irradiance->GetNumberOfTuples());
    }
    return e;
  };
  std::vector<float> standard;
  for (int a = vtkSchlierenImageFilter::DRAFT; a <= vtkSchlierenImageFilter::CUSTOM; ++a) {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<float> e = render(a, 0.5);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (e.size() != 101u * 101u) {
      ADD_FAILURE() << std::string(names[a]) + ": rendered";
      continue;
    }
    const double error = e[50 * 101 + 50] / expected - 1;
    std::cout << names[a] << ": centre irradiance relative error " << error << ", " << seconds
              << " s\n";
    EXPECT_TRUE(std::fabs(error) < 0.01) << std::string(names[a]) + ": thin-lens law within 1%";
    if (a == vtkSchlierenImageFilter::STANDARD) {
      standard = e;
    }
  }
  EXPECT_TRUE(render(vtkSchlierenImageFilter::STANDARD, 10.0) == standard)
      << "Standard ignores Step Size";
  EXPECT_TRUE(render(vtkSchlierenImageFilter::CUSTOM, 10.0) !=
              render(vtkSchlierenImageFilter::CUSTOM, 0.5))
      << "Custom uses Step Size";

  // The preset's numbers, as PrintSelf reports them from the core.
  const char* presets[] = {
      "Accuracy: Draft (tolerance 1e-05 rad, first step 2 cells, longest 8 cells, beam subdivision "
      "1, 64 source samples), beams refined adaptively to 0.1 within 2 levels",
      "Accuracy: Standard (tolerance 1e-07 rad, first step 1 cell, longest 1 cell, beam "
      "subdivision 2, 256 source samples), beams refined adaptively to 0.03 within 1 level",
      "Accuracy: Reference (tolerance 1e-09 rad, first step 1 cell, longest 1 cell, beam "
      "subdivision 4, 1024 source samples), beams refined adaptively to 0.003 within 2 levels",
      "Accuracy: Custom\n"};
  for (int a = vtkSchlierenImageFilter::DRAFT; a <= vtkSchlierenImageFilter::CUSTOM; ++a) {
    vtkNew<vtkSchlierenImageFilter> f;
    f->SetAccuracy(a);
    std::ostringstream os;
    f->Print(os);
    EXPECT_TRUE(os.str().find(presets[a]) != std::string::npos)
        << std::string("PrintSelf shows ") + presets[a];
  }
}

// Progress reaches 1 in steps; an abort from a progress observer leaves the
// outputs empty without an error, and the next update renders again.
void ProgressAndAbort() {
  VolumeSpec spec;
  spec.N = 32;
  vtkSmartPointer<vtkImageData> input = MakeVolume(spec);
  auto f = MakeFilter(input);
  f->SetImageResolution(64, 64);
  std::vector<double> reports;
  bool abortAt = false;
  vtkNew<vtkCallbackCommand> progress;
  struct State {
    std::vector<double>* Reports;
    bool* Abort;
  } state{&reports, &abortAt};
  progress->SetClientData(&state);
  progress->SetCallback([](vtkObject* caller, unsigned long, void* clientData, void* callData) {
    auto* s = static_cast<State*>(clientData);
    const double p = *static_cast<double*>(callData);
    s->Reports->push_back(p);
    if (*s->Abort && p > 0.3) {
      static_cast<vtkAlgorithm*>(caller)->SetAbortExecute(1);
    }
  });
  f->AddObserver(vtkCommand::ProgressEvent, progress);
  vtkNew<MessageObserver> errors;
  f->AddObserver(vtkCommand::ErrorEvent, errors);

  f->Update();
  const bool monotone = std::is_sorted(reports.begin(), reports.end());
  std::cout << "progress: " << reports.size() << " reports, last "
            << (reports.empty() ? -1 : reports.back()) << "\n";
  EXPECT_TRUE(reports.size() > 5 && monotone && Near(reports.back(), 1.0, 1e-12))
      << "progress: several increasing reports ending at 1";
  EXPECT_TRUE(Irradiance(f->GetOutput(0)) != nullptr) << "progress: rendered";

  reports.clear();
  abortAt = true;
  f->Modified();
  f->Update();
  EXPECT_TRUE(f->GetOutput(0)->GetNumberOfPoints() == 0 && !Irradiance(f->GetOutput(0)))
      << "abort: film empty";
  EXPECT_TRUE(f->GetOutput(1)->GetNumberOfPoints() == 0) << "abort: source-plane map empty";
  EXPECT_TRUE(errors->Messages.empty()) << "abort: no error";
  // The executive itself reports 1 when RequestData returns.
  const double reached = reports.size() > 1 ? reports[reports.size() - 2] : -1;
  std::cout << "abort: the render stopped at progress " << reached << "\n";
  EXPECT_TRUE(reached < 0.5) << "abort: the render stopped early";

  abortAt = false;
  f->SetAbortExecute(0);
  f->Modified();
  f->Update();
  EXPECT_TRUE(Irradiance(f->GetOutput(0)) != nullptr) << "abort: renders again afterwards";
}

// PrintSelf naming every field. The defaults themselves are checked against
// the plugin XML (TestSchlierenXml), their one list.
void PrintSelfNamesEveryField() {
  vtkNew<vtkSchlierenImageFilter> f;
  EXPECT_EQ(f->GetNumberOfOutputPorts(), 2) << "a film and a source-plane map";
  f->SetUpsampling(8);
  f->SetGradientToSpectral();
  f->SetDensitySourceToIdealGas();
  f->SetSpeciesCoefficients("AsH3 2.9e-4 77.95e-3");
  f->SetModeToSchlieren();
  f->SetCutoffShapeToAnnularStop();
  f->SetSourceSamples(1);
  f->SetWavelength(2e-6);
  f->SetViewAxisToMinusZ();
  f->AddMassFractionArray("Y_CH4");
  f->AddMassFractionArray("Y_H2");
  EXPECT_TRUE(f->GetNumberOfMassFractionArrays() == 2 &&
              std::string(f->GetMassFractionArray(1)) == "Y_H2" && !f->GetMassFractionArray(2))
      << "mass fraction list";
  f->BFECOn();
  std::ostringstream os;
  f->Print(os);
  for (const char* field : {"MassFractionArrays: Y_CH4 Y_H2",
                            "GladstoneDaleCoefficient",
                            "Wavelength",
                            "Mode",
                            "ViewAxis: -Z",
                            "ImageResolution: 0 0",
                            "ScreenDistance",
                            "LengthScale",
                            "BeamSubdivision",
                            "StepSize",
                            "StepTolerance",
                            "Integrator",
                            "BFEC: On",
                            "Sampling",
                            "Gradient: Spectral",
                            "Upsampling: 8",
                            "DensitySource: Ideal Gas",
                            "GasConstant: 287.05",
                            "BackgroundPressure: 0",
                            "SpeciesCoefficients: AsH3 2.9e-4 77.95e-3",
                            "Mode: Schlieren",
                            "Accuracy: Standard",
                            "FocalLength",
                            "CutoffShape: Annular Stop",
                            "KnifeEdgeAngle",
                            "Cutoff: 0.5",
                            "StopDiameter",
                            "StopInnerDiameter",
                            "SourceShape: Slit",
                            "SourceSize",
                            "SourceModel: Analytic",
                            "SourceSamples: 1",
                            "LensModel: Ideal",
                            "LensDistance",
                            "LensRadius1",
                            "LensRadius2",
                            "LensThickness",
                            "GlassIndex",
                            "LensAperture"}) {
    EXPECT_TRUE(os.str().find(field) != std::string::npos)
        << std::string("PrintSelf shows ") + field;
  }
  f->ClearMassFractionArrays();
  EXPECT_TRUE(f->GetNumberOfMassFractionArrays() == 0) << "mass fraction list cleared";
}

void ExpectRefused(vtkImageData* input, vtkSchlierenImageFilter* f,
                   const std::vector<std::string>& fragments) {
  schlierentest::ExpectRefused(f, fragments, input->GetPointData()->GetArray("rho"));
}

vtkSmartPointer<vtkImageData> SmallVolume() {
  VolumeSpec spec;
  spec.N = 12;
  return MakeVolume(spec);
}

// Every setting out of range is stored as given (no clamp) and refused at
// update, with a message naming the property and the value.
void OutOfRange() {
  using Setter = void (*)(vtkSchlierenImageFilter*);
  // What a setting needs before it is read: the mode or the Custom accuracy.
  const Setter asIs = [](vtkSchlierenImageFilter*) {};
  const Setter custom = [](vtkSchlierenImageFilter* f) { f->SetAccuracyToCustom(); };
  const Setter schlieren = [](vtkSchlierenImageFilter* f) { f->SetModeToSchlieren(); };
  const Setter interferometry = [](vtkSchlierenImageFilter* f) { f->SetModeToInterferometry(); };
  const Setter bos = [](vtkSchlierenImageFilter* f) { f->SetModeToBackgroundOrientedSchlieren(); };
  struct Case {
    const char* property;
    const char* value; // as the message prints it
    Setter needs;
    Setter set;
  };
  const Case cases[] = {
      {"Upsampling", "20", asIs, [](vtkSchlierenImageFilter* f) { f->SetUpsampling(20); }},
      {"Upsampling", "0", asIs, [](vtkSchlierenImageFilter* f) { f->SetUpsampling(0); }},
      {"Gradient", "5", asIs, [](vtkSchlierenImageFilter* f) { f->SetGradient(5); }},
      {"Mode", "7", asIs, [](vtkSchlierenImageFilter* f) { f->SetMode(7); }},
      {"ViewAxis", "17", asIs, [](vtkSchlierenImageFilter* f) { f->SetViewAxis(17); }},
      {"Wavelength", "1", asIs, [](vtkSchlierenImageFilter* f) { f->SetWavelength(1.0); }},
      {"Wavelength", "nan", asIs,
       [](vtkSchlierenImageFilter* f) { f->SetWavelength(std::nan("")); }},
      {"LengthScale", "0", asIs, [](vtkSchlierenImageFilter* f) { f->SetLengthScale(0); }},
      {"LengthScale", "-1", asIs, [](vtkSchlierenImageFilter* f) { f->SetLengthScale(-1); }},
      {"LengthScale", "nan", asIs,
       [](vtkSchlierenImageFilter* f) { f->SetLengthScale(std::nan("")); }},
      {"ScreenDistance", "inf", asIs,
       [](vtkSchlierenImageFilter* f) { f->SetScreenDistance(HUGE_VAL); }},
      {"GladstoneDaleCoefficient", "-0.0002", asIs,
       [](vtkSchlierenImageFilter* f) { f->SetGladstoneDaleCoefficient(-2e-4); }},
      {"GasConstant", "0", asIs, [](vtkSchlierenImageFilter* f) { f->SetGasConstant(0); }},
      {"Accuracy", "9", asIs, [](vtkSchlierenImageFilter* f) { f->SetAccuracy(9); }},
      {"StepSize", "100", custom, [](vtkSchlierenImageFilter* f) { f->SetStepSize(100); }},
      {"StepTolerance", "0.5", custom,
       [](vtkSchlierenImageFilter* f) { f->SetStepTolerance(0.5); }},
      {"LongestStep", "0.5", custom, [](vtkSchlierenImageFilter* f) { f->SetLongestStep(0.5); }},
      {"LongestStep", "9", custom, [](vtkSchlierenImageFilter* f) { f->SetLongestStep(9); }},
      {"BeamSubdivision", "0", custom,
       [](vtkSchlierenImageFilter* f) { f->SetBeamSubdivision(0); }},
      {"SourceSamples", "1000000", custom,
       [](vtkSchlierenImageFilter* f) { f->SetSourceSamples(1000000); }},
      {"RefinementTolerance", "0", custom,
       [](vtkSchlierenImageFilter* f) { f->SetRefinementTolerance(0); }},
      {"MaxRefinementLevels", "13", custom,
       [](vtkSchlierenImageFilter* f) { f->SetMaxRefinementLevels(13); }},
      {"BeamRefinement", "5", custom, [](vtkSchlierenImageFilter* f) { f->SetBeamRefinement(5); }},
      {"CutoffShape", "9", schlieren, [](vtkSchlierenImageFilter* f) { f->SetCutoffShape(9); }},
      {"SourceSize", "0", schlieren, [](vtkSchlierenImageFilter* f) { f->SetSourceSize(0); }},
      {"FocalLength", "-1", schlieren, [](vtkSchlierenImageFilter* f) { f->SetFocalLength(-1); }},
      {"LensDistance", "-1", schlieren, [](vtkSchlierenImageFilter* f) { f->SetLensDistance(-1); }},
      {"GradedWidth", "0", schlieren,
       [](vtkSchlierenImageFilter* f) {
         f->SetCutoffShapeToGradedFilter();
         f->SetGradedWidth(0);
       }},
      {"ColourWheelRadius", "-0.001", schlieren,
       [](vtkSchlierenImageFilter* f) {
         f->SetCutoffShapeToColourWheel();
         f->SetColourWheelRadius(-1e-3);
       }},
      {"ReferenceTilt", "0.5", interferometry,
       [](vtkSchlierenImageFilter* f) { f->SetReferenceTilt(0.5, 0); }},
      {"BackgroundDistance", "0", bos,
       [](vtkSchlierenImageFilter* f) { f->SetBackgroundDistance(0); }},
      {"BackgroundDistance", "1e-05", bos,
       [](vtkSchlierenImageFilter* f) { f->SetBackgroundDistance(1e-5); }}, // inside the volume
      {"DotSize", "-1", bos, [](vtkSchlierenImageFilter* f) { f->SetDotSize(-1); }},
      {"DotDensity", "2", bos, [](vtkSchlierenImageFilter* f) { f->SetDotDensity(2); }},
      {"PatternSeed", "-3", bos, [](vtkSchlierenImageFilter* f) { f->SetPatternSeed(-3); }},
      {"BackgroundImage", "cannot be opened", bos,
       [](vtkSchlierenImageFilter* f) { f->SetBackgroundImage("/nonexistent/background.png"); }},
  };
  for (const Case& c : cases) {
    vtkSmartPointer<vtkImageData> input = SmallVolume();
    auto f = MakeFilter(input);
    f->SetImageResolution(16, 16);
    c.needs(f);
    c.set(f);
    SCOPED_TRACE(std::string("out of range ") + c.property + " = " + c.value);
    ExpectRefused(input, f, {c.property, c.value});
  }
  // Stored as given: a getter returns what was set.
  vtkNew<vtkSchlierenImageFilter> f;
  f->SetUpsampling(20);
  f->SetWavelength(1.0);
  f->SetSourceSamples(0);
  f->SetGladstoneDaleCoefficient(-1);
  EXPECT_TRUE(f->GetUpsampling() == 20 && f->GetWavelength() == 1.0 && f->GetSourceSamples() == 0 &&
              f->GetGladstoneDaleCoefficient() == -1)
      << "settings are stored as given, not clamped";
}

// A small bump, a 16 x 16 film: each case spoils one thing and expects the
// filter to refuse it.
class FilterRefuses : public ::testing::Test {
protected:
  void ExpectRefused(const std::vector<std::string>& fragments) {
    ::ExpectRefused(this->Input, this->F, fragments);
  }
  // The schlieren bench, for the cases of a bench that cannot exist (reported
  // before anything is traced).
  void Schlieren() { this->F->SetModeToSchlieren(); }

  vtkSmartPointer<vtkImageData> Input = SmallVolume();
  vtkSmartPointer<vtkSchlierenImageFilter> F = MakeFilter(this->Input);
  void SetUp() override { this->F->SetImageResolution(16, 16); }
};

} // namespace

const double kAirK = 2.3e-4; // m^3/kg

TEST(Filter, ThinLensOnPointData) {
  ThinLens(VolumeSpec{}, kAirK, Coefficient::Given, "point data");
}

TEST(Filter, ThinLensOnCellData) {
  VolumeSpec spec;
  spec.CellData = true;
  ThinLens(spec, kAirK, Coefficient::Given, "cell data");
}

TEST(Filter, ThinLensInMillimetres) {
  VolumeSpec spec;
  spec.LengthScale = 1e-3;
  ThinLens(spec, kAirK, Coefficient::Given, "millimetres");
}

TEST(Filter, ThinLensOfAirAsSpecies) {
  const double mix = 0.7670 * schlieren::gladstoneDaleCoefficient("N2", 532e-9) +
                     0.2330 * schlieren::gladstoneDaleCoefficient("O2", 532e-9);
  ThinLens(VolumeSpec{}, mix, Coefficient::Species, "species");
}

TEST(Filter, ThinLensWithTheDefaultAirCoefficient) {
  ThinLens(VolumeSpec{}, schlieren::GladstoneDaleMixture::airCoefficient(532e-9),
           Coefficient::Default, "default air");
}

TEST(Filter, PlacesTheFilmOfAnExtentNotStartingAtZero) {
  NonZeroExtent();
}
TEST(Filter, PlacesTheFilmForEveryViewAxis) {
  ViewAxes();
}
TEST(Filter, MatchesTheBaselineImage) {
  Baseline();
}
TEST(Filter, KnifeEdgeAt0DegreesIsARampOfTheDeflection) {
  SchlierenKnifeEdge(0, vtkSchlierenImageFilter::PLUS_Z);
}
TEST(Filter, KnifeEdgeAt90DegreesIsARampOfTheDeflection) {
  SchlierenKnifeEdge(90, vtkSchlierenImageFilter::PLUS_Z);
}
TEST(Filter, KnifeEdgeViewedAlongMinusZ) {
  SchlierenKnifeEdge(0, vtkSchlierenImageFilter::MINUS_Z);
}
TEST(Filter, DarkFieldPassesOnlyDeflectedLight) {
  SchlierenDarkField();
}
TEST(Filter, AccuracyPresetsReachTheThinLensLaw) {
  AccuracyPresets();
}
TEST(Filter, ReportsProgressAndStopsOnAbort) {
  ProgressAndAbort();
}
TEST(Filter, PrintSelfNamesEveryField) {
  PrintSelfNamesEveryField();
}
TEST(Filter, TreatsBlankedPointsAsOutsideTheData) {
  UniformGridBlanking();
}
TEST(Filter, RendersTheSameImageFarFromTheOrigin) {
  FarFromOrigin();
}
TEST(Filter, RefusesEverySettingOutOfRangeAtUpdate) {
  OutOfRange();
}

TEST_F(FilterRefuses, NoDensityArraySelected) {
  // Unset, the density is looked for by name: "rho" would be found.
  vtkSmartPointer<vtkImageData> input = SmallVolume();
  input->GetPointData()->GetArray("rho")->SetName("pressure");
  this->F = vtkSmartPointer<vtkSchlierenImageFilter>::New();
  this->F->SetInputData(input);
  this->F->SetImageResolution(16, 16);
  schlierentest::ExpectRefused(this->F, {"No density array selected", "pressure (point data)"},
                               input->GetPointData()->GetArray("pressure"));
}

TEST_F(FilterRefuses, AMissingDensityArray) {
  this->F->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "density");
  this->ExpectRefused({"'density'", "not found"});
}

TEST_F(FilterRefuses, AMultiComponentDensity) {
  vtkNew<vtkDoubleArray> v;
  v->SetNumberOfComponents(3);
  AddPointArray(this->Input, v, "velocity", 1.0);
  this->F->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "velocity");
  this->ExpectRefused({"'velocity'", "3 components"});
}

TEST_F(FilterRefuses, AnUnknownSpecies) {
  vtkNew<vtkFloatArray> y;
  AddPointArray(this->Input, y, "Y_XYZ", 0.1);
  this->F->AddMassFractionArray("Y_XYZ");
  this->ExpectRefused({"'Y_XYZ'", "unknown species"});
}

TEST_F(FilterRefuses, AMissingMassFraction) {
  this->F->AddMassFractionArray("Y_CH4");
  this->ExpectRefused({"'Y_CH4'", "not found"});
}

TEST_F(FilterRefuses, ANaNDensity) {
  this->Input->GetPointData()->GetArray("rho")->SetTuple1(77, std::nan(""));
  this->ExpectRefused({"'rho'", "77"});
}

TEST_F(FilterRefuses, AnInfiniteDensity) {
  this->Input->GetPointData()->GetArray("rho")->SetTuple1(77, HUGE_VAL);
  this->ExpectRefused({"'rho'", "77"});
}

TEST_F(FilterRefuses, ANegativeDensity) {
  this->Input->GetPointData()->GetArray("rho")->SetTuple1(123, -0.5);
  this->ExpectRefused({"'rho'", "123", "-0.5"});
}

TEST_F(FilterRefuses, ANonPositiveIndex) {
  // Mass fractions may be any finite number; this one drives n below zero.
  vtkNew<vtkFloatArray> y;
  AddPointArray(this->Input, y, "Y_CH4", -1e4);
  this->F->AddMassFractionArray("Y_CH4");
  this->ExpectRefused({"n = "});
}

TEST_F(FilterRefuses, AFilmLargerThanTheMemory) {
  this->F->SetImageResolution(65536, 65536);
  this->ExpectRefused({"GB", "65536 x 65536"});
}

// Neither a dataset nor a composite: refused by name, with the filter that
// converts it, and the outputs left empty.
TEST(FilterRefusesInput, ATableOrAHyperTreeGrid) {
  vtkNew<vtkTable> table;
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  rho->SetNumberOfValues(4);
  rho->Fill(1.2);
  table->AddColumn(rho);
  vtkNew<vtkHyperTreeGrid> htg;
  for (vtkDataObject* input : std::initializer_list<vtkDataObject*>{table, htg}) {
    vtkNew<vtkSchlierenImageFilter> f;
    f->SetInputData(input);
    f->SetImageResolution(8, 8);
    schlierentest::ExpectRefused(
        f, {std::string("input of type ") + input->GetClassName() + " is not supported",
            input == table.Get() ? "Table To Structured Grid" : "Hyper Tree Grid To Dual Grid"});
  }
}

TEST_F(FilterRefuses, ANegativeResolution) {
  this->F->SetImageResolution(-1, 16);
  this->ExpectRefused({"ImageResolution", "-1 x 16", "0 for a side that follows"});
}

TEST_F(FilterRefuses, AnAutomaticSideBeyondTheLargest) {
  // 65536 along u on a window 4 times as tall: v would be 4 x 65536 for
  // square pixels.
  this->F->SetImageWindow(0, 0, 1, 4);
  this->F->SetImageResolution(65536, 0);
  this->ExpectRefused({"ImageResolution 65536 x 0", "square pixels", "more than 65536"});
}

TEST_F(FilterRefuses, ThreeSamplesAlongTheView) {
  // An integer density array (any numeric type is read).
  this->Input = vtkSmartPointer<vtkImageData>::New();
  this->Input->SetExtent(0, 11, 0, 11, 0, 2);
  vtkNew<vtkShortArray> rho;
  AddPointArray(this->Input, rho, "rho", 1);
  this->F->SetInputData(this->Input);
  this->ExpectRefused({"3 samples along z"});
}

TEST_F(FilterRefuses, AZeroSourceSize) {
  this->Schlieren();
  this->F->SetSourceSize(0);
  this->ExpectRefused({"SourceSize", "0"});
}

TEST_F(FilterRefuses, ACutoffOutsideZeroToOne) {
  this->Schlieren();
  this->F->SetCutoff(1.5);
  this->ExpectRefused({"cutoff", "[0, 1]", "1.5"});
}

TEST_F(FilterRefuses, AZeroFocalLength) {
  this->Schlieren();
  this->F->SetFocalLength(0);
  this->ExpectRefused({"FocalLength", "0"});
}

TEST_F(FilterRefuses, AnAnnularStopWiderInsideThanOutside) {
  this->Schlieren();
  this->F->SetCutoffShapeToAnnularStop();
  this->F->SetStopInnerDiameter(3e-3); // larger than the outer one
  this->ExpectRefused({"annular stop", "outer diameter > inner diameter"});
}

TEST_F(FilterRefuses, ADivergingThickLens) {
  this->Schlieren();
  this->F->SetLensModelToThick();
  this->F->SetLensRadius1(-0.5);
  this->F->SetLensRadius2(0.5);
  this->ExpectRefused({"thick lens", "does not converge"});
}

// Each message names the property and prints the value as given, to the
// digits that tell it from the limit.
TEST_F(FilterRefuses, ValuesJustPastTheirLimitsReadAsGiven) {
  this->F->SetModeToInterferometry();
  this->F->SetReferenceTilt(0.1000001, 0);
  this->ExpectRefused({"ReferenceTilt", "got 0.1000001 0"});
}

TEST_F(FilterRefuses, ACutoffJustPastOne) {
  this->Schlieren();
  this->F->SetCutoff(1.0000001);
  this->ExpectRefused({"Cutoff", "got 1.0000001"});
}

TEST_F(FilterRefuses, AThickLensOfGlassIndexOne) {
  this->Schlieren();
  this->F->SetLensModelToThick();
  this->F->SetGlassIndex(1.0);
  this->ExpectRefused({"GlassIndex", "> 1", "got 1"});
}

TEST_F(FilterRefuses, AThickLensOfNoThickness) {
  this->Schlieren();
  this->F->SetLensModelToThick();
  this->F->SetLensThickness(-1e-3);
  this->ExpectRefused({"LensThickness", "> 0 m", "got -0.001"});
}

TEST_F(FilterRefuses, AnImageWindowOfAstronomicalSize) {
  this->F->SetImageWindow(-1e300, -1e300, 1e300, 1e300);
  this->ExpectRefused({"ImageWindow", "-1e+300 .. 1e+300", "sensible size"});
}

// A background so far that the rays carried to it fail: a warning saying so.
TEST(FilterWarns, BosOfAFarBackgroundSaysTheLightFailed) {
  vtkSmartPointer<vtkImageData> input = SmallVolume();
  auto f = MakeFilter(input);
  f->SetImageResolution(16, 16);
  f->SetModeToBackgroundOrientedSchlieren();
  f->SetBackgroundDistance(1e300);
  vtkNew<MessageObserver> warnings;
  f->AddObserver(vtkCommand::WarningEvent, warnings);
  f->Update();
  vtkDataArray* budget = f->GetOutput(0)->GetFieldData()->GetArray("PowerBudget");
  ASSERT_TRUE(budget != nullptr);
  const double failed = budget->GetComponent(0, 5) / budget->GetComponent(0, 0);
  std::cout << "failed share " << failed << "\n";
  EXPECT_GT(failed, 0.01);
  EXPECT_TRUE(warnings->Saw("% of the light failed") && warnings->Saw("BackgroundDistance"))
      << "a warning naming the failed light and BackgroundDistance";
}

// Custom starts from the Standard preset: choosing it changes no pixel until a
// value is set. Fixed steps are one setting away, and BFEC asks for them.
TEST(Filter, CustomStartsFromTheStandardPreset) {
  vtkSmartPointer<vtkImageData> input = MakeVolume(VolumeSpec{});
  auto render = [&](vtkSchlierenImageFilter* f) {
    f->SetImageResolution(40, 40);
    f->SetScreenDistance(0.5);
    f->Update();
    vtkFloatArray* e = schlierentest::Irradiance(f->GetOutput());
    return std::vector<float>(e->GetPointer(0), e->GetPointer(0) + e->GetNumberOfValues());
  };
  auto standard = MakeFilter(input);
  const std::vector<float> preset = render(standard);
  auto custom = MakeFilter(input);
  custom->SetAccuracyToCustom();
  EXPECT_EQ(preset, render(custom)) << "Custom at its defaults renders Standard's bits";
  custom->SetStepTolerance(0.0); // fixed steps of 1 cell
  const std::vector<float> fixed = render(custom);
  EXPECT_NE(preset, fixed) << "StepTolerance 0: fixed steps, another film";
  custom->BFECOn();
  EXPECT_EQ(fixed.size(), render(custom).size()) << "BFEC with fixed steps renders";
  custom->SetStepTolerance(1e-7);
  schlierentest::ExpectRefused(custom, {"BFEC needs fixed steps", "StepTolerance"});
}

// CheckSettings runs the render's own range checks on the settings alone (no
// input needed): the batch renderer refuses a bad plan with it before any
// render.
TEST(Filter, ChecksSettingsWithoutRendering) {
  vtkNew<vtkSchlierenImageFilter> f;
  EXPECT_EQ("", f->CheckSettings());
  f->SetModeToSchlieren();
  EXPECT_EQ("", f->CheckSettings());
  f->SetCutoff(1.5);
  const std::string cutoff = f->CheckSettings();
  EXPECT_NE(std::string::npos, cutoff.find("Cutoff")) << cutoff;
  EXPECT_NE(std::string::npos, cutoff.find("[0, 1], got 1.5")) << cutoff;
  f->SetCutoff(0.5);
  f->SetFocalLength(-1.0);
  EXPECT_NE(std::string::npos, f->CheckSettings().find("FocalLength")) << f->CheckSettings();
  f->SetFocalLength(1.0);
  f->SetImageResolution(-1, 64);
  EXPECT_NE(std::string::npos, f->CheckSettings().find("ImageResolution")) << f->CheckSettings();
  f->SetImageResolution(0, 64); // u follows from v
  EXPECT_EQ("", f->CheckSettings());
  f->SetImageResolution(64, 64);
  EXPECT_EQ("", f->CheckSettings());
  // major.minor.patch
  const std::string version = f->GetVersion();
  EXPECT_EQ(2, std::count(version.begin(), version.end(), '.')) << version;
}

// The progress bar's label names each stage of the render as it runs (the
// Standard preset refines its beams), and is cleared once the render is done.
TEST(Filter, ProgressNamesEachStage) {
  VolumeSpec spec;
  spec.N = 24;
  vtkSmartPointer<vtkImageData> input = MakeVolume(spec);
  auto f = MakeFilter(input);
  f->SetImageResolution(32, 32);
  std::vector<std::string> stages;
  vtkNew<vtkCallbackCommand> progress;
  progress->SetClientData(&stages);
  progress->SetCallback([](vtkObject* caller, unsigned long, void* clientData, void*) {
    auto* seen = static_cast<std::vector<std::string>*>(clientData);
    const char* text = static_cast<vtkAlgorithm*>(caller)->GetProgressText();
    if (text && (seen->empty() || seen->back() != text)) {
      seen->push_back(text);
    }
  });
  f->AddObserver(vtkCommand::ProgressEvent, progress);
  f->Update();
  const std::vector<std::string> expected = {"building the medium", "tracing the light",
                                             "refining the beams", "depositing the beams"};
  std::string said;
  for (const std::string& s : stages) {
    said += "'" + s + "' ";
  }
  EXPECT_EQ(expected, stages) << said;
  EXPECT_EQ(nullptr, f->GetProgressText()) << "the label is cleared after the render";
}

// StepBudget bounds the ray steps a render may plan: a render over it is
// refused naming it, the same render passes once it is raised, and a budget
// out of its range is an error naming the range.
TEST(Filter, StepBudgetIsAProperty) {
  VolumeSpec spec;
  spec.N = 16;
  vtkSmartPointer<vtkImageData> input = MakeVolume(spec);
  auto f = MakeFilter(input);
  f->SetImageResolution(32, 32);
  EXPECT_EQ(1e10, f->GetStepBudget());
  f->SetStepBudget(1e4);
  schlierentest::ExpectRefused(
      f, {"more than its budget of 10000 (StepBudget)", "raise StepBudget"}, nullptr);
  f->SetStepBudget(1e8);
  const schlierentest::UpdateErrors passed = schlierentest::UpdateCollectingErrors(f);
  EXPECT_TRUE(passed.Filter.empty() && Irradiance(f->GetOutput(0)))
      << "a budget of 1e8 renders the 32 x 32 film";
  f->SetStepBudget(10);
  EXPECT_NE(std::string::npos, f->CheckSettings().find("StepBudget must be in 1000 .. 1e+15"))
      << f->CheckSettings();
}
