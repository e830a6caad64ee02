#pragma once
// Shared pieces of the speed-against-error harness: the film every method
// renders onto, the reference it is judged against, resource measurement and
// the CSV rows.
#include "schlieren/sensor/Rasterizer.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace bench {

// Light along +axis; the image axes are schlieren::imageAxes(axis).
struct Film {
  int axis = 2;
  int width = 128, height = 128;
  std::array<double, 4> window{0, 0, 0, 0}; // (u0, v0, u1, v1), m
  double screenDistance = 0;                // focus plane from the medium's mid-plane, m
  double margin = 2.0; // pixels of launched light around the window, as the imager does

  schlieren::PixelGrid pixels() const {
    return {width,
            height,
            window[0],
            window[1],
            (window[2] - window[0]) / width,
            (window[3] - window[1]) / height};
  }
  // The launched rectangle (u0, v0, u1, v1): window plus margin.
  std::array<double, 4> launch() const {
    const schlieren::PixelGrid g = pixels();
    return {window[0] - margin * g.du, window[1] - margin * g.dv, window[2] + margin * g.du,
            window[3] + margin * g.dv};
  }
};

// A square film of `pixels` over [-half, half]^2 with its focus plane at `screenDistance`.
inline Film squareFilm(int pixels, double half, double screenDistance) {
  Film f;
  f.width = f.height = pixels;
  f.window = {-half, -half, half, half};
  f.screenDistance = screenDistance;
  return f;
}

// An image as a method produced it.
struct Rendered {
  std::vector<double> irradiance; // width x height, u fastest
  std::uint64_t steps = 0;        // integration steps of all rays (or lines) traced
  std::size_t rays = 0;           // rays (or lines) traced
};

// The image a method is judged against. Errors are taken over the masked
// pixels, in units of the undisturbed background irradiance.
struct Reference {
  std::vector<double> value;
  std::vector<unsigned char> mask; // empty: all pixels
  double background = 1.0;
};

struct Errors {
  double rms = 0, max = 0;
};
Errors compare(const std::vector<double>& image, const Reference& ref);

// Wall time, CPU time of the process and memory of one run. Peak memory is
// the process's resident peak while the run lasted (Linux: the high-water
// mark is reset at start), and how far it rose above the resident size at start.
struct Usage {
  double wall = 0, cpu = 0, peakMB = 0, extraMB = 0;
};
class Meter {
public:
  Meter(); // starts measuring
  Usage stop() const;

private:
  double wall0_, cpu0_, rss0_;
};

// Mean of f(u, v) over [u0, u1] x [v0, v1] by n x n Gauss-Legendre (n <= 8).
template <class F>
double cellAverage(const F& f, double u0, double v0, double u1, double v1, int n = 6);

struct Row {
  std::string scene, mode, family, method, settings;
  int width = 0, height = 0;
  Usage use;
  std::uint64_t steps = 0;
  std::size_t rays = 0;
  Errors err;
  // Building the medium, when a family builds its own (not part of use.wall):
  // one-core seconds and storage bytes per input grid point; < 0: not measured.
  double buildSeconds = -1, bytesPerPoint = -1;
};
void writeCsv(const std::string& path, const std::vector<Row>& rows);

namespace detail {
// Nodes and weights on [-1, 1] for n = 4, 6, 8.
const double* gaussNodes(int n);
const double* gaussWeights(int n);
} // namespace detail

template <class F>
double cellAverage(const F& f, double u0, double v0, double u1, double v1, int n) {
  const double* x = detail::gaussNodes(n);
  const double* w = detail::gaussWeights(n);
  const double uc = 0.5 * (u0 + u1), vc = 0.5 * (v0 + v1), hu = 0.5 * (u1 - u0),
               hv = 0.5 * (v1 - v0);
  double sum = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      sum += w[a] * w[b] * f(uc + hu * x[a], vc + hv * x[b]);
  return sum / 4.0;
}

} // namespace bench
