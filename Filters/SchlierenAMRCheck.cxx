#include "SchlierenAMRCheck.h"

#include "vtkAMRBox.h"
#include "vtkAMRInformation.h"
#include "vtkNonOverlappingAMR.h"
#include "vtkOverlappingAMR.h"
#include "vtkUniformGrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <vector>

namespace schlierenvtk {

namespace {

using Box = std::array<int, 6>; // lo i, j, k, hi i, j, k (cells, inclusive)

std::string Where(unsigned level, unsigned block) {
  return "level " + std::to_string(level) + " block " + std::to_string(block);
}

// Rounds towards minus infinity, as vtkAMRBox coarsens.
int FloorDiv(int a, int r) {
  return a >= 0 ? a / r : -((-a + r - 1) / r);
}

Box Cells(const vtkAMRBox& b) {
  return {b.GetLoCorner()[0], b.GetLoCorner()[1], b.GetLoCorner()[2],
          b.GetHiCorner()[0], b.GetHiCorner()[1], b.GetHiCorner()[2]};
}

// A level of no blocks, or of blocks without grids: the first such, or empty.
std::string EmptyLevel(vtkUniformGridAMR* amr, bool heldElsewhere) {
  const unsigned levels = amr->GetNumberOfLevels();
  for (unsigned l = 0; l < levels; ++l) {
    const unsigned blocks = amr->GetNumberOfDataSets(l);
    if (blocks == 0) {
      return "level " + std::to_string(l) + " of " + std::to_string(levels) +
             " holds no blocks: give the hierarchy only the levels that hold grids, or read "
             "that level's grids";
    }
    if (heldElsewhere) continue;
    unsigned missing = 0, first = blocks;
    for (unsigned k = 0; k < blocks; ++k) {
      if (!amr->GetDataSet(l, k)) {
        ++missing;
        first = std::min(first, k);
      }
    }
    if (missing == blocks) {
      return "level " + std::to_string(l) + " of " + std::to_string(levels) + ": none of its " +
             std::to_string(blocks) +
             " blocks holds a grid (not read; XMLUniformGridAMRReader reads "
             "DefaultNumberOfLevels levels, 1 unless set): read every level, or give the "
             "hierarchy only the levels read";
    }
    if (missing > 0) {
      return Where(l, first) + " holds no grid (" + std::to_string(missing) + " of level " +
             std::to_string(l) + "'s " + std::to_string(blocks) +
             " blocks hold none): the coarser cells under it would be left out, a hole in the "
             "data; read every block of the level";
    }
  }
  return {};
}

bool Near(double a, double b, double tolerance) {
  return std::fabs(a - b) <= tolerance * std::max(std::fabs(a), std::fabs(b));
}

// Level l's spacing against its parent's over the ratio (declared, or as VTK
// derives it: the spacings' quotient, truncated), and each grid's spacing
// against its level's.
std::string InconsistentSpacing(vtkOverlappingAMR* amr, std::vector<int>& ratios) {
  vtkAMRInformation* info = amr->GetAMRInfo();
  const unsigned levels = amr->GetNumberOfLevels();
  // An axis every grid is one point thick along (a 2-D hierarchy's third):
  // its spacing means nothing (such a hierarchy is refused later as a surface).
  bool flat[3] = {true, true, true};
  for (unsigned l = 0; l < levels; ++l) {
    for (unsigned k = 0; k < amr->GetNumberOfDataSets(l); ++k) {
      if (!amr->GetDataSet(l, k)) continue; // another rank's
      int dims[3];
      amr->GetDataSet(l, k)->GetDimensions(dims);
      for (int a = 0; a < 3; ++a)
        flat[a] = flat[a] && dims[a] <= 1;
    }
  }
  ratios.assign(levels, 0);
  std::vector<std::array<double, 3>> spacing(levels);
  for (unsigned l = 0; l < levels; ++l) {
    info->GetSpacing(l, spacing[l].data());
    for (int a = 0; a < 3; ++a) {
      if (flat[a]) continue;
      if (!(spacing[l][a] > 0) || !std::isfinite(spacing[l][a])) {
        std::ostringstream m;
        m << "level " << l << "'s spacing along "
          << "xyz"[a] << " is " << spacing[l][a]
          << ": set a positive spacing (vtkOverlappingAMR::SetSpacing)";
        return m.str();
      }
    }
  }
  const bool declared = info->HasRefinementRatio();
  for (unsigned l = 0; l + 1 < levels; ++l) {
    // (VTK's own derivation, which the filter does not run on its input.)
    const int ratio = declared ? info->GetRefinementRatio(l)
                               : static_cast<int>(spacing[l][0] / spacing[l + 1][0]);
    ratios[l] = ratio;
    for (int a = 0; a < 3; ++a) {
      if (flat[a] || (ratio >= 2 && Near(spacing[l + 1][a] * ratio, spacing[l][a], 1e-5))) {
        continue;
      }
      std::ostringstream m;
      m << "level " << l + 1 << "'s spacing along "
        << "xyz"[a] << " (" << spacing[l + 1][a] << ") is not level " << l << "'s ("
        << spacing[l][a] << ") divided by the " << (declared ? "declared" : "derived")
        << " refinement ratio " << ratio << " (that would be " << spacing[l][a] / std::max(ratio, 1)
        << ", the spacings' ratio is " << spacing[l][a] / spacing[l + 1][a]
        << "): set the ratio (vtkOverlappingAMR::SetRefinementRatio, an integer of 2 or more) "
           "or the spacing to match";
      return m.str();
    }
  }
  for (unsigned l = 0; l < levels; ++l) {
    for (unsigned k = 0; k < amr->GetNumberOfDataSets(l); ++k) {
      vtkUniformGrid* g = amr->GetDataSet(l, k);
      if (!g) continue; // another rank's
      const double* h = g->GetSpacing();
      for (int a = 0; a < 3; ++a) {
        if (flat[a] || Near(h[a], spacing[l][a], 1e-4)) continue;
        std::ostringstream m;
        m << Where(l, k) << ": its grid's spacing along "
          << "xyz"[a] << " is " << h[a] << ", its level's " << spacing[l][a]
          << ": give the grid its level's spacing, or the block to the level of its spacing";
        return m.str();
      }
    }
  }
  return {};
}

// Each grid where its AMR box puts it, and each box of a level above 0
// inside the union of its parent level's boxes (refined by the ratio).
std::string NotNested(vtkOverlappingAMR* amr, const std::vector<int>& ratios) {
  const unsigned levels = amr->GetNumberOfLevels();
  for (unsigned l = 0; l < levels; ++l) {
    double h[3];
    amr->GetSpacing(l, h);
    for (unsigned k = 0; k < amr->GetNumberOfDataSets(l); ++k) {
      const vtkAMRBox& box = amr->GetAMRBox(l, k);
      if (box.IsInvalid()) {
        return Where(l, k) + " has no AMR box: set one (vtkOverlappingAMR::SetAMRBox)";
      }
      if (!amr->GetDataSet(l, k)) continue; // another rank's
      double expected[3];
      amr->GetOrigin(l, k, expected);
      const double* origin = amr->GetDataSet(l, k)->GetOrigin();
      for (int a = 0; a < 3; ++a) {
        if (std::fabs(origin[a] - expected[a]) <= 0.01 * h[a]) continue;
        std::ostringstream m;
        m << Where(l, k) << ": its grid starts at "
          << "xyz"[a] << " = " << origin[a] << ", its AMR box (cells " << box.GetLoCorner()[a]
          << " .. " << box.GetHiCorner()[a] << " at spacing " << h[a] << ") at " << expected[a]
          << ": place the grid at its box, or give it the box it fills";
        return m.str();
      }
    }
  }
  for (unsigned l = 1; l < levels; ++l) {
    const int r = ratios[l - 1];
    std::vector<Box> parents;
    for (unsigned k = 0; k < amr->GetNumberOfDataSets(l - 1); ++k) {
      parents.push_back(Cells(amr->GetAMRBox(l - 1, k)));
    }
    for (unsigned k = 0; k < amr->GetNumberOfDataSets(l); ++k) {
      const Box fine = Cells(amr->GetAMRBox(l, k));
      // The parent cells under the block (an axis of no cells, a 2-D
      // hierarchy's third, is left as it is).
      Box under = fine;
      std::array<int, 3> n{};
      for (int a = 0; a < 3; ++a) {
        if (fine[a + 3] >= fine[a]) {
          under[a] = FloorDiv(fine[a], r);
          under[a + 3] = FloorDiv(fine[a + 3], r);
        }
        n[a] = std::max(1, under[a + 3] - under[a] + 1);
      }
      const std::size_t count = static_cast<std::size_t>(n[0]) * n[1] * n[2];
      std::vector<std::uint8_t> inside(count, 0);
      for (const Box& p : parents) {
        int lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
          const bool flat = under[a + 3] < under[a];
          lo[a] = flat ? 0 : std::max(p[a], under[a]) - under[a];
          hi[a] = flat ? 0 : std::min(p[a + 3], under[a + 3]) - under[a];
        }
        for (int z = lo[2]; z <= hi[2]; ++z)
          for (int y = lo[1]; y <= hi[1]; ++y)
            for (int x = lo[0]; x <= hi[0]; ++x)
              inside[(std::size_t(z) * n[1] + y) * n[0] + x] = 1;
      }
      const auto outside = std::count(inside.begin(), inside.end(), 0);
      if (outside == 0) continue;
      const std::size_t q =
          static_cast<std::size_t>(std::find(inside.begin(), inside.end(), 0) - inside.begin());
      const int cell[3] = {under[0] + int(q % n[0]), under[1] + int(q / n[0] % n[1]),
                           under[2] + int(q / (std::size_t(n[0]) * n[1]))};
      std::ostringstream m;
      m << Where(l, k) << " (cells " << fine[0] << " " << fine[1] << " " << fine[2] << " .. "
        << fine[3] << " " << fine[4] << " " << fine[5] << ") does not nest in level " << l - 1
        << ": " << outside << " of the " << inside.size() << " level-" << l - 1
        << " cells under it lie outside level " << l - 1 << "'s blocks (the first, cell " << cell[0]
        << " " << cell[1] << " " << cell[2]
        << "): a finer block must lie inside the coarser level's blocks; extend level " << l - 1
        << " or shrink the block";
      return m.str();
    }
  }
  return {};
}

} // namespace

std::string AMRProblem(vtkDataObject* input, bool heldElsewhere) {
  auto* amr = vtkUniformGridAMR::SafeDownCast(input);
  if (!amr) return {};
  const std::string type = amr->GetClassName();
  std::string problem = EmptyLevel(amr, heldElsewhere);
  if (problem.empty()) {
    if (auto* overlapping = vtkOverlappingAMR::SafeDownCast(amr)) {
      std::vector<int> ratios;
      problem = InconsistentSpacing(overlapping, ratios);
      if (problem.empty()) problem = NotNested(overlapping, ratios);
    }
  }
  return problem.empty() ? problem : type + ": " + problem + ".";
}

} // namespace schlierenvtk
