#pragma once
// The render on one rank as one call into the core (schlieren/render/Render.h),
// with what the core asks of the filter: progress and abort, warnings, the
// background image. The distributed render (SchlierenRenderPieces.h) shares
// them. Internal to the filter.
#include "SchlierenRefractiveIndex.h"
#include "SchlierenScatteredInput.h"

#include "vtkAlgorithm.h"

#include "schlieren/render/Render.h"

class vtkDataObject;
class vtkDataSet;
class vtkImageData;

namespace schlierenvtk {

// Forwards the core's progress to the filter; cancels when the user aborts
// (over several ranks the trace's rounds agree on that instead).
class ProgressAdapter final : public schlieren::ProgressObserver {
public:
  ProgressAdapter(vtkAlgorithm* algorithm, bool cancels) : Algorithm(algorithm), Cancels(cancels) {}
  bool report(double fraction) override {
    this->Algorithm->UpdateProgress(fraction);
    return !this->Cancels || !this->Algorithm->GetAbortExecute();
  }
  // ParaView's progress bar shows the text beside the filter's name; a
  // report at the progress reached shows it at once.
  void stage(const char* what) override {
    this->Algorithm->SetProgressText(what);
    this->Algorithm->UpdateProgress(this->Algorithm->GetProgress());
  }
  ~ProgressAdapter() override { this->Algorithm->SetProgressText(nullptr); }

private:
  vtkAlgorithm* Algorithm;
  bool Cancels;
};

// The core's options for this filter: its warnings as the filter's, the
// BackgroundImage read as a PNG.
schlieren::RenderOptions OptionsFor(vtkAlgorithm* self, bool sourceMap);

// The whole render: the core's, then the outputs. Throws on bad input;
// leaves the outputs empty when the user aborts. map null: the source-plane
// map is not wanted.
void Render(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataSet* input,
            const IndexArrays& arrays, bool cells, vtkImageData* film, vtkImageData* map);

// The render of an unstructured or composite input as one scene, each
// volumetric leaf's arrays selected by `select`.
void RenderScattered(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataObject* input,
                     const ScatteredInput::ArraySelection& select, vtkImageData* film,
                     vtkImageData* map);

// Tells the film's reader how a scattered input was reconstructed: its
// field data's "ReconstructionLevels" (1: one lattice; more: nested levels
// that follow the mesh's grading) and "ReconstructionSamples" (their nodes
// or cells).
void MarkReconstruction(vtkImageData* film, const schlieren::RenderOutputs& out);

} // namespace schlierenvtk
