#include "SchlierenBackgroundImage.h"

#include "SchlierenPngCheck.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGReader.h"
#include "vtkPointData.h"

#include "schlieren/support/Error.h"

#include <cmath>
#include <fstream>

namespace schlierenvtk {

schlieren::BackgroundPattern ReadBackgroundImage(const std::string& fileName) {
  auto refuse = [&](const std::string& why) -> schlieren::BackgroundPattern {
    throw schlieren::InvalidInput("BackgroundImage '" + fileName + "' " + why);
  };
  if (!std::ifstream(fileName).good()) {
    return refuse("cannot be opened");
  }
  // Checked whole first: libpng takes the process down on some broken files.
  const std::string problem = PngProblem(fileName);
  if (!problem.empty()) {
    return refuse(problem + " (give a whole PNG file, saved again from the image)");
  }
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(fileName.c_str())) {
    return refuse("is not a PNG file");
  }
  reader->SetFileName(fileName.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  vtkDataArray* values = image ? image->GetPointData()->GetScalars() : nullptr;
  int dims[3] = {0, 0, 0};
  if (image) {
    image->GetDimensions(dims);
  }
  if (!values || dims[0] < 1 || dims[1] < 1 ||
      values->GetNumberOfTuples() != static_cast<vtkIdType>(dims[0]) * dims[1]) {
    return refuse("holds no two-dimensional image");
  }
  const int components = values->GetNumberOfComponents();
  const double full = values->GetDataTypeSize() == 1 ? 255.0 : 65535.0;
  schlieren::BackgroundPattern p;
  p.imageWidth = dims[0];
  p.imageHeight = dims[1];
  p.image.resize(static_cast<std::size_t>(values->GetNumberOfTuples()));
  for (vtkIdType k = 0; k < values->GetNumberOfTuples(); ++k) {
    const double grey = components >= 3 ? 0.299 * values->GetComponent(k, 0) +
                                              0.587 * values->GetComponent(k, 1) +
                                              0.114 * values->GetComponent(k, 2)
                                        : values->GetComponent(k, 0);
    p.image[static_cast<std::size_t>(k)] = grey / full;
  }
  return p;
}

} // namespace schlierenvtk
