#pragma once
// The film's pixel counts where ImageResolution has a 0 side (square pixels
// over the window). VTK asks for them in RequestInformation, before the
// input is read, and only an image's bounds are known then. Other inputs are
// sized by their data as last read (or by the last render's), and the render
// keeps to what was announced, so that what follows asks for what exists.
// Where the bounds the announcement used were not the input's, the render
// says so and the next update sizes the film again, once per change of the
// settings: a time series whose bounds move keeps its first size. Over
// several ranks each holds its own part, so the announcement stays the same
// on every rank (the grid's index extent) and no render re-sizes it.

#include "schlieren/scene/Scene.h"

#include "vtkTimeStamp.h"
#include "vtkType.h"

#include <array>
#include <string>

class vtkDataObject;
class vtkInformation;

namespace schlierenvtk {

class FilmSizer {
public:
  // RequestInformation, for an input that is no image: replaces lo and hi
  // (dataset units) by the bounds to size the film by, where some are known.
  void BoundsToAnnounce(vtkDataObject* input, double lo[3], double hi[3]);

  // RequestData: `scene` with an automatic ImageResolution replaced by the
  // announced pixels. `warning` says where they are not square on this
  // input's bounds; `settingsTime` is the filter's own modification time.
  schlieren::Scene SceneToRender(const schlieren::Scene& scene, vtkInformation* filmInfo,
                                 vtkDataObject* input, vtkMTimeType settingsTime,
                                 std::string& warning);

  // The filter's GetMTime: later than the render that asked to be sized
  // again, once that render is over.
  vtkMTimeType MTime(vtkMTimeType settingsTime);

private:
  std::array<double, 6> Announced{}; // the bounds RequestInformation used
  bool AnnouncedKnown = false;       // ... and whether they were the input's
  std::array<double, 6> Last{};      // the input's bounds at the last render
  bool HaveLast = false;
  bool Pending = false;        // the next GetMTime moves ResizeTime on
  vtkMTimeType ResizedFor = 0; // the settings' time of the last re-size
  vtkTimeStamp ResizeTime;
};

} // namespace schlierenvtk
