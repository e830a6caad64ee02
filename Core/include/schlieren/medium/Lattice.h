#pragma once
// Index arithmetic of an x-fastest 3D lattice (VTK order): the one place where
// (i, j, k) becomes a linear index and back, for sample grids, padded
// coefficient volumes and brick or bin maps alike.
#include <array>
#include <cstddef>

namespace schlieren {

struct Lattice {
  std::array<std::size_t, 3> dims{0, 0, 0};

  constexpr Lattice() = default;
  constexpr Lattice(std::size_t nx, std::size_t ny, std::size_t nz) : dims{nx, ny, nz} {}
  // From signed extents (grid dims, bin counts); they must not be negative.
  template <class Int>
  constexpr explicit Lattice(const Int (&d)[3])
      : dims{std::size_t(d[0]), std::size_t(d[1]), std::size_t(d[2])} {}
  constexpr explicit Lattice(const std::array<int, 3>& d)
      : dims{std::size_t(d[0]), std::size_t(d[1]), std::size_t(d[2])} {}

  constexpr std::size_t count() const { return dims[0] * dims[1] * dims[2]; }
  constexpr std::size_t index(std::size_t i, std::size_t j, std::size_t k) const {
    return (k * dims[1] + j) * dims[0] + i;
  }
  // Linear distance between neighbours along axis 0, 1 or 2.
  constexpr std::size_t stride(int axis) const {
    return axis == 0 ? 1 : axis == 1 ? dims[0] : dims[0] * dims[1];
  }
  // (i, j, k) of linear index q.
  constexpr std::array<std::size_t, 3> ijk(std::size_t q) const {
    return {q % dims[0], (q / dims[0]) % dims[1], q / (dims[0] * dims[1])};
  }
  constexpr bool contains(long i, long j, long k) const {
    return i >= 0 && j >= 0 && k >= 0 && std::size_t(i) < dims[0] && std::size_t(j) < dims[1] &&
           std::size_t(k) < dims[2];
  }
};

} // namespace schlieren
