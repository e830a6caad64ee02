// The batch tracer: identical bits for any thread count, agreement with the
// single-ray path, progress from the calling thread, cancellation, bad input.
#include "schlieren/rays/TraceBatch.h"
#include "schlieren/medium/SplineMedium.h"
#include "schlieren/support/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <thread>

using namespace schlieren;

namespace {

SplineMedium<float> wavyMedium(GradientMethod method) {
  UniformGrid g;
  g.dims = {40, 36, 32};
  g.spacing = {0.025, 0.025, 0.025};
  std::vector<double> s(g.sampleCount());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i)
        s[g.linearIndex(i, j, k)] =
            1.0 + 3e-3 * std::sin(0.7 * i + 0.3 * j) * std::cos(0.5 * k - 0.2 * i) +
            (i > 20 ? 1e-3 : 0.0); // a sharp front as well
  return SplineMedium<float>(g, s.data(), s.size(), 1.0, method);
}

RayBatch parallelRays(std::size_t n, double lateral) {
  RayBatch b;
  b.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = (i % 97) / 97.0, v = double(i / 97) / double(n / 97 + 1);
    b.set(i, Ray{{lateral * u, 0.9 * v, -0.3}, normalize({0.02 * u, -0.01, 1.0}), 0});
  }
  return b;
}

bool sameBits(const RayBatch& a, const RayBatch& b) {
  auto eq = [](const std::vector<double>& x, const std::vector<double>& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0;
  };
  return eq(a.x, b.x) && eq(a.y, b.y) && eq(a.z, b.z) && eq(a.wx, b.wx) && eq(a.wy, b.wy) &&
         eq(a.wz, b.wz) && eq(a.opl, b.opl) && a.status == b.status && a.steps == b.steps;
}

struct Recorder : ProgressObserver {
  std::thread::id caller = std::this_thread::get_id();
  std::vector<double> fractions;
  bool otherThread = false;
  int cancelAfter = -1;
  bool report(double f) override {
    otherThread |= std::this_thread::get_id() != caller;
    fractions.push_back(f);
    return cancelAfter < 0 || int(fractions.size()) < cancelAfter;
  }
};

// Cancels at the first report and remembers the share done by then.
struct CancelAtFirst : ProgressObserver {
  double at = -1;
  int calls = 0;
  bool report(double f) override {
    if (calls++ == 0) at = f;
    return false;
  }
};

// Untraced rays are the unfinished ones that took no step.
std::size_t tracedRays(const RayBatch& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < b.size(); ++i)
    n += b.status[i] != RayStatus::StepLimit || b.steps[i] > 0;
  return n;
}

} // namespace

TEST(TraceBatch, BitwiseIdenticalForAnyThreadCount) {
  for (GradientMethod method : {GradientMethod::SplineDerivative, GradientMethod::GridGradient}) {
    const auto medium = wavyMedium(method);
    TraceSettings ts;
    ts.stepSize = 0.01;
    RayBatch serial = parallelRays(6000, 0.95), one = serial, two = serial;
    const BatchStats s0 = traceBatch(medium, ts, serial, {0, true, 64});
    const BatchStats s1 = traceBatch(medium, ts, one, {1, false, 64});
    EXPECT_EQ(s0.steps, s1.steps);
    const BatchStats s2 = traceBatch(medium, ts, two, {2, false, 7});
    EXPECT_TRUE(sameBits(serial, one));
    EXPECT_TRUE(sameBits(serial, two));
    EXPECT_EQ(s0.steps, s2.steps);
    EXPECT_EQ(s0.exited, serial.size());
    EXPECT_GT(s0.steps, 6000u * 60u);
  }
}

TEST(TraceBatch, MatchesSingleRayPath) {
  const auto medium = wavyMedium(GradientMethod::SplineDerivative);
  TraceSettings ts;
  ts.stepSize = 0.01;
  ts.system = RaySystem::OpticalVector;
  RayBatch b = parallelRays(500, 0.9);
  const RayBatch start = b;
  traceBatch(medium, ts, b);
  for (std::size_t i = 0; i < b.size(); ++i) {
    const TraceResult r = traceRay(medium, ts, start.get(i));
    ASSERT_EQ(r.ray.r.x, b.x[i]);
    ASSERT_EQ(r.ray.w.z, b.wz[i]);
    ASSERT_EQ(r.status, b.status[i]);
  }
}

TEST(TraceBatch, ProgressFromCallingThreadAndCancel) {
  const auto medium = wavyMedium(GradientMethod::SplineDerivative);
  TraceSettings ts;
  ts.stepSize = 0.02;
  RayBatch b = parallelRays(5000, 0.9);
  Recorder rec;
  const BatchStats st = traceBatch(medium, ts, b, {2, false, 16}, &rec);
  EXPECT_FALSE(st.cancelled);
  EXPECT_FALSE(rec.otherThread);
  ASSERT_GE(rec.fractions.size(), 10u);
  for (std::size_t i = 1; i < rec.fractions.size(); ++i)
    EXPECT_GT(rec.fractions[i], rec.fractions[i - 1]);
  EXPECT_EQ(rec.fractions.back(), 1.0);

  RayBatch c = parallelRays(5000, 0.9);
  Recorder stop;
  stop.cancelAfter = 3;
  const BatchStats sc = traceBatch(medium, ts, c, {2, false, 16}, &stop);
  EXPECT_TRUE(sc.cancelled);
  EXPECT_EQ(stop.fractions.size(), 3u);
  EXPECT_GT(sc.stepLimit, 4000u); // untraced rays are reported as unfinished
  EXPECT_EQ(c.steps.back(), 0u);
}

// A cancel acts at the granularity of a block of rays, however long the batch:
// the first report comes after the calling thread's first block, and once it
// returns false only the blocks other threads are in finish. Counts, not times.
TEST(TraceBatch, CancelStopsWithinABlockOfRays) {
  const auto medium = wavyMedium(GradientMethod::SplineDerivative);
  TraceSettings ts;
  ts.stepSize = 0.002; // about 400 steps a ray: a block is slow next to a report
  for (const ExecutionSettings ex :
       {ExecutionSettings{1, true, 64}, ExecutionSettings{2, false, 64}}) {
    RayBatch b = parallelRays(20000, 0.9);
    CancelAtFirst stop;
    const BatchStats st = traceBatch(medium, ts, b, ex, &stop);
    EXPECT_TRUE(st.cancelled);
    EXPECT_EQ(stop.calls, 1);
    const std::size_t requested = std::size_t(std::llround(stop.at * double(b.size())));
    const std::size_t traced = tracedRays(b);
    EXPECT_GE(st.stepLimit, b.size() - traced); // the untraced rays are unfinished
    if (ex.serial) {
      EXPECT_EQ(requested, ex.blockSize);
      EXPECT_EQ(traced, requested);
    } else {
      // Each other thread finishes the block it is in (slack for a report
      // that is descheduled while they go on).
      EXPECT_LE(traced, requested + 4 * ex.blockSize) << "requested at " << requested;
    }
  }
}

TEST(TraceBatch, RejectsBadInput) {
  const auto medium = wavyMedium(GradientMethod::SplineDerivative);
  TraceSettings ts;
  RayBatch b = parallelRays(10, 0.5);
  EXPECT_THROW(traceBatch(medium, ts, b), InvalidInput); // step size 0
  ts.stepSize = std::nan("");
  EXPECT_THROW(traceBatch(medium, ts, b), InvalidInput);
  ts.stepSize = 0.01;
  b.wx[7] = 0.5; // not a unit vector
  try {
    traceBatch(medium, ts, b);
    ADD_FAILURE() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("ray 7"), std::string::npos) << e.what();
  }
  b = parallelRays(10, 0.5);
  b.z[3] = INFINITY;
  EXPECT_THROW(traceBatch(medium, ts, b), InvalidInput);
  b.z.pop_back();
  EXPECT_THROW(traceBatch(medium, ts, b), InvalidInput);
}
