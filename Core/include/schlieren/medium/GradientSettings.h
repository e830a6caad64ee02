#pragma once
// Where the spline medium's grad n comes from (SplineMedium.h).

namespace schlieren {

enum class GradientMethod {
  SplineDerivative, // analytic derivative of the spline of n: 1 channel stored
  GridGradient,     // 4th-order central differences on the grid, splined like n: 4 channels
  Spectral,         // cosine-series derivatives on the grid, splined like n: 4 channels
};

} // namespace schlieren
