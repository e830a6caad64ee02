// Adaptive steps end on the spline's knot planes (Trace.h, alignedStep). A
// step across a knot straddles a jump of the spline's third derivative, which
// the step error estimate does not see: off the knots, a tighter tolerance
// could land rays farther off than a looser one (on a thin shell, 1e-7 rad was
// 16 times worse than 1e-5). On the knots the error falls with the tolerance.
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/rays/TraceBatch.h"

#include "RayGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

using namespace schlieren;
using schlierentest::largestTurnError;

namespace {

// A thin spherical shell, about three cells thick: n = 1 + 1e-3 exp(-((r - R)/w)^2).
SplineMedium<float> shell() {
  UniformGrid g;
  g.dims = {48, 48, 48};
  const double h = 1.0 / 47;
  g.spacing = {h, h, h};
  g.origin = {-0.5, -0.5, -0.5};
  std::vector<double> n(g.sampleCount());
  for (int k = 0; k < 48; ++k)
    for (int j = 0; j < 48; ++j)
      for (int i = 0; i < 48; ++i) {
        const Vec3 p = g.worldFromIndex({double(i), double(j), double(k)});
        const double s = (length(p) - 0.3) / (1.5 * h);
        n[g.linearIndex(i, j, k)] = 1.0 + 1e-3 * std::exp(-s * s);
      }
  return SplineMedium<float>(g, n.data(), n.size(), 1.0);
}

RayBatch rays() {
  return schlierentest::offsetSquareAlongZ(24);
}

} // namespace

TEST(KnotAlignedSteps, TighterToleranceLandsCloserOnAThinShell) {
  const SplineMedium<float> medium = shell();
  const double cell = 1.0 / 47;
  const ExecutionSettings ex{1, false, 64};
  RayBatch ref = rays();
  TraceSettings fine;
  fine.stepSize = 0.02 * cell;
  traceBatch(medium, fine, ref, ex);

  double previous = INFINITY;
  std::uint64_t previousSteps = 0;
  for (double tolerance : {1e-5, 1e-7, 1e-9}) {
    TraceSettings ts;
    ts.stepSize = cell; // Standard's and Reference's largest step
    ts.tolerance = tolerance;
    RayBatch b = rays();
    const BatchStats st = traceBatch(medium, ts, b, ex);
    EXPECT_EQ(st.exited, b.size());
    const double error = largestTurnError(b, ref);
    std::cout << "tolerance " << tolerance << ": " << st.steps << " steps, largest direction error "
              << error << " rad\n";
    // Each tighter tolerance within 1.5 times the looser one's error (round-off
    // of the float spline and of the reference allowed), and taking more steps.
    EXPECT_LE(error, 1.5 * previous + 1e-12) << "tolerance " << tolerance;
    EXPECT_GT(st.steps, previousSteps);
    previous = error, previousSteps = st.steps;
  }
  // Measured: 2.2e-9, 2.6e-9 and 4.6e-10 rad; with steps free to end anywhere,
  // 2.3e-9, 4.7e-7 and 1.1e-7.
  EXPECT_LT(previous, 1e-9);
}
