// A shadowgraph of a .vti density volume with vtkSchlierenImageFilter, from a
// program built against an installed Schlieren (Examples/CMakeLists.txt):
//
//   schlieren_render_vti <volume.vti> <shadowgraph.png> [density-array [screen-distance-m]]
//
// The light travels along +Y; the PNG has z up and x to the right (as
// Data/render_demo.py), 256 x 256 pixels, irradiance 0 .. 2 onto black ..
// white, so undisturbed light is mid-grey. Defaults: array "rho", 1 m.
#include "vtkSchlierenImageFilter.h"

#include "vtkDataObject.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkUnsignedCharArray.h"
#include "vtkXMLImageDataReader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>

int main(int argc, char* argv[]) {
  if (argc < 3) {
    std::cerr << "usage: " << argv[0]
              << " <volume.vti> <shadowgraph.png> [density-array [screen-distance-m]]\n";
    return EXIT_FAILURE;
  }
  const char* density = argc > 3 ? argv[3] : "rho";
  const double screenDistance = argc > 4 ? std::atof(argv[4]) : 1.0;

  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(argv[1]);
  vtkNew<vtkSchlierenImageFilter> filter;
  filter->SetInputConnection(reader->GetOutputPort());
  filter->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, density);
  filter->SetModeToShadowgraph();
  filter->SetViewAxisToPlusY();
  filter->SetImageResolution(256, 256);
  filter->SetScreenDistance(screenDistance); // m, from the volume's mid-plane
  filter->Update();

  // Output 0: the film, one layer thick along y; point array Irradiance.
  vtkImageData* film = filter->GetOutput(0);
  auto* irradiance = vtkFloatArray::SafeDownCast(film->GetPointData()->GetArray("Irradiance"));
  if (!irradiance) {
    std::cerr << "no image: the filter said why above\n";
    return EXIT_FAILURE;
  }
  // Viewed along +Y the image axes are (z, x) and VTK stores x fastest, so the
  // film's values in order are the rows of a picture with x across and z up.
  int dims[3];
  film->GetDimensions(dims);
  vtkNew<vtkUnsignedCharArray> grey;
  grey->SetName("grey");
  grey->SetNumberOfTuples(irradiance->GetNumberOfTuples());
  double sum = 0;
  for (vtkIdType id = 0; id < irradiance->GetNumberOfTuples(); ++id) {
    const double e = irradiance->GetValue(id);
    sum += e;
    grey->SetValue(id, static_cast<unsigned char>(std::clamp(std::lround(127.5 * e), 0L, 255L)));
  }
  vtkNew<vtkImageData> picture;
  picture->SetDimensions(dims[0], dims[2], 1);
  picture->GetPointData()->SetScalars(grey);
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(argv[2]);
  writer->SetInputData(picture);
  writer->Write();

  double range[2];
  irradiance->GetRange(range);
  std::cout << argv[2] << ": " << dims[0] << " x " << dims[2] << " pixels, irradiance " << range[0]
            << " .. " << range[1] << ", mean " << sum / irradiance->GetNumberOfTuples() << "\n";
  return writer->GetErrorCode() == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
