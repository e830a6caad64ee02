#include "SchlierenFilmSize.h"

#include "vtkCompositeDataSet.h"
#include "vtkDataSet.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkMultiProcessController.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "schlieren/imager/ImagerSettings.h"

#include <algorithm>
#include <sstream>

namespace schlierenvtk {

namespace {

bool SeveralRanks() {
  vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
  return c && c->GetNumberOfProcesses() > 1;
}

bool Automatic(const std::array<int, 2>& asked) {
  return (asked[0] == 0 || asked[1] == 0) && asked[0] >= 0 && asked[1] >= 0;
}

// The bounds (x0 x1 y0 y1 z0 z1, dataset units) of the input's points, or
// false for an input with none (not yet read).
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

// The film's pixels along u and v as `filmInfo` announces them for `scene`,
// or {0, 0} where nothing was announced.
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

} // namespace

void FilmSizer::BoundsToAnnounce(vtkDataObject* input, double lo[3], double hi[3]) {
  this->AnnouncedKnown = false;
  if (SeveralRanks()) {
    return; // each rank holds its own part: the index extent, alike on all
  }
  double b[6];
  if (InputBounds(input, b)) {
    std::copy(b, b + 6, this->Last.begin());
    this->HaveLast = true;
  }
  if (!this->HaveLast) {
    return;
  }
  for (int a = 0; a < 3; ++a) {
    lo[a] = this->Last[static_cast<std::size_t>(2 * a)];
    hi[a] = this->Last[static_cast<std::size_t>(2 * a + 1)];
  }
  this->Announced = this->Last;
  this->AnnouncedKnown = true;
}

schlieren::Scene FilmSizer::SceneToRender(const schlieren::Scene& scene, vtkInformation* filmInfo,
                                          vtkDataObject* input, vtkMTimeType settingsTime,
                                          std::string& warning) {
  warning.clear();
  const std::array<int, 2> announced = AnnouncedPixels(filmInfo, scene);
  if (!Automatic(scene.imageResolution) || announced[0] == 0) {
    return scene;
  }
  schlieren::Scene kept = scene;
  kept.imageResolution = announced;
  double b[6];
  // An image's bounds and a window's shape are known when announced.
  if (vtkImageData::SafeDownCast(input) || schlieren::windowIsSet(scene.imageWindow) ||
      !InputBounds(input, b)) {
    return kept;
  }
  const std::array<double, 6> now{b[0], b[1], b[2], b[3], b[4], b[5]};
  if (this->AnnouncedKnown && now == this->Announced) {
    return kept; // sized by these very bounds
  }
  const std::array<int, 2> uv = schlieren::imageAxes(scene.viewAxis / 2);
  std::array<int, 2> square{};
  try {
    square = schlieren::filmResolution(scene.imageResolution, b[2 * uv[0] + 1] - b[2 * uv[0]],
                                       b[2 * uv[1] + 1] - b[2 * uv[1]]);
  } catch (const std::exception&) {
    return kept; // the render refuses the settings itself
  }
  if (square == announced) {
    return kept;
  }
  std::ostringstream s;
  s << "ImageResolution " << scene.imageResolution[0] << " x " << scene.imageResolution[1]
    << ": the film is " << announced[0] << " x " << announced[1] << " pixels, where square "
    << "pixels on this input are " << square[0] << " x " << square[1] << ": ";
  if (SeveralRanks()) {
    s << "over several ranks a film is sized before its input is read. Give both sides of "
         "ImageResolution for square pixels.";
  } else if (this->ResizedFor != settingsTime) {
    std::copy(b, b + 6, this->Last.begin());
    this->HaveLast = true;
    this->Pending = true;
    this->ResizedFor = settingsTime;
    s << "it was sized before this input was read, and the next update renders it square. "
         "Update the input before the filter (or give both sides) to render once.";
  } else {
    s << "the input's bounds changed since it was sized (a time series whose bounds move?). "
         "Give both sides of ImageResolution for square pixels on every step.";
  }
  warning = s.str();
  return kept;
}

vtkMTimeType FilmSizer::MTime(vtkMTimeType settingsTime) {
  if (this->Pending) {
    this->Pending = false;
    this->ResizeTime.Modified();
  }
  return std::max(settingsTime, this->ResizeTime.GetMTime());
}

} // namespace schlierenvtk
