#include "schlieren/medium/Spectral.h"

#include "schlieren/medium/Lattice.h"
#include "schlieren/support/Constants.h"
#include "schlieren/support/Error.h"
#include "schlieren/support/Memory.h"

#include <fftw3.h>
#include <tbb/enumerable_thread_specific.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>

namespace schlieren {

namespace {

// FFTW's planner is not thread-safe; executing a plan on other arrays is
// (planned unaligned, so any offset into a buffer will do).
std::mutex& plannerMutex() {
  static std::mutex m;
  return m;
}

struct Buffer {
  double* p = nullptr;
  explicit Buffer(std::size_t n)
      : p(static_cast<double*>(fftw_malloc(sizeof(double) * std::max<std::size_t>(n, 1)))) {
    if (!p) throw std::bad_alloc();
  }
  ~Buffer() { fftw_free(p); }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
};

struct Plan {
  fftw_plan p = nullptr;
  Plan(int n, fftw_r2r_kind kind) {
    Buffer a{std::size_t(n)}, b{std::size_t(n)};
    std::lock_guard<std::mutex> lock(plannerMutex());
    p = fftw_plan_r2r_1d(n, a.p, b.p, kind, FFTW_ESTIMATE | FFTW_UNALIGNED);
    if (!p) throw InvalidInput("FFTW could not plan a transform of length " + std::to_string(n));
  }
  ~Plan() {
    std::lock_guard<std::mutex> lock(plannerMutex());
    fftw_destroy_plan(p);
  }
  Plan(const Plan&) = delete;
  Plan& operator=(const Plan&) = delete;
};

// Runs `lineOp(in, out)` on every line along `axis` of an x-fastest volume of
// `dims`, writing lines of length outLen into a volume whose `axis` has outLen.
template <class LineOp>
std::vector<double> mapLines(const std::vector<double>& src, const std::array<int, 3>& dims,
                             int axis, int outLen, const ExecutionSettings& ex,
                             const LineOp& lineOp) {
  std::array<int, 3> od = dims;
  od[axis] = outLen;
  const Lattice from(dims), to(od);
  std::vector<double> dst(to.count());
  const std::ptrdiff_t inStride[3] = {1, std::ptrdiff_t(from.stride(1)),
                                      std::ptrdiff_t(from.stride(2))};
  const std::ptrdiff_t outStride[3] = {1, std::ptrdiff_t(to.stride(1)),
                                       std::ptrdiff_t(to.stride(2))};
  const int ax = axis == 0 ? 1 : 0, bx = axis == 2 ? 1 : 2;
  const int inLen = dims[axis];
  tbb::enumerable_thread_specific<std::pair<std::unique_ptr<Buffer>, std::unique_ptr<Buffer>>>
      scratch([&] {
        return std::make_pair(std::make_unique<Buffer>(std::size_t(std::max(inLen, outLen) + 2)),
                              std::make_unique<Buffer>(std::size_t(std::max(inLen, outLen) + 2)));
      });
  auto run = [&](std::size_t b0, std::size_t b1) {
    auto& s = scratch.local();
    for (std::ptrdiff_t b = std::ptrdiff_t(b0); b < std::ptrdiff_t(b1); ++b)
      for (int a = 0; a < dims[ax]; ++a) {
        const double* in = src.data() + a * inStride[ax] + b * inStride[bx];
        double* out = dst.data() + a * outStride[ax] + b * outStride[bx];
        for (int k = 0; k < inLen; ++k)
          s.first->p[k] = in[k * inStride[axis]];
        lineOp(s.first->p, s.second->p);
        for (int k = 0; k < outLen; ++k)
          out[k * outStride[axis]] = s.second->p[k];
      }
  };
  parallelFor({0, std::size_t(dims[bx])}, ex, run);
  return dst;
}

} // namespace

std::vector<double> spectralUpsample(const UniformGrid& grid, const std::vector<double>& samples,
                                     int factor, UniformGrid& fine,
                                     const ExecutionSettings& ex) try {
  grid.validate();
  if (samples.size() != grid.sampleCount())
    throw InvalidInput("spectral upsampling: sample count does not match the grid");
  if (factor < 1 || factor > 8) {
    std::ostringstream s;
    s << "upsampling factor must be 1 .. 8, got " << factor;
    throw InvalidInput(s.str());
  }
  fine = grid;
  if (factor == 1) return samples;
  {
    // The last pass holds the fine samples twice, beside the caller's input.
    double fineCount = 1.0;
    for (int a = 0; a < 3; ++a)
      fineCount *= grid.centering == Centering::Cell ? factor * double(grid.dims[a])
                                                     : factor * (grid.dims[a] - 1.0) + 1.0;
    std::ostringstream s;
    s << "spectral upsampling of " << grid.dims[0] << " x " << grid.dims[1] << " x " << grid.dims[2]
      << " samples by " << factor;
    checkMemory(8.0 * (2.0 * fineCount + double(samples.size())), s.str());
  }
  const bool cell = grid.centering == Centering::Cell;
  std::vector<double> data = samples;
  std::array<int, 3> dims = grid.dims;
  for (int axis = 0; axis < 3; ++axis) {
    const int N = dims[axis], M = cell ? factor * N : factor * (N - 1) + 1;
    // Forward transform at N, zero-padded spectrum, inverse at M; the k = N - 1
    // term of DCT-I counts once at length N but twice inside a longer series.
    const Plan forward(N, cell ? FFTW_REDFT10 : FFTW_REDFT00);
    const Plan inverse(M, cell ? FFTW_REDFT01 : FFTW_REDFT00);
    const double norm = cell ? 1.0 / (2.0 * N) : 1.0 / (2.0 * (N - 1));
    data = mapLines(data, dims, axis, M, ex, [&](double* in, double* out) {
      fftw_execute_r2r(forward.p, in, out);
      for (int k = 0; k < N; ++k)
        in[k] = out[k] * norm;
      if (!cell) in[N - 1] *= 0.5;
      for (int k = N; k < M; ++k)
        in[k] = 0.0;
      fftw_execute_r2r(inverse.p, in, out);
    });
    dims[axis] = M;
    fine.dims[axis] = M;
    (axis == 0   ? fine.spacing.x
     : axis == 1 ? fine.spacing.y
                 : fine.spacing.z) = grid.spacing[axis] / factor;
  }
  return data;
} catch (const std::bad_alloc&) {
  std::ostringstream s;
  s << "spectral upsampling of " << grid.dims[0] << " x " << grid.dims[1] << " x " << grid.dims[2]
    << " samples by " << factor << " (Upsampling)";
  throwOutOfMemory(s.str(), 8.0 * double(samples.size()) * (2.0 * factor * factor * factor + 1));
}

std::vector<double> spectralDerivative(const UniformGrid& grid, const std::vector<double>& samples,
                                       int axis, const ExecutionSettings& ex) {
  grid.validate();
  if (samples.size() != grid.sampleCount())
    throw InvalidInput("spectral derivative: sample count does not match the grid");
  if (axis < 0 || axis > 2) throw InvalidInput("spectral derivative: axis must be 0, 1 or 2");
  const bool cell = grid.centering == Centering::Cell;
  const int N = grid.dims[axis];
  const double h = grid.spacing[axis];
  if (cell) {
    // f_j = (1/2N)[Y0 + 2 sum Y_k cos(pi k (j+1/2)/N)], so f'(x_j) is a DST-III of
    // -pi k/(N h) Y_k: RODFT01 pairs input m-1 with frequency m.
    const Plan forward(N, FFTW_REDFT10), inverse(N, FFTW_RODFT01);
    return mapLines(samples, grid.dims, axis, N, ex, [&](double* in, double* out) {
      fftw_execute_r2r(forward.p, in, out);
      for (int m = 1; m < N; ++m)
        in[m - 1] = -kPi * m / (N * h) * out[m] / (2.0 * N);
      in[N - 1] = 0.0;
      fftw_execute_r2r(inverse.p, in, out);
    });
  }
  // Point data: DCT-I; the derivative is a DST-I over the interior points and
  // zero on the mirror planes.
  const Plan forward(N, FFTW_REDFT00), inverse(N - 2, FFTW_RODFT00);
  return mapLines(samples, grid.dims, axis, N, ex, [&](double* in, double* out) {
    fftw_execute_r2r(forward.p, in, out);
    const double L = (N - 1) * h;
    for (int m = 1; m <= N - 2; ++m)
      in[m - 1] = -kPi * m / L * out[m] / (2.0 * (N - 1));
    fftw_execute_r2r(inverse.p, in, out + 1);
    out[0] = 0.0;
    out[N - 1] = 0.0;
  });
}

} // namespace schlieren
