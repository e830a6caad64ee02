#include "schlieren/support/Memory.h"

#include "schlieren/support/Error.h"

#include <sys/resource.h>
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
// The soft limit of one resource in bytes; 0 for none.
double limitBytes(int resource) {
  rlimit r{};
  if (getrlimit(resource, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return 0.0;
  return double(r.rlim_cur);
}
} // namespace

double processMemoryBytes() {
  double have = physicalMemoryBytes();
  for (const int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    const double cap = limitBytes(resource);
    if (cap > 0 && (have <= 0 || cap < have)) have = cap;
  }
  return have;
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

double memoryAllowanceBytes() {
  const double have = processMemoryBytes(), budget = memoryBudget();
  return budget > 0 && (have <= 0 || budget < have) ? budget : have;
}

void checkMemory(double bytes, const std::string& what) {
  const double budget = memoryBudget();
  if (budget > 0 && bytes > budget) {
    std::ostringstream s;
    s << what << " needs about " << bytes / 1e9 << " GB, more than this process's budget of "
      << budget / 1e9 << " GB (SCHLIEREN_MEMORY_BUDGET)";
    throw InvalidInput(s.str());
  }
  const double have = processMemoryBytes();
  if (have > 0 && bytes > 0.8 * have) {
    std::ostringstream s;
    s << what << " needs about " << bytes / 1e9 << " GB, more than the " << 0.8 * have / 1e9
      << " GB (80 % of " << have / 1e9 << " GB) "
      << (have < physicalMemoryBytes() ? "this process's memory limit (ulimit) allows"
                                       : "this machine can give");
    throw InvalidInput(s.str());
  }
}

void throwOutOfMemory(const std::string& what, double bytes) {
  std::ostringstream s;
  s << "out of memory while allocating " << what << " (about " << bytes / 1e9
    << " GB with what it needs beside it; this process may have " << processMemoryBytes() / 1e9
    << " GB): lower the resolution or the sizes that set it";
  throw InvalidInput(s.str());
}

} // namespace schlieren
