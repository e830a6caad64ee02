#include "schlieren/rays/TraceBatch.h"

#include "schlieren/support/Error.h"

#include <sstream>

namespace schlieren {

const char* toString(RayStatus s) {
  switch (s) {
  case RayStatus::Exited:
    return "exited";
  case RayStatus::StepLimit:
    return "step limit";
  case RayStatus::NonFinite:
    return "non-finite";
  case RayStatus::Reversed:
    return "reversed";
  }
  return "unknown";
}

void TraceSettings::validate() const {
  if (!std::isfinite(stepSize) || !(stepSize > 0.0)) {
    std::ostringstream s;
    s << "trace step size must be finite and positive, got " << stepSize;
    throw InvalidInput(s.str());
  }
  if (maxSteps == 0) throw InvalidInput("trace step limit must be at least 1");
  if (!std::isfinite(tolerance) || tolerance < 0)
    throw InvalidInput("trace tolerance must be finite and >= 0");
  if (tolerance > 0 && (scheme != StepScheme::RK4 || bfec))
    throw InvalidInput("adaptive steps (a trace tolerance) need RK4 without BFEC");
}

void RayBatch::resize(std::size_t n) {
  for (auto* v : {&x, &y, &z, &wx, &wy, &wz, &opl})
    v->resize(n);
  status.resize(n, RayStatus::StepLimit);
  steps.resize(n, 0);
}

void validateRays(const RayBatch& rays) {
  const std::size_t n = rays.size();
  for (auto* v : {&rays.y, &rays.z, &rays.wx, &rays.wy, &rays.wz, &rays.opl})
    if (v->size() != n) throw InvalidInput("ray batch arrays have different lengths");
  if (rays.status.size() != n || rays.steps.size() != n)
    throw InvalidInput("ray batch status/steps arrays have different lengths");
  for (std::size_t i = 0; i < n; ++i) {
    const Ray r = rays.get(i);
    const double len = length(r.w);
    if (r.r.hasNaN() || r.w.hasNaN() || !std::isfinite(r.opl) || std::fabs(len - 1.0) > 1e-9) {
      std::ostringstream s;
      s << "ray " << i << " has a non-finite start or a non-unit direction (|w| = " << len << ")";
      throw InvalidInput(s.str());
    }
  }
}

BatchStats summarize(const RayBatch& rays, bool cancelled) {
  BatchStats st;
  st.cancelled = cancelled;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    st.steps += rays.steps[i];
    switch (rays.status[i]) {
    case RayStatus::Exited:
      ++st.exited;
      break;
    case RayStatus::StepLimit:
      ++st.stepLimit;
      break;
    case RayStatus::NonFinite:
      ++st.nonFinite;
      break;
    case RayStatus::Reversed:
      ++st.reversed;
      break;
    }
  }
  return st;
}

} // namespace schlieren
