#include "schlieren/support/Memory.h"

#include "schlieren/support/Error.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace schlieren {

double physicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? double(pages) * double(size) : 0.0;
}

namespace {
// SCHLIEREN_MEMORY_BUDGET (bytes): a per-process budget below the machine's,
// as a cluster's batch system gives each rank; 0 or unset: none.
double memoryBudget() {
  const char* text = std::getenv("SCHLIEREN_MEMORY_BUDGET");
  const double v = text ? std::strtod(text, nullptr) : 0.0;
  return std::isfinite(v) && v > 0 ? v : 0.0;
}
} // namespace

void checkMemory(double bytes, const std::string& what) {
  const double budget = memoryBudget();
  if (budget > 0 && bytes > budget) {
    std::ostringstream s;
    s << what << " needs about " << bytes / 1e9 << " GB, more than this process's budget of "
      << budget / 1e9 << " GB (SCHLIEREN_MEMORY_BUDGET)";
    throw InvalidInput(s.str());
  }
  const double have = physicalMemoryBytes();
  if (have > 0 && bytes > 0.8 * have) {
    std::ostringstream s;
    s << what << " needs about " << bytes / 1e9 << " GB, more than the " << 0.8 * have / 1e9
      << " GB (80 % of " << have / 1e9 << " GB) this machine can give";
    throw InvalidInput(s.str());
  }
}

void throwOutOfMemory(const std::string& what, double bytes) {
  std::ostringstream s;
  s << "out of memory while allocating " << what << " (about " << bytes / 1e9
    << " GB with what it needs beside it; this machine has " << physicalMemoryBytes() / 1e9
    << " GB): lower the resolution or the sizes that set it";
  throw InvalidInput(s.str());
}

} // namespace schlieren
