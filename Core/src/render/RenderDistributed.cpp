// The scene's render through a rank's piece of a distributed spline medium.
#include "render/RenderModes.h"
#include "schlieren/medium/BodyMedium.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/rays/PieceTrace.h"

namespace schlieren {

RenderOutputs renderThrough(const DistributedMedium<SplineMedium<float>>& medium,
                            const Scene& scene, const ResolvedScene& plan,
                            const RenderOptions& options, ProgressObserver* progress) {
  return detail::renderMode(medium, scene, plan, options, progress);
}

RenderOutputs renderThrough(const DistributedMedium<BodyMedium>& medium, const Scene& scene,
                            const ResolvedScene& plan, const RenderOptions& options,
                            ProgressObserver* progress) {
  return detail::renderMode(medium, scene, plan, options, progress);
}

} // namespace schlieren
