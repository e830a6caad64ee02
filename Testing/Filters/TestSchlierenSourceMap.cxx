// The source-plane map (output 1) only when something asks for it, and the
// index built slab by slab against the whole-volume route it replaces.
#include "FilterTestSupport.h"

#include "vtkCommand.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPassThrough.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"

#include <cmath>
#include <cstdlib>
#include <string>

namespace {

using namespace schlierentest;

// A 40^3 float density bump, 40 mm wide.
vtkSmartPointer<vtkImageData> Volume() {
  return BumpVolume<vtkFloatArray>(40, 20e-3);
}

vtkSmartPointer<vtkSchlierenImageFilter> Filter(vtkImageData* input) {
  auto f = vtkSmartPointer<vtkSchlierenImageFilter>::New();
  f->SetInputData(input);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "rho");
  f->SetModeToShadowgraph();
  f->SetImageResolution(48, 48);
  f->SetScreenDistance(0.5);
  return f;
}

// Counts the filter's executions.
struct Runs : vtkCommand {
  static Runs* New() { return new Runs; }
  void Execute(vtkObject*, unsigned long, void*) override { ++this->Count; }
  int Count = 0;
};

bool HasMap(vtkImageData* map) {
  return map->GetPointData()->GetArray("Deflection") && map->GetNumberOfPoints() == 48 * 48;
}

void OnlyWhenRequested() {
  vtkSmartPointer<vtkImageData> input = Volume();
  auto f = Filter(input);
  vtkNew<Runs> runs;
  f->AddObserver(vtkCommand::StartEvent, runs);
  vtkNew<vtkPassThrough> film;
  film->SetInputConnection(f->GetOutputPort(0));
  film->Update();
  EXPECT_TRUE(runs->Count == 1 && Irradiance(f->GetOutput(0))) << "film through port 0: one render";
  EXPECT_TRUE(f->GetOutput(1)->GetNumberOfPoints() == 0) << "nothing reads port 1: no map";
  f->Update(1);
  EXPECT_TRUE(runs->Count == 2 && HasMap(f->GetOutput(1)))
      << "port 1 asked for: rendered with the map";
  f->Update(1);
  film->Update();
  EXPECT_TRUE(runs->Count == 2) << "both outputs up to date: no further render";
  // A reader of port 1: the map comes with the film.
  vtkNew<vtkPassThrough> map;
  map->SetInputConnection(f->GetOutputPort(1));
  f->SetScreenDistance(0.4);
  film->Update();
  map->Update();
  EXPECT_TRUE(runs->Count == 3 && HasMap(f->GetOutput(1)))
      << "port 1 connected: one render, both outputs";
  // A plain Update() keeps both, as before.
  auto g = Filter(input);
  g->Update();
  EXPECT_TRUE(HasMap(g->GetOutput(1))) << "plain Update(): the map too";
}

// A valid mask of ones takes the whole-volume route to the same samples.
void SlabsMatchTheWholeVolume() {
  vtkSmartPointer<vtkImageData> input = Volume();
  auto slabs = Filter(input);
  slabs->Update();
  vtkSmartPointer<vtkImageData> masked = Volume();
  vtkNew<vtkUnsignedCharArray> valid;
  AddPointArray(masked, valid, "vtkValidPointMask", 1);
  auto whole = Filter(masked);
  whole->Update();
  vtkFloatArray* a = Irradiance(slabs->GetOutput(0));
  vtkFloatArray* b = Irradiance(whole->GetOutput(0));
  EXPECT_TRUE(a && b && a->GetNumberOfTuples() == b->GetNumberOfTuples()) << "both routes render";
  if (!a || !b) {
    return;
  }
  double worst = 0, range = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) {
    worst = std::max(worst, std::fabs(double(a->GetValue(i)) - double(b->GetValue(i))));
    range = std::max(range, std::fabs(double(b->GetValue(i)) - 1.0));
  }
  std::cout << "slabs against the whole volume: largest difference " << worst << " (contrast up to "
            << range << ")\n";
  EXPECT_TRUE(range > 0.05) << "the bump shows";
  EXPECT_TRUE(worst < 1e-5) << "slabs equal the whole volume to float round-off";
}

// A bad sample deep in the volume is named with its own (i, j, k).
void BadSampleNamed() {
  vtkSmartPointer<vtkImageData> input = Volume();
  auto* rho = vtkFloatArray::SafeDownCast(input->GetPointData()->GetArray("rho"));
  rho->SetValue((25 * 40 + 7) * 40 + 3, std::nanf(""));
  auto f = Filter(input);
  ExpectRefused(f, {"(i, j, k = 3, 7, 25)"}, rho);
}

} // namespace

TEST(FilterSourceMap, ComputedOnlyWhenRequested) {
  OnlyWhenRequested();
}
TEST(FilterSourceMap, SlabsMatchTheWholeVolume) {
  SlabsMatchTheWholeVolume();
}
TEST(FilterSourceMap, NamesABadSampleByItsIndex) {
  BadSampleNamed();
}
