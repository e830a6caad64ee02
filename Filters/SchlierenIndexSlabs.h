#pragma once
// The refractive index slab by slab, straight from the VTK arrays, for the
// spline medium to build from without a whole volume of doubles (the index
// and the arrays converted). For density or pressure and temperature without
// mass fractions or a valid-point mask (those need the whole volume: see
// ComputeRefractiveIndex). Internal to the filter.
#include "SchlierenRefractiveIndex.h"

#include "vtkType.h"

#include <array>
#include <vector>

namespace schlierenvtk {

// True when ComputeRefractiveIndex's work can be done by IndexSlabs.
bool IndexBySlabs(const IndexArrays& arrays);

// fill(k, out, rim): n over z slab k in the order the trace takes it (axes
// marked in `reversed` run backwards), dims[0] x dims[1] values, x fastest;
// rim: only the volume's boundary samples, NaN for a bad one (the full slab
// names it). The checks and messages are ComputeRefractiveIndex's, with the
// arrays' indices.
class IndexSlabs {
public:
  IndexSlabs(const IndexArrays& arrays, const IndexSettings& settings,
             const std::array<int, 3>& dims, const std::array<bool, 3>& reversed);
  void operator()(int k, double* out, bool rim);

private:
  void Read(vtkDataArray* array, std::size_t first, std::vector<double>& out) const;
  // The interior slab k's rim: its first and last rows and the ends of the others.
  void Rim(int source, double* out);
  // n of `samples` (x fastest in a slab of the whole volume) into out.
  std::vector<double> Index(schlieren::GasSamples& samples, std::size_t first);

  const IndexArrays& Arrays;
  const IndexSettings& Settings;
  std::array<int, 3> Dims;
  std::array<bool, 3> Reversed;
  std::vector<double> A, B; // the slab's density, or pressure and temperature
  std::vector<vtkIdType> RimIds;
};

} // namespace schlierenvtk
