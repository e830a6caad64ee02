#pragma once
// An unstructured or composite input as the core asks for it: the cells of
// every volumetric leaf (a vtkUnstructuredGrid's tetrahedra to polyhedra, the
// blocks of a multiblock or partitioned dataset) as one scene of scattered
// samples, which the core reconstructs on a lattice (schlieren/medium/
// ScatteredFit.h). Surface leaves (boundary patches) bend no light and are
// left out; blanked cells (vtkGhostType hidden, duplicate or refined cells,
// the last an AMR level's that a finer level covers; hidden points, a PLOT3D
// IBlank of 0) take no part. Internal to the filter.
#include "SchlierenInputGrid.h"
#include "SchlierenRefractiveIndex.h"

#include "vtkSmartPointer.h"

#include "schlieren/render/Render.h"

#include <functional>
#include <string>
#include <vector>

class vtkDataObject;
class vtkDataSet;

namespace schlierenvtk {

// The grid `input` is traced as directly: the input itself if it is an image,
// rectilinear or structured grid, the leaf of a composite whose only
// volumetric leaf is one; else null, and the input goes through the
// scattered route (ScatteredInput).
vtkDataSet* StructuredGrid(vtkDataObject* input);

class ScatteredInput final : public schlieren::SceneInput {
public:
  // The arrays of one leaf, as the filter selects them (throws naming what
  // is missing); `cells`: they are cell data.
  using ArraySelection = std::function<IndexArrays(vtkDataSet* leaf, bool& cells)>;
  ScatteredInput(vtkDataObject* input, ArraySelection select, const IndexSettings& settings);

  schlieren::SampleGrid describe(double lengthScale) override;
  bool bySlabs() const override { return false; }
  void slab(int, double*, bool) override;
  std::vector<double> all(std::string& warning) override;
  double valuesPerSample() const override;
  schlieren::ScatteredSamples scattered(std::string& warning) override;
  std::vector<std::uint8_t> covered(const schlieren::UniformGrid& lattice,
                                    std::string& warning) override;

  // Where the outputs lie, in dataset units (bounds, centre, layer).
  InputGrid Grid;

  struct Leaf {
    vtkSmartPointer<vtkDataSet> Data;
    std::string Name;        // for messages: the block's name or its index
    IndexArrays Arrays;      // selected on this leaf
    bool Cells = true;       // the arrays are cell data
    std::vector<char> Use;   // per cell: volumetric and not blanked
    std::size_t Samples = 0; // cells used (cell data) or their points (point data)
  };

private:
  vtkDataObject* Input;
  ArraySelection Select;
  const IndexSettings& Settings;
  double LengthScale = 1;
  std::vector<Leaf> Leaves;
};

} // namespace schlierenvtk
