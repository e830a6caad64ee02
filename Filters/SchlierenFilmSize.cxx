#include "SchlierenFilmSize.h"

#include "vtkCompositeDataSet.h"
#include "vtkDataSet.h"
#include "vtkInformation.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "schlieren/imager/ImagerSettings.h"

#include <sstream>

namespace schlierenvtk {

bool InputBounds(vtkDataObject* input, double bounds[6]) {
  if (auto* data = vtkDataSet::SafeDownCast(input)) {
    if (data->GetNumberOfPoints() == 0) {
      return false;
    }
    data->GetBounds(bounds);
  } else if (auto* composite = vtkCompositeDataSet::SafeDownCast(input)) {
    composite->GetBounds(bounds);
  } else {
    return false;
  }
  for (int a = 0; a < 3; ++a) {
    if (!(bounds[2 * a] <= bounds[2 * a + 1])) {
      return false; // no points in any leaf
    }
  }
  return true;
}

std::array<int, 2> AnnouncedPixels(vtkInformation* filmInfo, const schlieren::Scene& scene) {
  if (!filmInfo || !filmInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()) ||
      scene.viewAxis < 0 || scene.viewAxis > 5) {
    return {0, 0};
  }
  const int* extent = filmInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT());
  // Where ToDatasetUnits lays u and v.
  const std::array<int, 2> axes = scene.filmPlane == schlieren::FilmPlane::XY
                                      ? std::array<int, 2>{0, 1}
                                      : schlieren::imageAxes(scene.viewAxis / 2);
  std::array<int, 2> pixels{};
  for (int c = 0; c < 2; ++c) {
    const int a = axes[static_cast<std::size_t>(c)];
    pixels[static_cast<std::size_t>(c)] = extent[2 * a + 1] - extent[2 * a] + 1;
  }
  return pixels[0] > 0 && pixels[1] > 0 ? pixels : std::array<int, 2>{0, 0};
}

schlieren::Scene KeepAnnouncedPixels(const schlieren::Scene& scene, vtkInformation* filmInfo,
                                     vtkDataObject* input, std::string& warning) {
  warning.clear();
  const std::array<int, 2>& asked = scene.imageResolution;
  const std::array<int, 2> announced = AnnouncedPixels(filmInfo, scene);
  const bool automatic = (asked[0] == 0 || asked[1] == 0) && asked[0] >= 0 && asked[1] >= 0;
  if (!automatic || announced[0] == 0) {
    return scene;
  }
  schlieren::Scene kept = scene;
  kept.imageResolution = announced;
  double b[6];
  const std::array<double, 4>& w = scene.imageWindow;
  const bool windowed = !(w[0] == 0 && w[1] == 0 && w[2] == 0 && w[3] == 0);
  if (windowed || !InputBounds(input, b)) {
    return kept; // the window's shape was known when announced
  }
  const std::array<int, 2> uv = schlieren::imageAxes(scene.viewAxis / 2);
  std::array<int, 2> square{};
  try {
    square = schlieren::filmResolution(asked, b[2 * uv[0] + 1] - b[2 * uv[0]],
                                       b[2 * uv[1] + 1] - b[2 * uv[1]]);
  } catch (const std::exception&) {
    return kept; // the render refuses the settings itself
  }
  if (square != announced) {
    std::ostringstream s;
    s << "ImageResolution " << asked[0] << " x " << asked[1] << ": the film is " << announced[0]
      << " x " << announced[1] << " pixels, sized before this input was read; square pixels on "
      << "it are " << square[0] << " x " << square[1]
      << ", which the next update renders. Update the input before the filter (or give both "
      << "sides) to render once.";
    warning = s.str();
  }
  return kept;
}

} // namespace schlierenvtk
