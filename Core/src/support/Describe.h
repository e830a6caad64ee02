#pragma once
// How messages write numbers and sample positions, so that every check reads
// the same. Internal to the core's sources.
#include <array>
#include <cstddef>
#include <sstream>
#include <string>

namespace schlieren::detail {

// The shortest form that reads back as the same double: the value in a
// message is the one the data holds, and 532e-9 still reads 5.32e-07.
inline std::string formatValue(double v) {
  std::string out;
  for (int digits = 6; digits <= 17; ++digits) {
    std::ostringstream os;
    os.precision(digits);
    os << v;
    out = os.str();
    std::istringstream back(out);
    double read = 0;
    if (!(v == v) || ((back >> read) && read == v)) break;
  }
  return out;
}

// Six digits, for numbers computed from the data (n, K, a derived density).
inline std::string formatShort(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// "index 17 (i, j, k = 1, 4, 0)" for a sample of a dims[0] x dims[1] x dims[2]
// lattice, x fastest; "index 17" without a lattice (dims[0] <= 0).
inline std::string sampleLabel(std::size_t index, const std::array<int, 3>& dims) {
  std::string out = "index " + std::to_string(index);
  if (dims[0] <= 0 || dims[1] <= 0) return out;
  const std::size_t nx = std::size_t(dims[0]), ny = std::size_t(dims[1]);
  return out + " (i, j, k = " + std::to_string(index % nx) + ", " +
         std::to_string((index / nx) % ny) + ", " + std::to_string(index / (nx * ny)) + ")";
}

} // namespace schlieren::detail
