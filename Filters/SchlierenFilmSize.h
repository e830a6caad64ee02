#pragma once
// The film's pixel counts where ImageResolution has a 0 side (square pixels
// over the window): VTK asks for them in RequestInformation, before the
// input is read, but only an image's bounds are known then. Other inputs
// are sized by their data as last read (or the bounds of the last render)
// and the render keeps to what was announced, so that what follows asks for
// what exists; where the input's bounds changed since, it says so.

#include "schlieren/scene/Scene.h"

#include <array>
#include <string>

class vtkDataObject;
class vtkInformation;

namespace schlierenvtk {

// The bounds (x0 x1 y0 y1 z0 z1, dataset units) of the input's points, or
// false for an input with none (not yet read).
bool InputBounds(vtkDataObject* input, double bounds[6]);

// The film's pixels along u and v as `filmInfo` announces them for `scene`,
// or {0, 0} where nothing was announced.
std::array<int, 2> AnnouncedPixels(vtkInformation* filmInfo, const schlieren::Scene& scene);

// `scene` to render: an automatic ImageResolution becomes the announced
// pixels. `warning` is set where they differ from what the input's bounds
// give (its bounds changed, or it was not read when the film was sized).
schlieren::Scene KeepAnnouncedPixels(const schlieren::Scene& scene, vtkInformation* filmInfo,
                                     vtkDataObject* input, std::string& warning);

} // namespace schlierenvtk
