#pragma once
// The filter's input as the core asks for it (schlieren/render/Render.h):
// the dataset's grid described, and the refractive index from the selected
// arrays, slab by slab where the arrays allow, in the order the grid's
// samples are traced. Internal to the filter.
#include "SchlierenIndexSlabs.h"
#include "SchlierenInputGrid.h"
#include "SchlierenRefractiveIndex.h"

#include "schlieren/render/Render.h"

#include <optional>

class vtkDataSet;

namespace schlierenvtk {

class ArrayInput final : public schlieren::SceneInput {
public:
  // `input` may be null when the grid is set by hand (a rank's piece).
  ArrayInput(vtkDataSet* input, const IndexArrays& arrays, bool cells,
             const IndexSettings& settings);
  schlieren::SampleGrid describe(double lengthScale) override;
  bool bySlabs() const override;
  void slab(int k, double* out, bool rim) override;
  std::vector<double> all(std::string& warning) override;
  double valuesPerSample() const override;

  // The grid as described (its points handed to the core), in dataset units
  // where the outputs need them.
  InputGrid Grid;

private:
  vtkDataSet* Input;
  const IndexArrays& Arrays;
  bool Cells;
  const IndexSettings& Settings;
  std::optional<IndexSlabs> Slabs;
};

// The core's view of `grid`; its points are moved into it.
schlieren::SampleGrid ToSampleGrid(InputGrid& grid, double lengthScale);

} // namespace schlierenvtk
