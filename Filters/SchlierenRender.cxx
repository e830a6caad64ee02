#include "SchlierenRender.h"

#include "SchlierenIndexSlabs.h"
#include "SchlierenOutputs.h"

#include "vtkDataSet.h"

#include "schlieren/medium/Ambient.h"
#include "schlieren/medium/CurvilinearMedium.h"
#include "schlieren/medium/Spectral.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Memory.h"

#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace schlierenvtk {

using schlieren::InvalidInput;

bool BuildsBySlabs(const schlieren::Scene& scene, const schlierenvtk::InputGrid& grid,
                   const schlierenvtk::IndexArrays& arrays) {
  return grid.uniform && scene.medium.upsampling == 1 &&
         scene.medium.gradient == schlieren::GradientMethod::SplineDerivative &&
         schlierenvtk::IndexBySlabs(arrays);
}

namespace {

// Before the copies, what coexists at the peak: the medium as it is built,
// the render's own buffers and, unless built by slabs, the arrays read as
// doubles and n.
void CheckMemory(const schlieren::Scene& scene, const Plan& plan,
                 const schlierenvtk::IndexArrays& arrays, double held) {
  const schlierenvtk::InputGrid& grid = plan.Grid;
  const schlieren::ShadowgraphConfig& config = plan.Resolved.config;
  const double count =
      held >= 0 ? held : double(grid.dims[0]) * double(grid.dims[1]) * double(grid.dims[2]);
  const double arraysRead = double(arrays.fractions.size()) + (arrays.density ? 1.0 : 2.0) +
                            (arrays.validMask ? 1.0 : 0.0);
  const double index =
      held < 0 && BuildsBySlabs(scene, grid, arrays) ? 0.0 : count * 8.0 * (arraysRead + 1.0);
  const int up = scene.medium.upsampling;
  const double medium = grid.uniform ? schlieren::SplineMedium<float>::estimatedBuildBytes(
                                           count * std::pow(double(up), 3.0), scene.medium.gradient)
                                     : schlieren::CurvilinearMedium::estimatedBuildBytes(count);
  std::ostringstream what;
  what << "rendering the " << grid.dims[0] << " x " << grid.dims[1] << " x " << grid.dims[2] << " "
       << grid.kind
       << (held >= 0 ? " (this rank's piece: " + std::to_string(long(held)) + " samples)" : "")
       << (grid.uniform && up > 1 ? " (upsampled " + std::to_string(up) + " times)" : "") << " at "
       << config.width << " x " << config.height;
  schlieren::checkMemory(index + medium + config.estimatedBytes(), what.str());
}

bool TraceUniform(vtkAlgorithm* self, const schlieren::Scene& scene, Plan& plan,
                  std::vector<double> n, double ambient, Rendered& out) {
  schlieren::UniformGrid samples = plan.Grid.grid;
  if (scene.medium.upsampling > 1) {
    schlieren::UniformGrid fine;
    n = schlieren::spectralUpsample(samples, n, scene.medium.upsampling, fine);
    samples = fine;
  }
  const schlieren::SplineMedium<float> medium(samples, n.data(), n.size(), ambient,
                                              scene.medium.gradient);
  n = {};
  return RenderThrough(self, medium, scene, plan, out);
}

// The spline derivative built slab by slab from the arrays (BuildsBySlabs):
// no volume of doubles; the medium finds the boundary-mean ambient itself.
bool TraceSlabs(vtkAlgorithm* self, const schlieren::Scene& scene, Plan& plan,
                const schlierenvtk::IndexArrays& arrays, Rendered& out) {
  schlierenvtk::IndexSlabs slabs(arrays, scene.medium, plan.Grid.dims, plan.Grid.reversed);
  const schlieren::SplineMedium<float> medium(
      plan.Grid.grid, [&](int k, double* slab, bool rim) { slabs(k, slab, rim); }, std::nan(""));
  self->UpdateProgress(0.05);
  return RenderThrough(self, medium, scene, plan, out);
}

// Curvilinear: the spline of n in logical space, differentiated through the
// map; the uniform-grid options have no meaning there.
bool TraceCurvilinear(vtkAlgorithm* self, const schlieren::Scene& scene, Plan& plan,
                      std::vector<double> n, double ambient, Rendered& out) {
  schlierenvtk::InputGrid& grid = plan.Grid;
  if (scene.medium.upsampling > 1 ||
      scene.medium.gradient != schlieren::GradientMethod::SplineDerivative) {
    vtkWarningWithObjectMacro(self, "Upsampling and the Finite Difference and Spectral gradients "
                                    "apply to uniform grids; this "
                                        << grid.kind
                                        << " is curvilinear and uses the spline derivative as "
                                           "it is.");
  }
  std::unique_ptr<schlieren::CurvilinearMedium> medium;
  try {
    medium = std::make_unique<schlieren::CurvilinearMedium>(
        grid.dims, grid.points.data(), grid.points.size(), n.data(), n.size(), ambient);
  } catch (const InvalidInput& e) {
    // The filter has already put the grid's middle cell right-handed.
    throw InvalidInput(std::string(e.what()) +
                       (grid.reversed[0] ? " (this grid's i axis was reversed to make its middle "
                                           "cell right-handed; a grid whose handedness changes "
                                           "folds onto itself)"
                                         : ""));
  }
  n = {};
  grid.points = {};
  return RenderThrough(self, *medium, scene, plan, out);
}

} // namespace

Plan MakePlan(const schlieren::Scene& scene, vtkDataSet* input,
              const schlierenvtk::IndexArrays& arrays, bool cells, double held) {
  schlieren::validateScene(scene);
  Plan plan;
  plan.Grid = schlierenvtk::DescribeGrid(input, cells, scene.lengthScale);
  // Step sizes are in the input's cells (not the upsampled ones).
  const double* c = plan.Grid.centre;
  plan.Resolved = schlieren::resolveScene(scene, plan.Grid.cellSize, {c[0], c[1], c[2]});
  if (!plan.Grid.uniform) {
    // No deflection bound for curvilinear media: launch light over the whole
    // projection (only a smaller ImageWindow makes that more than its window).
    plan.Resolved.config.maxDisplacement = INFINITY;
  }
  plan.Resolved.config.validate();
  if (scene.mode == schlieren::ImagingMode::Schlieren) {
    plan.Resolved.bench.validate();
    schlieren::checkLensFits(
        plan.Resolved.bench.lens,
        BoxFromCentre(plan.Grid.lo, plan.Grid.hi, plan.Grid.centre, scene.lengthScale),
        plan.Resolved.config);
  }
  CheckMemory(scene, plan, arrays, held);
  return plan;
}

schlierenvtk::IndexField IndexFromArrays(vtkAlgorithm* self, const schlieren::Scene& scene,
                                         const schlierenvtk::IndexArrays& arrays,
                                         const schlierenvtk::InputGrid& grid) {
  const schlierenvtk::IndexSettings& settings = scene.medium;
  schlierenvtk::IndexField field =
      schlierenvtk::ComputeRefractiveIndex(arrays, settings, grid.dims);
  if (!field.warning.empty()) {
    vtkWarningWithObjectMacro(self, << field.warning);
  }
  for (int a = 0; a < 3; ++a) {
    if (grid.reversed[static_cast<std::size_t>(a)]) {
      schlierenvtk::ReverseAxis(grid.dims, a, 1, field.n);
    }
  }
  return field;
}

void Render(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataSet* input,
            const schlierenvtk::IndexArrays& arrays, bool cells, vtkImageData* film,
            vtkImageData* map) {
  Plan plan = MakePlan(scene, input, arrays, cells);
  plan.Resolved.config.sourceMap = map != nullptr;
  Rendered out;
  bool done = false;
  if (BuildsBySlabs(scene, plan.Grid, arrays)) {
    done = TraceSlabs(self, scene, plan, arrays, out);
  } else {
    schlierenvtk::IndexField field = IndexFromArrays(self, scene, arrays, plan.Grid);
    self->UpdateProgress(0.05);
    const double ambient = schlieren::boundaryMeanIndex(field.n.data(), plan.Grid.dims);
    done = plan.Grid.uniform
               ? TraceUniform(self, scene, plan, std::move(field.n), ambient, out)
               : TraceCurvilinear(self, scene, plan, std::move(field.n), ambient, out);
  }
  if (!done) {
    return;
  }
  WriteOutputs(self, scene, out.Image, out.Layout, plan.Grid, film, map);
}

} // namespace schlierenvtk
