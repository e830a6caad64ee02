// The scene's render through a curvilinear grid's medium.
#include "render/RenderModes.h"
#include "schlieren/medium/CurvilinearMedium.h"

namespace schlieren::detail {

RenderOutputs renderThrough(const CurvilinearMedium& medium, const Scene& scene,
                            const ResolvedScene& plan, const RenderOptions& options,
                            ProgressObserver* progress) {
  return renderMode(medium, scene, plan, options, progress);
}

} // namespace schlieren::detail
