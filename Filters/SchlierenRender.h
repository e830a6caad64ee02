#pragma once
// The render on one rank: the settings resolved and checked for the grid,
// the refractive index from the arrays, the medium built and traced, the
// outputs written. The distributed render (SchlierenRenderPieces.h) shares
// its plan and its trace. Internal to the filter.
#include "SchlierenBackgroundImage.h"
#include "SchlierenInputGrid.h"
#include "SchlierenRefractiveIndex.h"

#include "vtkAlgorithm.h"

#include "schlieren/imager/Scene.h"

class vtkDataSet;
class vtkImageData;

namespace schlierenvtk {

// Forwards the core's progress to the filter; cancels when the user aborts
// (over several ranks the trace's rounds agree on that instead).
class ProgressAdapter final : public schlieren::ProgressObserver {
public:
  ProgressAdapter(vtkAlgorithm* algorithm, double begin, double end, bool cancels)
      : Algorithm(algorithm), Begin(begin), End(end), Cancels(cancels) {}
  bool report(double fraction) override {
    this->Algorithm->UpdateProgress(this->Begin + fraction * (this->End - this->Begin));
    return !this->Cancels || !this->Algorithm->GetAbortExecute();
  }

private:
  vtkAlgorithm* Algorithm;
  double Begin, End;
  bool Cancels;
};

// What the render needs, resolved and checked before anything large exists.
struct Plan {
  schlierenvtk::InputGrid Grid;
  schlieren::ResolvedScene Resolved;
};

// The render's result, with the layout of the medium it went through.
struct Rendered {
  schlieren::ShadowgraphImage Image;
  schlieren::ImageLayout Layout;
};

// The spline derivative of a uniform grid, from density or p and T alone:
// the index goes slab by slab into the medium's coefficients.
bool BuildsBySlabs(const schlieren::Scene& scene, const schlierenvtk::InputGrid& grid,
                   const schlierenvtk::IndexArrays& arrays);

// The settings checked and resolved for this grid, the memory checked.
// `held`: the samples this rank holds, when it renders a piece (by arrays).
Plan MakePlan(const schlieren::Scene& scene, vtkDataSet* input,
              const schlierenvtk::IndexArrays& arrays, bool cells, double held = -1);

// Refractive index by Gladstone-Dale, from density or from p and T, in the
// order the grid's samples are traced.
schlierenvtk::IndexField IndexFromArrays(vtkAlgorithm* self, const schlieren::Scene& scene,
                                         const schlierenvtk::IndexArrays& arrays,
                                         const schlierenvtk::InputGrid& grid);

// Renders through `medium` once it holds the field: the samples are freed
// first. False if the user aborted before the trace.
template <class M>
bool RenderThrough(vtkAlgorithm* self, const M& medium, const schlieren::Scene& scene,
                   const Plan& plan, Rendered& out, bool collective = false) {
  self->UpdateProgress(0.1);
  if (!collective && self->GetAbortExecute()) {
    return false;
  }
  ProgressAdapter progress(self, 0.1, 1.0, !collective);
  const schlieren::ResolvedScene& r = plan.Resolved;
  switch (scene.mode) {
  case schlieren::ImagingMode::Schlieren:
    out.Image = schlieren::renderSchlieren(medium, r.config, r.bench, &progress);
    break;
  case schlieren::ImagingMode::Interferometry:
    out.Image = schlieren::renderInterferogram(medium, r.config, r.interferometer, &progress);
    break;
  case schlieren::ImagingMode::BackgroundOrientedSchlieren: {
    schlieren::BosSetup bos = r.bos;
    if (!scene.backgroundImage.empty()) {
      bos.pattern = schlierenvtk::ReadBackgroundImage(scene.backgroundImage);
    }
    out.Image = schlieren::renderBos(medium, r.config, bos, &progress);
    break;
  }
  default:
    out.Image = schlieren::renderShadowgraph(medium, r.config, &progress);
  }
  out.Layout = schlieren::imageLayout(medium.bounds(), r.config);
  return !out.Image.cancelled;
}

// The whole render: plan, index, trace, outputs. Throws on bad input; leaves
// the outputs empty when the user aborts. map null: the source-plane map is
// not wanted.
void Render(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataSet* input,
            const schlierenvtk::IndexArrays& arrays, bool cells, vtkImageData* film,
            vtkImageData* map);

} // namespace schlierenvtk
