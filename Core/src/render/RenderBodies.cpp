// The scene's render through a reconstructed medium with solid bodies.
#include "render/RenderModes.h"
#include "schlieren/medium/BodyMedium.h"

namespace schlieren::detail {

RenderOutputs renderThrough(const BodyMedium& medium, const Scene& scene, const ResolvedScene& plan,
                            const RenderOptions& options, ProgressObserver* progress) {
  return renderMode(medium, scene, plan, options, progress);
}

} // namespace schlieren::detail
