#pragma once
// An unstructured or composite input as the core asks for it: the cells of
// every volumetric leaf (a vtkUnstructuredGrid's tetrahedra to polyhedra, the
// blocks of a multiblock or partitioned dataset) as one scene of scattered
// samples, which the core reconstructs on a lattice (schlieren/medium/
// ScatteredFit.h). Surface leaves (boundary patches) bend no light and are
// left out; blanked cells (vtkGhostType hidden, duplicate or refined cells,
// the last an AMR level's that a finer level covers; hidden points, a PLOT3D
// IBlank of 0) take no part. Over several ranks, each holding its own cells,
// Gather brings the whole input's samples to rank 0, which reconstructs the
// lattice one rank holding everything reconstructs: the samples are put in
// one canonical order (by position, then value), and a point that cells on
// several ranks share sums their parts exactly. Internal to the filter.
#include "SchlierenDistributed.h"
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

// Samples in the canonical order Gather puts them in (by position, then
// value, volume and sides): any subset of the whole input's comes out in the
// whole's order.
void SortCanonically(schlieren::ScatteredSamples& samples);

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

  // Collective over the ranks, each holding its own cells (any may hold
  // none): the ranks agree on the whole input's bounds, rank 0 receives every
  // rank's samples and the lattice's coverage and then renders as one rank
  // holding the whole input would. Throws the first failing rank's error on
  // every rank.
  void Gather(ControllerExchange& exchange, const schlieren::Scene& scene);
  bool Gathered() const { return this->Whole.Done; }

  // Collective, for a fit in pieces (SchlierenScatteredPieces.h): the ranks
  // agree on the whole input's bounds (describe() then gives the whole
  // input's grid on every rank); each rank gets its share of the whole
  // input's samples, every sample on one rank (a point that cells on several
  // ranks share merged on one), in canonical order. `warning`: rank 0's.
  schlieren::ScatteredSamples Spread(ControllerExchange& exchange, const schlieren::Scene& scene,
                                     std::string& warning);
  // Collective after Spread: the lattice's coverage on rank 0 (empty
  // elsewhere), as Gather gathers it; `warning` (rank 0): leaves that overlap.
  // Whether this rank holds leaves, all of cell data: the samples it sends
  // for the fit are then its own (of point data, merged from shares that may
  // be other ranks': SentSamples counts the shares it sent).
  bool HasCellSamplesOnly() const {
    for (const Leaf& leaf : this->Leaves)
      if (!leaf.Cells) return false;
    return !this->Leaves.empty();
  }
  const schlieren::SampleGrid& SpreadGrid() const { return this->Whole.Description; }
  std::vector<std::uint8_t> CoverageOnRoot(ControllerExchange& exchange,
                                           const schlieren::UniformGrid& lattice,
                                           std::string& warning);

  // Where the outputs lie, in dataset units (bounds, centre, layer).
  InputGrid Grid;

  // What this rank gave in Gather: its samples (cells, or points before
  // those the ranks share are merged) and the bytes it sent.
  double SentSamples = 0, SentBytes = 0;

  struct Leaf {
    vtkSmartPointer<vtkDataSet> Data;
    std::string Name;      // for messages: the block's name or its index
    IndexArrays Arrays;    // selected on this leaf
    bool Cells = true;     // the arrays are cell data
    std::vector<char> Use; // per cell: volumetric and not blanked
    // Per cell of cell data: the first cell of the polyhedron it is a piece
    // of (SplitPolyhedra), or itself.
    std::vector<vtkIdType> Whole;
    std::size_t Samples = 0; // cells used (cell data) or their points (point data)
    double Id = 0;           // the leaf's flat index in the composite: the same on every rank
  };

private:
  // The leaves of this rank's input; the number of dataset leaves.
  int FindLeaves();
  // Collective: this rank's leaves, the whole input's bounds and leaves'
  // ids (Grid set from the bounds); throws on every rank if one fails.
  void AgreeOnBounds(ControllerExchange& exchange, const schlieren::Scene& scene, double lo[3],
                     double hi[3]);
  // This rank's samples as records (SchlierenScatteredInput.cxx).
  void Records(std::vector<double>& cells, std::vector<double>& points, std::string& warning);
  // The samples, in canonical order, from every rank's records.
  schlieren::ScatteredSamples Canonical(const std::vector<double>& cells,
                                        const std::vector<double>& points,
                                        double* perLeafSamples) const;
  // Per node of `lattice`: a bit for each of its probes that a used cell of
  // `leaf` holds (SchlierenScatteredInput.cxx).
  std::vector<std::uint8_t> Coverage(const Leaf& leaf, const schlieren::UniformGrid& lattice) const;

  // Rank 0's share after Gather.
  struct WholeInput {
    bool Done = false;
    schlieren::SampleGrid Description;
    schlieren::ScatteredSamples Samples;
    schlieren::UniformGrid Lattice;
    std::vector<std::uint8_t> Covered;
    std::string SamplesWarning, CoverWarning;
  } Whole;

  vtkDataObject* Input;
  ArraySelection Select;
  const IndexSettings& Settings;
  double LengthScale = 1;
  std::vector<Leaf> Leaves;
  std::vector<double> LeafIds; // the whole input's volumetric leaves (AgreeOnBounds)
  double DatasetLeaves = 0;
};

} // namespace schlierenvtk
