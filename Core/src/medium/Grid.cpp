#include "schlieren/medium/Grid.h"

#include "schlieren/support/Error.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace schlieren {

void UniformGrid::validate() const {
  static const char* axis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(origin[a])) {
      std::ostringstream s;
      s << "grid origin along " << axis[a] << " is not finite (" << origin[a] << ")";
      throw InvalidInput(s.str());
    }
    if (!std::isfinite(spacing[a]) || !(spacing[a] > 0.0)) {
      std::ostringstream s;
      s << "grid spacing along " << axis[a] << " must be finite and positive, got " << spacing[a];
      throw InvalidInput(s.str());
    }
    if (dims[a] < 4) {
      std::ostringstream s;
      s << "grid has " << dims[a] << " samples along " << axis[a]
        << "; the cubic B-spline needs at least 4";
      throw InvalidInput(s.str());
    }
  }
  const double total = double(dims[0]) * double(dims[1]) * double(dims[2]);
  if (total > double(std::numeric_limits<std::ptrdiff_t>::max() / 64)) {
    std::ostringstream s;
    s << "grid of " << dims[0] << " x " << dims[1] << " x " << dims[2]
      << " samples is too large to address";
    throw InvalidInput(s.str());
  }
}

} // namespace schlieren
