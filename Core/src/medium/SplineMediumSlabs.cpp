// Building the spline derivative's coefficients slab by slab, in place.
#include "schlieren/medium/SplineMedium.h"

#include "schlieren/medium/PrefilterInPlace.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Memory.h"
#include "schlieren/support/Summation.h"

#include <new>
#include <sstream>

namespace schlieren {

namespace {

std::string describe(const UniformGrid& g) {
  std::ostringstream s;
  s << "a spline medium of " << g.dims[0] << " x " << g.dims[1] << " x " << g.dims[2] << " samples";
  return s.str();
}

void checkAmbient(double a) {
  if (!std::isfinite(a) || !(a > 0.0)) {
    std::ostringstream s;
    s << "ambient refractive index must be finite and positive, got " << a;
    throw InvalidInput(s.str());
  }
}

// Sum and count of slab k's samples on the grid's boundary, as
// boundaryMeanIndex adds them.
void addBoundary(const double* slab, const std::array<int, 3>& dims, int k, ExactSum& sum,
                 std::size_t& count) {
  const int interiorStep = std::max(1, dims[0] - 1);
  const bool kFace = k == 0 || k == dims[2] - 1;
  for (int j = 0; j < dims[1]; ++j) {
    const bool jFace = kFace || j == 0 || j == dims[1] - 1;
    const double* row = slab + std::size_t(j) * std::size_t(dims[0]);
    for (int i = 0; i < dims[0]; i += (jFace || i == dims[0] - 1) ? 1 : interiorStep) {
      sum.add(row[i]);
      ++count;
    }
  }
}

} // namespace

template <class Scalar>
SplineMedium<Scalar>::SplineMedium(const UniformGrid& grid, const SlabSource& slabs,
                                   double ambientIndex, const ExecutionSettings& ex)
    : grid_(grid), ambient_(ambientIndex), method_(GradientMethod::SplineDerivative) {
  grid_.validate();
  buildFromSlabs(slabs, std::isnan(ambientIndex), ex);
}

template <class Scalar>
void SplineMedium<Scalar>::buildFromSlabs(const SlabSource& slabs, bool boundaryAmbient,
                                          const ExecutionSettings& ex) try {
  if (!boundaryAmbient) checkAmbient(ambient_);
  initGeometry();
  checkMemory(estimatedBuildBytes(double(grid_.sampleCount()), method_), describe(grid_));
  coeff_.assign(padded_.count(), Scalar(0));
  const std::array<int, 3>& d = grid_.dims;
  const std::size_t nx = std::size_t(d[0]), ny = std::size_t(d[1]);
  std::vector<double> slab(nx * ny);
  if (boundaryAmbient) {
    // A bad sample leaves the mean NaN: the second pass names it.
    ExactSum sum;
    std::size_t count = 0;
    for (int k = 0; k < d[2]; ++k) {
      slabs(k, slab.data(), true);
      addBoundary(slab.data(), d, k, sum, count);
    }
    ambient_ = sum.value() / double(count);
  }
  for (int k = 0; k < d[2]; ++k) {
    slabs(k, slab.data(), false);
    for (std::size_t q = 0; q < slab.size(); ++q) {
      const double v = slab[q];
      if (!std::isfinite(v) || !(v > 0.0)) {
        std::ostringstream s;
        s << "refractive index at sample " << std::size_t(k) * slab.size() + q
          << " (i, j, k = " << q % nx << ", " << q / nx << ", " << k << ") is " << v
          << "; it must be finite and positive";
        throw InvalidInput(s.str());
      }
    }
    for (std::size_t j = 0; j < ny; ++j) {
      Scalar* row = coeff_.data() + padded_.index(kPad, j + kPad, std::size_t(k + kPad));
      for (std::size_t i = 0; i < nx; ++i)
        row[i] = Scalar(slab[j * nx + i] - ambient_);
    }
  }
  slab = {};
  checkAmbient(ambient_);
  prefilterPadded(coeff_.data(), grid_.dims, kPad, mirrorFor(grid_.centering), ex);
  buildQuietMap();
} catch (const std::bad_alloc&) {
  throwOutOfMemory(describe(grid_), estimatedBuildBytes(double(grid_.sampleCount()), method_));
}

template SplineMedium<float>::SplineMedium(const UniformGrid&, const SlabSource&, double,
                                           const ExecutionSettings&);
template SplineMedium<double>::SplineMedium(const UniformGrid&, const SlabSource&, double,
                                            const ExecutionSettings&);
template void SplineMedium<float>::buildFromSlabs(const SlabSource&, bool,
                                                  const ExecutionSettings&);
template void SplineMedium<double>::buildFromSlabs(const SlabSource&, bool,
                                                   const ExecutionSettings&);

} // namespace schlieren
