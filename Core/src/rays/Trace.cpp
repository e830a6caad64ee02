#include "schlieren/rays/TraceBatch.h"
#include "support/Describe.h"

#include "schlieren/support/Error.h"

#include <sstream>

namespace schlieren {

void TraceSettings::validate() const {
  if (!std::isfinite(stepSize) || !(stepSize > 0.0)) {
    std::ostringstream s;
    s << "trace step size must be finite and positive, got " << detail::formatValue(stepSize);
    throw InvalidInput(s.str());
  }
  if (maxSteps == 0) throw InvalidInput("trace step limit must be at least 1");
  if (!std::isfinite(tolerance) || tolerance < 0)
    throw InvalidInput("trace tolerance must be finite and >= 0");
  if (!std::isfinite(longestStep) || longestStep < 0 ||
      (longestStep > 0 && longestStep < stepSize)) {
    std::ostringstream s;
    s << "trace longest step must be 0 or finite and at least the step size "
      << detail::formatValue(stepSize) << ", got " << detail::formatValue(longestStep);
    throw InvalidInput(s.str());
  }
  if (anisotropic())
    for (int a = 0; a < 3; ++a)
      if (!(std::isfinite(cellScale[a]) && cellScale[a] > 0)) {
        std::ostringstream s;
        s << "trace cell scale along axis " << a << " must be finite and positive, got "
          << detail::formatValue(cellScale[a]);
        throw InvalidInput(s.str());
      }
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
  // By RayStatus value.
  std::size_t* const counts[] = {&st.exited, &st.stepLimit, &st.nonFinite, &st.reversed,
                                 &st.blocked};
  for (std::size_t i = 0; i < rays.size(); ++i) {
    st.steps += rays.steps[i];
    ++*counts[std::size_t(rays.status[i])];
  }
  return st;
}

} // namespace schlieren
