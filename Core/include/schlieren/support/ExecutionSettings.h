#pragma once
// How many cores a stage runs on (see parallelFor in Parallel.h).
#include <cstddef>

namespace schlieren {

struct ExecutionSettings {
  int threads = 0;            // 0: all cores TBB offers; 1 behaves like serial
  bool serial = false;        // plain loop on the calling thread (debugging)
  std::size_t blockSize = 64; // rays per task
  bool runsSerially() const { return serial || threads == 1; }
};

} // namespace schlieren
