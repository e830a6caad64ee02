#include "schlieren/render/Render.h"

#include "render/RenderModes.h"
#include "render/RenderScattered.h"
#include "schlieren/medium/Ambient.h"
#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/medium/Spectral.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Memory.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace schlieren {

namespace {

// Before the copies, what coexists at the peak: the medium as it is built
// and the render's own buffers. `held` >= 0: the samples of this rank's piece.
void checkSceneMemory(const Scene& scene, const SampleGrid& grid, const SceneInput& index,
                      double held, const ShadowgraphConfig& config) {
  const double count = held >= 0 ? held : grid.samples();
  const int up = scene.medium.upsampling;
  std::ostringstream what;
  what << "rendering the " << grid.dims[0] << " x " << grid.dims[1] << " x " << grid.dims[2] << " "
       << grid.kind
       << (held >= 0 ? " (this rank's piece: " + std::to_string(long(held)) + " samples)" : "")
       << (grid.uniform && up > 1 ? " (upsampled " + std::to_string(up) + " times)" : "") << " at "
       << config.width << " x " << config.height;
  checkMemory(estimatedMediumBytes(scene, grid, index, count) + config.estimatedBytes(),
              what.str());
}

RenderOutputs renderUniform(const Scene& scene, const SampleGrid& grid, std::vector<double> n,
                            double ambient, const ResolvedScene& plan, const RenderOptions& options,
                            ProgressObserver* progress) {
  UniformGrid samples = grid.grid;
  if (scene.medium.upsampling > 1) {
    UniformGrid fine;
    n = spectralUpsample(samples, n, scene.medium.upsampling, fine);
    samples = fine;
  }
  const SplineMedium<float> medium(samples, n.data(), n.size(), ambient, scene.medium.gradient);
  n = {};
  return detail::renderThrough(medium, scene, plan, options, progress);
}

// The spline of n in logical space, differentiated through the map; the
// uniform-grid options have no meaning there.
RenderOutputs renderCurvilinear(const Scene& scene, SampleGrid& grid, std::vector<double> n,
                                double ambient, const ResolvedScene& plan,
                                const RenderOptions& options, ProgressObserver* progress) {
  detail::warnOfUniformGridOptions(scene, options,
                                   "this " + grid.kind +
                                       " is curvilinear and uses the spline derivative as it is.");
  std::unique_ptr<CurvilinearMedium> medium;
  try {
    medium = std::make_unique<CurvilinearMedium>(grid.dims, grid.points.data(), grid.points.size(),
                                                 n.data(), n.size(), ambient);
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string(e.what()) +
                       (grid.reversedI ? " (this grid's i axis was reversed to make its middle "
                                         "cell right-handed; a grid whose handedness changes "
                                         "folds onto itself)"
                                       : ""));
  }
  n = {};
  grid.points = {};
  return detail::renderThrough(*medium, scene, plan, options, progress);
}

} // namespace

ScatteredSamples SceneInput::scattered(std::string&) {
  throw InvalidInput("this input gives no scattered samples");
}

std::vector<std::uint8_t> SceneInput::covered(const UniformGrid&, std::string&) {
  throw InvalidInput("this input gives no cells to cover a lattice");
}

bool buildsBySlabs(const Scene& scene, const SampleGrid& grid, const SceneInput& index) {
  return grid.uniform && scene.medium.upsampling == 1 &&
         scene.medium.gradient == GradientMethod::SplineDerivative && index.bySlabs();
}

double estimatedMediumBytes(const Scene& scene, const SampleGrid& grid, const SceneInput& index,
                            double samples) {
  // A scattered input's lattice holds its fitted values and their flags.
  const double read = grid.scattered                      ? samples * 9.0
                      : buildsBySlabs(scene, grid, index) ? 0.0
                                                          : samples * 8.0 * index.valuesPerSample();
  const int up = scene.medium.upsampling;
  const double medium =
      grid.uniform ? SplineMedium<float>::estimatedBuildBytes(samples * std::pow(double(up), 3.0),
                                                              scene.medium.gradient)
                   : CurvilinearMedium::estimatedBuildBytes(samples);
  return read + medium;
}

namespace {

// The resolved scene's own checks: the imager's configuration, and the bench
// in schlieren mode.
void validatePlan(const Scene& scene, const ResolvedScene& r) {
  r.config.validate();
  if (scene.mode == ImagingMode::Schlieren) r.bench.validate();
}

} // namespace

void checkSettings(const Scene& scene) {
  // A nominal unit cube stands for the volume: the automatic resolution it
  // gives is checked again against the input's own shape by planScene.
  validatePlan(scene,
               resolveScene(scene, 1.0, {0.0, 0.0, 0.0}, Box{{-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}}));
}

ResolvedScene planScene(const Scene& scene, const SampleGrid& grid, const SceneInput& index,
                        double heldSamples) {
  // resolveScene checks the scene first. Step sizes are in the input's cells
  // (not the upsampled ones).
  ResolvedScene r = resolveScene(scene, grid.cellSize, grid.centre, grid.bounds);
  // Cells thinner along some axes: each ray steps in cells of the axis it
  // crosses fastest (TraceSettings::cellScale), not the thinnest one's.
  const Vec3 h = grid.grid.spacing;
  if (grid.uniform && !(h.x == h.y && h.y == h.z))
    r.config.trace.cellScale = {h.x / grid.cellSize, h.y / grid.cellSize, h.z / grid.cellSize};
  validatePlan(scene, r);
  if (scene.mode == ImagingMode::Schlieren) checkLensFits(r.bench.lens, grid.bounds, r.config);
  checkSceneMemory(scene, grid, index, heldSamples, r.config);
  return r;
}

RenderOutputs renderScene(const Scene& scene, SceneInput& index, const RenderOptions& options,
                          ProgressObserver* progress) {
  validateScene(scene);
  SampleGrid grid = index.describe(scene.lengthScale);
  if (grid.scattered) return detail::renderScattered(scene, grid, index, options, progress);
  const ResolvedScene plan = planScene(scene, grid, index);
  if (progress) progress->stage("building the medium");
  if (buildsBySlabs(scene, grid, index)) {
    // No volume of doubles; the medium finds the boundary-mean ambient itself.
    const SplineMedium<float> medium(
        grid.grid, [&](int k, double* slab, bool rim) { index.slab(k, slab, rim); }, std::nan(""));
    if (progress) progress->report(0.05);
    return detail::renderThrough(medium, scene, plan, options, progress);
  }
  std::string warning;
  std::vector<double> n = index.all(warning);
  if (!warning.empty()) options.warning(warning);
  if (progress) progress->report(0.05);
  const double ambient = boundaryMeanIndex(n.data(), grid.dims);
  return grid.uniform
             ? renderUniform(scene, grid, std::move(n), ambient, plan, options, progress)
             : renderCurvilinear(scene, grid, std::move(n), ambient, plan, options, progress);
}

std::unique_ptr<SplineMedium<float>> splineFromSamples(const Scene& scene, const UniformGrid& grid,
                                                       std::vector<double> n, double ambient,
                                                       bool asSlabs) {
  if (!asSlabs) {
    return std::make_unique<SplineMedium<float>>(grid, n.data(), n.size(), ambient,
                                                 scene.medium.gradient);
  }
  const std::size_t slab = std::size_t(grid.dims[0]) * std::size_t(grid.dims[1]);
  const double* values = n.data();
  return std::make_unique<SplineMedium<float>>(
      grid,
      [values, slab](int k, double* out, bool) {
        std::copy(values + std::size_t(k) * slab, values + std::size_t(k + 1) * slab, out);
      },
      ambient);
}

} // namespace schlieren
