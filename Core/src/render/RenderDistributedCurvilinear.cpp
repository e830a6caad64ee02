// The scene's render through a rank's piece of a distributed curvilinear
// medium (a stretched rectilinear grid cut into pieces).
#include "render/RenderModes.h"
#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/rays/PieceTrace.h"

namespace schlieren {

RenderOutputs renderThrough(const DistributedMedium<CurvilinearMedium>& medium, const Scene& scene,
                            const ResolvedScene& plan, const RenderOptions& options,
                            ProgressObserver* progress, const std::string& kind) {
  // One rank's warning (renderCurvilinear's).
  detail::warnOfUniformGridOptions(
      scene, options, "this " + kind + " is curvilinear and uses the spline derivative as it is.");
  return detail::renderMode(medium, scene, plan, options, progress);
}

} // namespace schlieren
