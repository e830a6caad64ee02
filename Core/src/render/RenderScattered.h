#pragma once
// The render of a scattered input (an unstructured or composite mesh): its
// samples reconstructed on a lattice, its gaps classified as solid bodies or
// gas, then the uniform grid's render. Internal to the core.
#include "schlieren/render/Render.h"

namespace schlieren::detail {

RenderOutputs renderScattered(const Scene& scene, SampleGrid& grid, SceneInput& input,
                              const RenderOptions& options, ProgressObserver* progress);

} // namespace schlieren::detail
