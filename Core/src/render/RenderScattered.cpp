// A scattered input's render: reconstruction, solid bodies, then the uniform
// grid's render through the reconstructed lattice.
#include "render/RenderScattered.h"

#include "render/RenderModes.h"
#include "schlieren/medium/Ambient.h"
#include "schlieren/medium/BodyMedium.h"
#include "schlieren/medium/GradedLevels.h"
#include "schlieren/medium/SolidBodies.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/medium/ValidMask.h"
#include "schlieren/render/RenderLevels.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Memory.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace schlieren {

namespace {

// More nodes than this is a spacing typed wrong, not a lattice to allocate.
constexpr double kMaxLatticeNodes = 4e9;

std::string latticeText(const UniformGrid& g) {
  std::ostringstream s;
  s << g.dims[0] << " x " << g.dims[1] << " x " << g.dims[2];
  return s.str();
}

void reportGaps(const SolidClassification& c, const Scene& scene, const RenderOptions& options) {
  const std::string s = gapsWarning(c, scene.medium.reconstruction.solidBodies);
  if (!s.empty()) options.warning(s);
}

// The samples on nested levels (GradedLevels.h), level 0 at `spacing`.
RenderOutputs renderGraded(const Scene& scene, const SampleGrid& grid, ScatteredSamples& samples,
                           double spacing, const RenderOptions& options,
                           ProgressObserver* progress) {
  const int asked = scene.medium.reconstruction.levels;
  LevelHierarchy levels =
      planGradedLevels(samples, grid.bounds, spacing, asked >= 2 ? asked : kMaxGradedLevels);
  std::ostringstream what;
  what << "reconstructing the " << grid.kind << " on " << levels.levels.size() << " levels of "
       << long(gradedCells(levels)) << " cells (ReconstructionLevels; 1: one lattice)";
  checkMemory(double(samples.size()) * 8.0 * 8.0 + estimatedGradedBytes(levels, samples) +
                  estimatedLevelBuildBytes(levels),
              what.str());
  const ExecutionSettings ex;
  detail::ProgressSpan fitting(progress, 0.0, 0.08);
  fitting.stage("fitting the samples on levels");
  GradedFitCounts counts;
  if (!fillGradedLevels(samples, levels, ex, fitting.get(), &counts)) {
    RenderOutputs cancelled;
    cancelled.cancelled = true;
    return cancelled;
  }
  samples = {};
  const std::string reduced = reducedFitWarning(counts.reduced, counts.reached, "level cells");
  if (!reduced.empty()) options.warning(reduced);
  detail::ProgressSpan rendering(progress, 0.08, 1.0);
  RenderOutputs out = renderLevels(scene, levels, options, rendering.get(), grid.centre);
  out.reconstructionLevels = int(levels.levels.size());
  out.reconstructionSamples = gradedCells(levels);
  return out;
}

} // namespace

std::string gapsWarning(const SolidClassification& c, SolidBodies rule) {
  if (c.bodies == 0 && c.gasGaps == 0) return {};
  std::ostringstream s;
  if (c.bodies > 0) {
    s << c.bodies << " region" << (c.bodies > 1 ? "s" : "") << " inside the data's bounds that no "
      << "cell fills (" << c.solidNodes << " lattice nodes) "
      << (c.bodies > 1 ? "are solid bodies" : "is a solid body") << " and block"
      << (c.bodies > 1 ? "" : "s") << " light";
  }
  if (c.gasGaps > 0) {
    s << (c.bodies > 0 ? "; " : "") << c.gasGaps << " region" << (c.gasGaps > 1 ? "s" : "")
      << " that no cell fills (" << c.gasGapNodes << " nodes) " << (c.gasGaps > 1 ? "are" : "is")
      << " taken as gas, continued smoothly from the flow";
  }
  s << " (SolidBodies " << solidBodiesName(rule) << ").";
  return s.str();
}

UniformGrid reconstructionLattice(const Box& bounds, double spacing) {
  if (!(std::isfinite(spacing) && spacing > 0))
    throw InvalidInput("the reconstruction's lattice spacing must be finite and > 0");
  UniformGrid g;
  g.centering = Centering::Point;
  double nodes = 1, step[3], origin[3];
  for (int a = 0; a < 3; ++a) {
    const double extent = bounds.hi[a] - bounds.lo[a];
    if (!(extent > 0))
      throw InvalidInput(
          "the data's cells have no extent along one axis (a surface, not a volume)");
    const double cells = std::max(3.0, latticeCells(extent, spacing));
    nodes *= cells + 1;
    if (!(nodes <= kMaxLatticeNodes)) {
      std::ostringstream s;
      s << "ReconstructionSpacing: a spacing of " << spacing << " m over the data's bounds gives "
        << "more than " << kMaxLatticeNodes << " lattice nodes; set a larger spacing (or 0: the "
        << "data's own cell size)";
      throw InvalidInput(s.str());
    }
    g.dims[std::size_t(a)] = int(cells) + 1;
    step[a] = extent / cells;
    origin[a] = bounds.lo[a];
  }
  g.spacing = {step[0], step[1], step[2]};
  g.origin = {origin[0], origin[1], origin[2]};
  g.validate();
  return g;
}

namespace detail {

RenderOutputs renderScattered(const Scene& scene, SampleGrid& grid, SceneInput& input,
                              const RenderOptions& options, ProgressObserver* progress) {
  if (!(grid.scatteredSamples > 0)) throw InvalidInput(grid.kind + " holds no volumetric cells");
  std::ostringstream reading;
  reading << "reading the " << long(grid.scatteredSamples) << " samples of the " << grid.kind;
  checkMemory(grid.scatteredSamples * 8.0 * (8.0 + input.valuesPerSample()), reading.str());
  std::string warning;
  ScatteredSamples samples = input.scattered(warning);
  if (!warning.empty()) options.warning(warning);
  samples.validate();
  samples.degree = scene.medium.reconstruction.degree;
  double lo[3], hi[3];
  positionExtremes(samples, lo, hi);
  samples.setShape(grid.bounds, lo, hi);
  const double spacing = scene.medium.reconstruction.spacing > 0
                             ? scene.medium.reconstruction.spacing * scene.lengthScale
                             : typicalSampleSpacing(samples);
  grid.grid = reconstructionLattice(grid.bounds, spacing);
  grid.dims = grid.grid.dims;
  grid.uniform = true;
  grid.cellSize = std::min({grid.grid.spacing.x, grid.grid.spacing.y, grid.grid.spacing.z});
  // Levels where asked for, or where the spacings differ a lot and the
  // spacing is the data's own; solid bodies keep the one lattice (their mask
  // is a lattice's).
  const int levels = scene.medium.reconstruction.levels;
  const bool tryLevels =
      levels >= 2 ||
      (levels == 0 && !(scene.medium.reconstruction.spacing > 0) && samplesAreGraded(samples));
  std::vector<std::uint8_t> covered;
  if (tryLevels) {
    warning.clear();
    covered = input.covered(grid.grid, warning);
    if (!warning.empty()) options.warning(warning);
    const SolidClassification gaps = classifyGaps(
        grid.dims, covered, scene.medium.reconstruction.solidBodies, scene.viewAxis / 2);
    if (gaps.bodies == 0) {
      reportGaps(gaps, scene, options);
      return renderGraded(scene, grid, samples, spacing, options, progress);
    }
    options.warning("the " + grid.kind +
                    " holds solid bodies: reconstructed on one lattice, "
                    "not on levels (ReconstructionLevels), as the bodies' mask is a lattice's.");
  }
  const double nodes = grid.samples();
  checkMemory(double(samples.size()) * 8.0 * 8.0 +
                  estimatedFitBytes(samples, grid.grid, NodeBox{{0, 0, 0}, grid.grid.dims}),
              "reconstructing the " + grid.kind + " on a lattice of " + latticeText(grid.grid) +
                  " nodes (ReconstructionSpacing)");
  const ResolvedScene plan = planScene(scene, grid, input);
  warnOfUniformGridOptions(scene, options,
                           "the " + grid.kind +
                               " is reconstructed on its own lattice (ReconstructionSpacing) "
                               "and traced with the spline derivative.");
  if (!tryLevels) {
    // The covering's warning replaces the samples' (said above).
    warning.clear();
    covered = input.covered(grid.grid, warning);
    if (!warning.empty()) options.warning(warning);
  }
  ProgressSpan fitting(progress, 0.0, 0.08);
  fitting.stage("fitting the samples");
  LatticeFit fit = fitOnLattice(samples, grid.grid, plan.config.execution, fitting.get());
  if (fit.values.empty()) {
    RenderOutputs cancelled;
    cancelled.cancelled = true;
    return cancelled;
  }
  samples = {};
  // Where most nodes held only the linear terms, the film's second
  // derivatives are the linear fit's.
  const std::string reduced =
      reducedFitWarning(double(fit.reduced), double(fit.values.size() - fit.unreached));
  if (!reduced.empty()) options.warning(reduced);
  const SolidClassification gaps =
      classifyGaps(grid.dims, covered, scene.medium.reconstruction.solidBodies, scene.viewAxis / 2);
  reportGaps(gaps, scene, options);
  if (fit.unreached > 0)
    fillMaskedSamples(grid.dims, fit.reached.data(), fit.values.data(), plan.config.execution);
  fit.reached = {};
  const double ambient = boundaryMeanIndex(fit.values.data(), grid.dims);
  if (gaps.bodies == 0 && options.traceLattice) {
    ScatteredLattice lattice{grid, plan, std::move(fit.values), ambient};
    RenderOutputs out = options.traceLattice(lattice);
    out.reconstructionLevels = 1;
    out.reconstructionSamples = nodes;
    return out;
  }
  auto spline = std::make_unique<SplineMedium<float>>(grid.grid, fit.values.data(),
                                                      fit.values.size(), ambient);
  fit.values = {};
  if (progress) progress->report(0.09);
  RenderOutputs out =
      gaps.bodies == 0
          ? renderThrough(*spline, scene, plan, options, progress)
          : renderThrough(BodyMedium(std::move(spline), SolidMask(grid.grid, gaps.solid)), scene,
                          plan, options, progress);
  out.reconstructionLevels = 1;
  out.reconstructionSamples = nodes;
  return out;
}

} // namespace detail

} // namespace schlieren
