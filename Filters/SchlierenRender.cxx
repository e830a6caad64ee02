#include "SchlierenRender.h"

#include "SchlierenBackgroundImage.h"
#include "SchlierenOutputs.h"
#include "SchlierenSceneInput.h"

#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"

namespace schlierenvtk {

schlieren::RenderOptions OptionsFor(vtkAlgorithm* self, bool sourceMap) {
  schlieren::RenderOptions options;
  options.sourceMap = sourceMap;
  options.warn = [self](const std::string& text) { vtkWarningWithObjectMacro(self, << text); };
  options.readBackground = ReadBackgroundImage;
  return options;
}

void Render(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataSet* input,
            const IndexArrays& arrays, bool cells, vtkImageData* film, vtkImageData* map) {
  ArrayInput source(input, arrays, cells, scene.medium);
  ProgressAdapter progress(self, true);
  const schlieren::RenderOutputs out =
      schlieren::renderScene(scene, source, OptionsFor(self, map != nullptr), &progress);
  if (!out.cancelled) {
    WriteOutputs(scene, out.image, out.layout, source.Grid, film, map);
  }
}

void RenderScattered(vtkAlgorithm* self, const schlieren::Scene& scene, vtkDataObject* input,
                     const ScatteredInput::ArraySelection& select, vtkImageData* film,
                     vtkImageData* map) {
  ScatteredInput source(input, select, scene.medium);
  ProgressAdapter progress(self, true);
  const schlieren::RenderOutputs out =
      schlieren::renderScene(scene, source, OptionsFor(self, map != nullptr), &progress);
  if (!out.cancelled) {
    WriteOutputs(scene, out.image, out.layout, source.Grid, film, map);
    MarkReconstruction(film, out);
  }
}

void MarkReconstruction(vtkImageData* film, const schlieren::RenderOutputs& out) {
  vtkNew<vtkIntArray> levels;
  levels->SetName("ReconstructionLevels");
  levels->InsertNextValue(out.reconstructionLevels);
  film->GetFieldData()->AddArray(levels);
  vtkNew<vtkDoubleArray> samples;
  samples->SetName("ReconstructionSamples");
  samples->InsertNextValue(out.reconstructionSamples);
  film->GetFieldData()->AddArray(samples);
}

} // namespace schlierenvtk
