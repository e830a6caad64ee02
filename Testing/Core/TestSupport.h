#pragma once
// Helpers shared by the core tests.
#include "schlieren/medium/AnalyticMedia.h"
#include "schlieren/medium/Grid.h"
#include "schlieren/rays/TraceBatch.h"
#include "schlieren/support/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace schlieren::testing {

// f at every sample of the grid, x fastest.
template <class F> std::vector<double> sampleOn(const UniformGrid& g, const F& f) {
  std::vector<double> s(g.sampleCount());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i)
        s[g.linearIndex(i, j, k)] = f(g.worldFromIndex({double(i), double(j), double(k)}));
  return s;
}

// The mean of f(wa, wb, wc) over a triangle, by barycentric weights: a sum over
// the n (n + 1) / 2 lattice cells, each at its centroid ((i + 1/3) / n, (j + 1/3) / n).
template <class F> double triangleMean(int n, const F& f) {
  double sum = 0;
  long count = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; i + j < n; ++j) {
      const double wa = (i + 1.0 / 3.0) / n, wb = (j + 1.0 / 3.0) / n, wc = 1 - wa - wb;
      sum += f(wa, wb, wc);
      ++count;
    }
  return sum / double(count);
}

// f must throw InvalidInput whose message contains every one of `words`.
inline void expectThrowsWith(const std::function<void()>& f,
                             const std::vector<std::string>& words) {
  try {
    f();
    ADD_FAILURE() << "no InvalidInput thrown";
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    for (const auto& w : words)
      EXPECT_NE(msg.find(w), std::string::npos) << msg << " lacks " << w;
  }
}

// The message of the InvalidInput that f throws; empty if it throws none.
template <class F> std::string errorOf(const F& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

// A non-empty message containing every one of `fragments`.
inline void expectMentions(const std::string& message, const std::vector<std::string>& fragments) {
  EXPECT_FALSE(message.empty());
  for (const std::string& f : fragments)
    EXPECT_NE(message.find(f), std::string::npos) << "'" << f << "' not in: " << message;
}

// The largest differences between two traces of the same rays.
struct RayDifference {
  double direction = 0, position = 0, opticalPath = 0;
};
inline RayDifference worstDifference(const RayBatch& a, const RayBatch& b) {
  RayDifference d;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) {
    const Ray ra = a.get(k), rb = b.get(k);
    d.direction = std::max(d.direction, length(ra.w - rb.w));
    d.position = std::max(d.position, length(ra.r - rb.r));
    d.opticalPath = std::max(d.opticalPath, std::fabs(ra.opl - rb.opl));
  }
  return d;
}

// n = 1 + 0.01 exp(-|r - c|^2 / (2 0.1^2)) in the unit cube, c its centre:
// negligible at the faces, so the mirror boundary does not matter.
inline GaussianBumpMedium unitCubeBump() {
  GaussianBumpMedium bump;
  bump.A = 0.01;
  bump.s = 0.1;
  bump.c = {0.5, 0.5, 0.5};
  bump.box = {{0, 0, 0}, {1, 1, 1}};
  return bump;
}

} // namespace schlieren::testing
