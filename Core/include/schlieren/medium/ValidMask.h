#pragma once
// Samples that lie outside the flow, as resampling marks them (ParaView's
// Resample To Image writes vtkValidPointMask = 0 there: around a curved domain,
// inside solid bodies), carry no gas state. They are given a smooth
// continuation of the valid field, so that the fill adds no step of its own
// for light to refract at: layer by layer from the valid samples (each masked
// sample the mean of its already filled 6-neighbours), then relaxed towards
// the harmonic fill (red-black SOR sweeps with the valid samples held fixed;
// at the grid's faces the slope normal to the face is zero).
// A modelling choice, not a reconstruction: what lies outside a mesh (walls,
// bodies, other fluids) is unknown to the data, and solid bodies are not made
// opaque.
#include "schlieren/support/Parallel.h"

#include <array>
#include <cstddef>
#include <vector>

namespace schlieren {

// values: dims[0] * dims[1] * dims[2] samples, x fastest; valid: the same
// count, non-zero where the sample is valid. Overwrites the masked samples and
// returns how many there were. Throws InvalidInput when no sample is valid.
// Masked values are never read, so they may hold anything (NaN included).
// Deterministic: layers read a snapshot of the previous one, sweeps go by colour
// (in parallel as ex allows).
std::size_t fillMaskedSamples(const std::array<int, 3>& dims, const unsigned char* valid,
                              double* values, const ExecutionSettings& ex = {});

// The same fill where no one holds the whole lattice (its pieces on MPI
// ranks): masked, every masked node's id (x fastest, ascending); rimIds and
// rimValues, every valid node next to a masked one (ascending). Returns the
// masked nodes' values in masked's order, fillMaskedSamples's bit for bit:
// each node reads the same neighbours in the same order.
std::vector<double> fillMaskedNodes(const std::array<int, 3>& dims,
                                    const std::vector<std::size_t>& masked,
                                    const std::vector<std::size_t>& rimIds,
                                    const std::vector<double>& rimValues,
                                    const ExecutionSettings& ex = {});

} // namespace schlieren
