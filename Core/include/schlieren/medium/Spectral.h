#pragma once
// Spectral reconstruction on uniform grids (FFTW): band-limited upsampling of n
// by an integer factor, and spectral derivatives for grad n. The even symmetry
// matches the B-spline's mirror: half-sample (DCT-II/III) for cell-centred data,
// whole-sample (DCT-I) for point data, so both stages agree at the boundaries.
// Data whose derivative does not vanish at the walls ring there (Gibbs): use
// the spline derivative or finite differences for such fields.
#include "schlieren/medium/Grid.h"
#include "schlieren/support/Parallel.h"

#include <vector>

namespace schlieren {

// Upsamples x-fastest samples on `grid` by `factor` (1 .. 8) along every axis:
// cell data from N to factor N cells, point data from N to factor (N - 1) + 1
// points, over the same bounds. Returns the new samples and sets `fine` to
// their grid. Throws InvalidInput for a bad factor or size.
std::vector<double> spectralUpsample(const UniformGrid& grid, const std::vector<double>& samples,
                                     int factor, UniformGrid& fine,
                                     const ExecutionSettings& ex = {});

// d/d(axis) of the samples in world units (1/m per unit of the samples), from
// the cosine series of the even extension.
std::vector<double> spectralDerivative(const UniformGrid& grid, const std::vector<double>& samples,
                                       int axis, const ExecutionSettings& ex = {});

} // namespace schlieren
