// A hierarchy of refinement levels rendered through its multi-resolution
// medium.
#include "schlieren/render/RenderLevels.h"

#include "render/RenderModes.h"
#include "schlieren/support/Memory.h"

#include <algorithm>
#include <sstream>

namespace schlieren {

double estimatedLevelBuildBytes(const LevelHierarchy& levels) {
  // Stored: a float per coefficient, about 1.3 per sample with the ghosts and
  // pads; in flight: the largest level's samples and two coefficient volumes
  // of doubles.
  double largest = 0;
  for (const auto& lv : levels.levels) {
    double s = 0;
    for (const LevelBox& b : lv)
      s += double(b.cells[0]) * double(b.cells[1]) * double(b.cells[2]);
    largest = std::max(largest, s);
  }
  return levels.samples() * 1.3 * sizeof(float) + largest * 1.5 * 3 * sizeof(double);
}

ResolvedScene planLevels(const Scene& scene, const LevelHierarchy& levels,
                         const std::array<double, 3>& centre) {
  validateScene(scene);
  levels.validate();
  const Vec3 hf = levels.spacing(int(levels.levels.size()) - 1);
  const Box bounds{levels.origin,
                   {levels.origin.x + levels.cells0[0] * levels.spacing0.x,
                    levels.origin.y + levels.cells0[1] * levels.spacing0.y,
                    levels.origin.z + levels.cells0[2] * levels.spacing0.z}};
  ResolvedScene plan = resolveScene(scene, std::min({hf.x, hf.y, hf.z}), centre, bounds);
  plan.config.validate();
  if (scene.mode == ImagingMode::Schlieren) {
    plan.bench.validate();
    checkLensFits(plan.bench.lens, bounds, plan.config);
  }
  std::ostringstream what;
  what << "rendering " << levels.levels.size() << " levels of " << long(levels.samples())
       << " samples at " << plan.config.width << " x " << plan.config.height;
  checkMemory(estimatedLevelBuildBytes(levels) + plan.config.estimatedBytes(), what.str());
  return plan;
}

RenderOutputs renderLevels(const Scene& scene, const LevelHierarchy& levels,
                           const RenderOptions& options, ProgressObserver* progress,
                           const std::array<double, 3>& centre) {
  validateScene(scene);
  levels.validate();
  detail::warnOfUniformGridOptions(scene, options,
                                   "these levels use each level's spline derivative as it is.");
  const ResolvedScene plan = planLevels(scene, levels, centre);
  if (progress) progress->stage("building the medium");
  const LevelMedium medium(levels);
  if (progress) progress->report(0.05);
  return detail::renderMode(medium, scene, plan, options, progress);
}

} // namespace schlieren
