#pragma once
// The index the core assumes outside the grid, where it knows no data: one
// uniform value, the mean of n over the samples on the lattice's six boundary
// faces (the closest estimate the data itself offers).
#include <array>
#include <cstddef>

namespace schlieren {

// n: dims[0] x dims[1] x dims[2] samples, x fastest. 1 for an empty lattice.
// The samples are summed exactly (ExactSum), so that the pieces of a volume
// cut between ranks, each summing its own, give the whole's mean bit for bit.
double boundaryMeanIndex(const double* n, const std::array<int, 3>& dims);

} // namespace schlieren
