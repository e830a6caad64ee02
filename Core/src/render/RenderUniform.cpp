// The scene's render through a uniform grid's spline medium.
#include "render/RenderModes.h"
#include "schlieren/medium/SplineMedium.h"

namespace schlieren::detail {

RenderOutputs renderThrough(const SplineMedium<float>& medium, const Scene& scene,
                            const ResolvedScene& plan, const RenderOptions& options,
                            ProgressObserver* progress) {
  return renderMode(medium, scene, plan, options, progress);
}

} // namespace schlieren::detail
