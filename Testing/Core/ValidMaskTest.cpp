#include "schlieren/medium/ValidMask.h"

#include "schlieren/medium/Lattice.h"

#include "schlieren/support/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

// A masked slab at the end of the grid: the valid samples are kept, the fill
// stays within the rim's range (a harmonic fill's maximum principle), and at
// the rim it steps by no more than 3 times the field's own largest step between
// neighbours (the most is at the slab's edges, where the rim's values meet the
// zero slope the fill keeps at the grid's faces), where one index for the whole
// slab would jump by up to half the rim's range (2.3e-3, 8 times). The masked
// samples held NaN.
TEST(ValidMask, SlabContinuesTheValidField) {
  const int nx = 7, ny = 16, nz = 12;
  const std::array<int, 3> dims{nx, ny, nz};
  std::vector<double> values(nx * ny * nz);
  std::vector<unsigned char> valid(values.size());
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int id = i + nx * (j + ny * k);
        valid[id] = i < 4;
        values[id] = valid[id] ? 1.0 + 1e-4 * (i + 2 * j - 3 * k) + 1e-6 * j * j : NAN;
      }
  const std::vector<double> before = values;
  EXPECT_EQ(schlieren::fillMaskedSamples(dims, valid.data(), values.data()),
            std::size_t(3 * ny * nz));
  double rimLo = HUGE_VAL, rimHi = -HUGE_VAL, fillLo = HUGE_VAL, fillHi = -HUGE_VAL, step = 0;
  for (std::size_t id = 0; id < values.size(); ++id) {
    const int i = int(id % nx);
    if (valid[id]) {
      EXPECT_EQ(values[id], before[id]);
    }
    if (i == 3) rimLo = std::min(rimLo, values[id]), rimHi = std::max(rimHi, values[id]);
    if (i >= 4) fillLo = std::min(fillLo, values[id]), fillHi = std::max(fillHi, values[id]);
    if (i == 4) step = std::max(step, std::fabs(values[id] - values[id - 1]));
  }
  const double ownStep = 3e-4; // along k; along j at most 2e-4 + 3.1e-5
  std::cout << "[valid mask] slab: fill range " << fillLo << " .. " << fillHi
            << " within the rim's " << rimLo << " .. " << rimHi << "; largest step at the rim "
            << step << " (the field's own largest step " << ownStep << ")\n";
  EXPECT_GE(fillLo, rimLo - 1e-15);
  EXPECT_LE(fillHi, rimHi + 1e-15);
  EXPECT_LT(step, 3 * ownStep);
}

// An enclosed hole in a linear field: the fill approaches the harmonic one,
// which for linear data is the field itself, with no step at the rim.
TEST(ValidMask, EnclosedHoleApproachesTheHarmonicFill) {
  const int n = 20;
  const std::array<int, 3> dims{n, n, n};
  std::vector<double> values(n * n * n), exact(values.size());
  std::vector<unsigned char> valid(values.size());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int id = i + n * (j + n * k);
        exact[id] = 1.0 + 1e-4 * (i - 0.5 * j + 2.0 * k);
        const bool hole = i >= 5 && i < 15 && j >= 6 && j < 14 && k >= 4 && k < 16;
        valid[id] = !hole;
        values[id] = hole ? NAN : exact[id];
      }
  const std::size_t masked = schlieren::fillMaskedSamples(dims, valid.data(), values.data());
  double worst = 0, range = 1e-4 * (9 + 0.5 * 7 + 2.0 * 11);
  for (std::size_t id = 0; id < values.size(); ++id)
    worst = std::max(worst, std::fabs(values[id] - exact[id]));
  std::cout << "[valid mask] " << masked << " masked samples in a 10 x 8 x 12 hole: worst "
            << "departure from the harmonic (linear) fill " << worst / range
            << " of the field's range across the hole\n";
  EXPECT_EQ(masked, 960u);
  EXPECT_LT(worst, 1e-4 * range);
}

TEST(ValidMask, AllValidIsUntouchedAndNoneValidThrows) {
  const std::array<int, 3> dims{4, 4, 4};
  std::vector<double> values(64, 1.5);
  std::vector<unsigned char> valid(64, 1);
  EXPECT_EQ(schlieren::fillMaskedSamples(dims, valid.data(), values.data()), 0u);
  EXPECT_EQ(values, std::vector<double>(64, 1.5));
  std::fill(valid.begin(), valid.end(), 0);
  try {
    schlieren::fillMaskedSamples(dims, valid.data(), values.data());
    ADD_FAILURE() << "no throw";
  } catch (const schlieren::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("none of the 64 samples"), std::string::npos) << e.what();
  }
}

// The fill from the masked nodes and their rim alone (a lattice held in
// pieces) is the whole lattice's fill to the bit: a ball and a slab at a face
// masked, on an uneven field.
TEST(ValidMask, NodesAloneFillAsTheWholeLattice) {
  const std::array<int, 3> dims{23, 17, 11};
  const std::size_t n = std::size_t(dims[0]) * dims[1] * dims[2];
  std::vector<unsigned char> valid(n, 1);
  std::vector<double> values(n);
  for (std::size_t id = 0; id < n; ++id) {
    const int i = int(id % 23), j = int(id / 23 % 17), k = int(id / (23 * 17));
    values[id] = 1.0003 + 1e-4 * std::sin(0.37 * i + 0.11 * j * j) * std::cos(0.5 * k);
    const double r2 = (i - 9) * (i - 9) + (j - 8) * (j - 8) + (k - 5) * (k - 5);
    if (r2 < 16 || i >= 20) valid[id] = 0;
  }
  const schlieren::Lattice grid(dims);
  std::vector<std::size_t> masked, rimIds;
  std::vector<double> rimValues;
  for (std::size_t id = 0; id < n; ++id) {
    if (!valid[id]) {
      masked.push_back(id);
      continue;
    }
    const auto ijk = grid.ijk(id);
    bool rim = false;
    for (int a = 0; a < 3; ++a) {
      if (ijk[std::size_t(a)] > 0 && !valid[id - grid.stride(a)]) rim = true;
      if (ijk[std::size_t(a)] + 1 < grid.dims[std::size_t(a)] && !valid[id + grid.stride(a)])
        rim = true;
    }
    if (rim) rimIds.push_back(id), rimValues.push_back(values[id]);
  }
  ASSERT_GT(masked.size(), 300u);
  const std::vector<double> alone = schlieren::fillMaskedNodes(dims, masked, rimIds, rimValues);
  schlieren::fillMaskedSamples(dims, valid.data(), values.data());
  ASSERT_EQ(alone.size(), masked.size());
  std::size_t differ = 0;
  for (std::size_t q = 0; q < masked.size(); ++q)
    differ += alone[q] != values[masked[q]] ? 1 : 0;
  EXPECT_EQ(differ, 0u);
  // A rim that misses a neighbour is an error, not a guess.
  rimIds.pop_back();
  rimValues.pop_back();
  EXPECT_THROW(schlieren::fillMaskedNodes(dims, masked, rimIds, rimValues),
               schlieren::InvalidInput);
}
