// Arrays found by name (an unset or Automatic selection takes rho, p, T by
// their names and never another quantity), and errors that leave the filter
// usable: reported once, outputs empty, the next update after a fix renders.
#include "FilterTestSupport.h"

#include "vtkAppendFilter.h"
#include "vtkCellData.h"
#include "vtkErrorCode.h"
#include "vtkPassThrough.h"
#include "vtkUnstructuredGrid.h"

#include <string>

using schlierentest::AddPointArray;
using schlierentest::BumpVolume;
using schlierentest::ExpectRefused;
using schlierentest::Irradiance;
using schlierentest::UpdateCollectingErrors;

namespace {

// An OpenFOAM-like set of point arrays on the density bump: p first (as the
// reader lists it), then T, U, rho (the bump), alphat and nut.
vtkSmartPointer<vtkImageData> OpenFoamLike(bool withRho = true) {
  vtkSmartPointer<vtkImageData> volume = BumpVolume<vtkDoubleArray>(24, 20e-3);
  vtkNew<vtkDoubleArray> rho;
  rho->DeepCopy(volume->GetPointData()->GetArray("rho"));
  volume->GetPointData()->RemoveArray("rho");
  vtkNew<vtkDoubleArray> p, T, U, alphat, nut;
  AddPointArray(volume, p, "p", 101325.0);
  AddPointArray(volume, T, "T", 300.0);
  U->SetNumberOfComponents(3);
  AddPointArray(volume, U, "U", 0.0);
  if (withRho) {
    volume->GetPointData()->AddArray(rho);
  }
  AddPointArray(volume, alphat, "alphat", 0.0);
  AddPointArray(volume, nut, "nut", 0.0);
  return volume;
}

vtkSmartPointer<vtkSchlierenImageFilter> Filter(vtkDataSet* input) {
  auto f = vtkSmartPointer<vtkSchlierenImageFilter>::New();
  f->SetInputData(input);
  f->SetImageResolution(24, 24);
  f->SetScreenDistance(1.0);
  return f;
}

// The largest difference between two films' irradiance; infinite when either
// is missing or they differ in size.
double Difference(vtkImageData* a, vtkImageData* b) {
  vtkFloatArray* ia = Irradiance(a);
  vtkFloatArray* ib = Irradiance(b);
  if (!ia || !ib || ia->GetNumberOfTuples() != ib->GetNumberOfTuples() ||
      ia->GetNumberOfTuples() == 0) {
    return HUGE_VAL;
  }
  double worst = 0;
  for (vtkIdType i = 0; i < ia->GetNumberOfTuples(); ++i) {
    worst = std::max(worst, std::fabs(double(ia->GetValue(i)) - ib->GetValue(i)));
  }
  return worst;
}

// The film of the density (or, through Ideal Gas, the pressure) `name` in
// `association`'s data; the temperature's too where `temperature` is set.
vtkSmartPointer<vtkImageData> FilmOf(vtkDataSet* input, int association, const char* name,
                                     bool idealGas = false, int temperature = -1) {
  auto f = Filter(input);
  if (idealGas) {
    f->SetDensitySourceToIdealGas();
    f->SetInputArrayToProcess(1, 0, 0, association, name);
    if (temperature >= 0) f->SetInputArrayToProcess(2, 0, 0, temperature, "T");
  } else {
    f->SetInputArrayToProcess(0, 0, 0, association, name);
  }
  const schlierentest::UpdateErrors errors = UpdateCollectingErrors(f);
  EXPECT_TRUE(errors.Filter.empty()) << (errors.Filter.empty() ? "" : errors.Filter[0]);
  auto film = vtkSmartPointer<vtkImageData>::New();
  film->DeepCopy(f->GetOutput(0));
  return film;
}

} // namespace

TEST(ArrayNames, UnsetDensityTakesRhoNotTheFirstArray) {
  vtkSmartPointer<vtkImageData> input = OpenFoamLike();
  vtkSmartPointer<vtkImageData> expected =
      FilmOf(input, vtkDataObject::FIELD_ASSOCIATION_POINTS, "rho");
  auto f = Filter(input);
  EXPECT_TRUE(UpdateCollectingErrors(f).Filter.empty()) << "unset Density: no error";
  EXPECT_TRUE(Difference(f->GetOutput(0), expected) == 0) << "unset Density: rho's film";
}

TEST(ArrayNames, AutomaticDensityTakesRho) {
  vtkSmartPointer<vtkImageData> input = OpenFoamLike();
  vtkSmartPointer<vtkImageData> expected =
      FilmOf(input, vtkDataObject::FIELD_ASSOCIATION_POINTS, "rho");
  auto f = Filter(input);
  // As the plugin's default sets it.
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS,
                            vtkSchlierenImageFilter::GetAutomaticArrayName());
  EXPECT_TRUE(UpdateCollectingErrors(f).Filter.empty()) << "Automatic: no error";
  EXPECT_TRUE(Difference(f->GetOutput(0), expected) == 0) << "Automatic: rho's film";
}

TEST(ArrayNames, NoDensityLikeArrayIsAnErrorListingTheArrays) {
  vtkSmartPointer<vtkImageData> input = OpenFoamLike(/*withRho=*/false);
  auto f = Filter(input);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS,
                            vtkSchlierenImageFilter::GetAutomaticArrayName());
  ExpectRefused(f, {"No density array selected", "p, T, U, alphat, nut", "named like a density",
                    "Ideal Gas"});
}

TEST(ArrayNames, IdealGasTakesPAndTByName) {
  vtkSmartPointer<vtkImageData> input = OpenFoamLike();
  auto automatic = Filter(input);
  automatic->SetDensitySourceToIdealGas();
  auto chosen = Filter(input);
  chosen->SetDensitySourceToIdealGas();
  chosen->SetInputArrayToProcess(1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "p");
  chosen->SetInputArrayToProcess(2, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "T");
  chosen->Update();
  EXPECT_TRUE(UpdateCollectingErrors(automatic).Filter.empty()) << "ideal gas by name: no error";
  EXPECT_TRUE(Difference(automatic->GetOutput(0), chosen->GetOutput(0)) == 0)
      << "ideal gas by name: p and T";
}

TEST(ArrayNames, NoTemperatureLikeArrayIsAnError) {
  vtkSmartPointer<vtkImageData> input = OpenFoamLike();
  input->GetPointData()->RemoveArray("T");
  auto f = Filter(input);
  f->SetDensitySourceToIdealGas();
  ExpectRefused(f, {"No temperature array selected", "named like a temperature", "rho"});
}

TEST(ArrayNames, TheDensityIsNoMassFraction) {
  vtkSmartPointer<vtkImageData> input = OpenFoamLike();
  for (const char* name : {"rho", "p", "T"}) {
    auto f = Filter(input);
    f->AddMassFractionArray(name);
    SCOPED_TRACE(name);
    ExpectRefused(f, {std::string("Mass fraction array '") + name + "'", "not a species"});
  }
}

TEST(Errors, ReportedOnceAndTheFixRendersAgain) {
  vtkSmartPointer<vtkImageData> input = OpenFoamLike();
  auto f = Filter(input);
  f->SetWavelength(1.0); // out of range
  // As ParaView asks: the film through a consumer, then the map by itself.
  vtkNew<vtkPassThrough> shown;
  shown->SetInputConnection(f->GetOutputPort(0));
  vtkNew<schlierentest::MessageObserver> errors;
  f->AddObserver(vtkCommand::ErrorEvent, errors);
  vtkNew<schlierentest::MessageObserver> failures;
  f->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, failures);
  shown->Update();
  f->Update(1);
  EXPECT_EQ(errors->Messages.size(), 1u) << "the error reported once for both ports";
  EXPECT_TRUE(errors->Saw("Wavelength")) << "the error names the property";
  EXPECT_TRUE(failures->Messages.empty()) << "no pipeline failure: the request counts as done";
  EXPECT_EQ(f->GetErrorCode(), static_cast<unsigned long>(vtkErrorCode::UserError))
      << "GetErrorCode tells scripts";
  EXPECT_EQ(f->GetOutput(0)->GetNumberOfPoints(), 0) << "the film empty";
  EXPECT_EQ(f->GetOutput(1)->GetNumberOfPoints(), 0) << "the map empty";
  f->SetWavelength(532e-9);
  shown->Update();
  EXPECT_EQ(errors->Messages.size(), 1u) << "fixed: no new error";
  EXPECT_EQ(f->GetErrorCode(), static_cast<unsigned long>(vtkErrorCode::NoError))
      << "fixed: no error code";
  EXPECT_EQ(f->GetOutput(0)->GetNumberOfPoints(), 24 * 24) << "fixed: a new film";
}

namespace {

// The OpenFOAM-like bump as an unstructured grid with its arrays twice, as
// the OpenFOAM reader gives them: the cells' (a uniform density, so its film
// is another) and the points'.
vtkSmartPointer<vtkUnstructuredGrid> BothAssociations(vtkImageData* volume) {
  vtkNew<vtkAppendFilter> append;
  append->SetInputData(volume);
  append->Update();
  auto ug = vtkSmartPointer<vtkUnstructuredGrid>::New();
  ug->DeepCopy(append->GetOutput());
  for (const char* name : {"rho", "p", "T"}) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(ug->GetNumberOfCells());
    a->FillValue(name[0] == 'r' ? 1.2 : name[0] == 'p' ? 101325.0 : 300.0);
    ug->GetCellData()->AddArray(a);
  }
  return ug;
}

} // namespace

// On an unstructured grid Automatic takes the cell data (the solver's own
// values), on an image the point data; an Automatic pressure beside a
// temperature chosen by hand is looked for in that one's data.
TEST(ArrayNames, AutomaticTakesAnUnstructuredGridsCellData) {
  vtkSmartPointer<vtkImageData> volume = OpenFoamLike();
  vtkSmartPointer<vtkUnstructuredGrid> ug = BothAssociations(volume);
  const char* automatic = vtkSchlierenImageFilter::GetAutomaticArrayName();
  const int points = vtkDataObject::FIELD_ASSOCIATION_POINTS,
            cells = vtkDataObject::FIELD_ASSOCIATION_CELLS;
  vtkSmartPointer<vtkImageData> byName = FilmOf(ug, points, automatic);
  EXPECT_EQ(Difference(byName, FilmOf(ug, cells, "rho")), 0) << "the cell rho's film";
  EXPECT_GT(Difference(byName, FilmOf(ug, points, "rho")), 1e-3) << "not the point rho's";
  EXPECT_EQ(Difference(FilmOf(volume, points, automatic), FilmOf(volume, points, "rho")), 0)
      << "an image: its point rho";
  // p Automatic, T the points': the points' p.
  EXPECT_EQ(Difference(FilmOf(ug, points, automatic, true, points),
                       FilmOf(ug, points, "p", true, points)),
            0);
}
