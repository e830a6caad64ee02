#include "SchlierenLevelInput.h"

#include "SchlierenAMRCheck.h"
#include "SchlierenOutputs.h"
#include "SchlierenRender.h"

#include "vtkAMRBox.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkOverlappingAMR.h"
#include "vtkUniformGrid.h"

#include "schlieren/render/RenderLevels.h"
#include "schlieren/support/Error.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace schlierenvtk {

namespace {

using schlieren::InvalidInput;
using Cells = std::array<int, 3>;

std::string BlockText(unsigned level, unsigned k) {
  return "level " + std::to_string(level) + " block " + std::to_string(k);
}

// A box's low corner and cells per axis.
void BoxCells(const vtkAMRBox& box, Cells& lo, Cells& cells) {
  for (int a = 0; a < 3; ++a) {
    lo[std::size_t(a)] = box.GetLoCorner()[a];
    cells[std::size_t(a)] = box.GetHiCorner()[a] - box.GetLoCorner()[a] + 1;
  }
}

// Level 0's low cell and cells per axis (the domain), from its boxes.
void Domain(vtkOverlappingAMR* amr, Cells& lo, Cells& cells) {
  Cells hi{};
  lo = {INT32_MAX, INT32_MAX, INT32_MAX};
  hi = {INT32_MIN, INT32_MIN, INT32_MIN};
  for (unsigned k = 0; k < amr->GetNumberOfDataSets(0); ++k) {
    Cells blo, bc;
    BoxCells(amr->GetAMRBox(0, k), blo, bc);
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], blo[a]);
      hi[a] = std::max(hi[a], blo[a] + bc[a]);
    }
  }
  for (std::size_t a = 0; a < 3; ++a)
    cells[a] = hi[a] - lo[a];
}

// The domain's bounds and centre, dataset units.
void DomainBounds(vtkOverlappingAMR* amr, double lo[3], double hi[3], double centre[3]) {
  Cells dlo, dc;
  Domain(amr, dlo, dc);
  double h[3];
  amr->GetSpacing(0, h);
  const double* origin = amr->GetOrigin();
  for (int a = 0; a < 3; ++a) {
    lo[a] = origin[a] + dlo[std::size_t(a)] * h[a];
    hi[a] = lo[a] + dc[std::size_t(a)] * h[a];
    centre[a] = 0.5 * (lo[a] + hi[a]);
  }
}

// The 4 nodes from `first` and their cubic Lagrange weights at t (fine cell
// centres of a box of `cells` along one axis): exact for a cubic.
void CubicWeights(double t, int cells, int& first, double w[4]) {
  first = std::clamp(int(std::floor(t)) - 1, 0, cells - 4);
  for (int q = 0; q < 4; ++q) {
    w[q] = 1;
    for (int m = 0; m < 4; ++m)
      if (m != q) w[q] *= (t - (first + m)) / double(q - m);
  }
}

// Coarse cells that level l + 1 covers take its values at their centres
// (finest first): the cubic through 4 x 4 x 4 of its cells where one of its
// boxes holds their r^3 cells and 4 along each axis, the mean of the finer
// cells over them elsewhere. A cubic's samples stay a cubic's, so the
// coarse spline under the blend is as exact as the data give it.
void Restrict(std::vector<schlieren::LevelBox>& coarse,
              const std::vector<schlieren::LevelBox>& fine, int r) {
  for (schlieren::LevelBox& c : coarse) {
    if (c.n.empty()) continue; // another rank's
    const std::size_t count = c.n.size();
    std::vector<double> sum(count, 0.0);
    std::vector<int> seen(count, 0);
    const auto at = [&c](const long ci[3]) {
      return std::size_t(ci[0] + c.cells[0] * (ci[1] + long(c.cells[1]) * ci[2]));
    };
    for (const schlieren::LevelBox& f : fine) {
      if (f.n.empty()) continue;
      for (int k = 0; k < f.cells[2]; ++k)
        for (int j = 0; j < f.cells[1]; ++j)
          for (int i = 0; i < f.cells[0]; ++i) {
            const int fi[3] = {f.lo[0] + i, f.lo[1] + j, f.lo[2] + k};
            long ci[3];
            bool inside = true;
            for (int a = 0; a < 3; ++a) {
              ci[a] = fi[a] / r - c.lo[std::size_t(a)];
              inside = inside && ci[a] >= 0 && ci[a] < c.cells[std::size_t(a)];
            }
            if (!inside) continue;
            sum[at(ci)] += f.n[std::size_t(i + f.cells[0] * (j + long(f.cells[1]) * k))];
            ++seen[at(ci)];
          }
    }
    const int whole = r * r * r;
    for (std::size_t q = 0; q < count; ++q)
      if (seen[q] == whole) c.n[q] = sum[q] / whole;
    for (const schlieren::LevelBox& f : fine) {
      if (f.n.empty() || std::min({f.cells[0], f.cells[1], f.cells[2]}) < 4) continue;
      long lo[3], hi[3]; // coarse cells whose r^3 finer cells lie in f
      for (std::size_t a = 0; a < 3; ++a) {
        lo[a] = std::max<long>((f.lo[a] + r - 1) / r, c.lo[a]);
        hi[a] = std::min<long>((f.lo[a] + f.cells[a]) / r, c.lo[a] + c.cells[a]);
      }
      for (long z = lo[2]; z < hi[2]; ++z)
        for (long y = lo[1]; y < hi[1]; ++y)
          for (long x = lo[0]; x < hi[0]; ++x) {
            const long g[3] = {x, y, z};
            int first[3];
            double w[3][4];
            for (std::size_t a = 0; a < 3; ++a)
              CubicWeights(double(g[a] * r - f.lo[a]) + 0.5 * (r - 1), f.cells[a], first[a], w[a]);
            double v = 0;
            for (int kk = 0; kk < 4; ++kk)
              for (int jj = 0; jj < 4; ++jj)
                for (int ii = 0; ii < 4; ++ii)
                  v += w[2][kk] * w[1][jj] * w[0][ii] *
                       f.n[std::size_t(first[0] + ii +
                                       f.cells[0] *
                                           (first[1] + jj + long(f.cells[1]) * (first[2] + kk)))];
            const long ci[3] = {x - c.lo[0], y - c.lo[1], z - c.lo[2]};
            c.n[at(ci)] = v;
          }
    }
  }
}

} // namespace

std::string LevelsRouteRefusal(vtkDataObject* input, const schlieren::Scene& scene,
                               const ScatteredInput::ArraySelection& select, bool& tell,
                               bool heldElsewhere) {
  tell = false;
  auto* amr = vtkOverlappingAMR::SafeDownCast(input);
  if (!amr || amr->GetNumberOfLevels() < 1) return "not a vtkOverlappingAMR";
  if (!AMRProblem(amr, heldElsewhere).empty())
    return "a faulty AMR (the composite route names what)";
  if (scene.medium.reconstruction.spacing > 0) {
    return "ReconstructionSpacing is set: the composite route's lattice at that spacing";
  }
  const unsigned levels = amr->GetNumberOfLevels();
  double h0[3];
  amr->GetSpacing(0, h0);
  const int ratio = levels > 1 ? amr->GetRefinementRatio(0u) : 2;
  if (ratio < 2 || ratio > 16) return "a refinement ratio outside 2 .. 16";
  for (unsigned l = 0; l < levels; ++l) {
    if (l + 1 < levels && amr->GetRefinementRatio(unsigned(l)) != ratio) {
      tell = true;
      return "the refinement ratio differs between levels (" + std::to_string(ratio) + " and " +
             std::to_string(amr->GetRefinementRatio(unsigned(l))) + " at level " +
             std::to_string(l) + "): the levels route takes one ratio";
    }
    double h[3];
    amr->GetSpacing(l, h);
    for (int a = 0; a < 3; ++a)
      if (std::abs(h[a] * std::pow(double(ratio), double(l)) - h0[a]) > 1e-6 * h0[a])
        return "a level's spacing is not level 0's over the ratio";
    for (unsigned k = 0; k < amr->GetNumberOfDataSets(l); ++k) {
      vtkUniformGrid* grid = amr->GetDataSet(l, k);
      if (!grid && heldElsewhere) continue;
      if (!grid) return BlockText(l, k) + " holds no grid";
      Cells lo, cells;
      BoxCells(amr->GetAMRBox(l, k), lo, cells);
      int dims[3];
      grid->GetDimensions(dims);
      for (int a = 0; a < 3; ++a)
        if (dims[a] - 1 != cells[std::size_t(a)]) return BlockText(l, k) + "'s grid is not its box";
      bool cellData = true;
      try {
        select(grid, cellData);
      } catch (const InvalidInput&) {
        return "the arrays' selection fails (the composite route names what)";
      }
      if (!cellData) {
        tell = true;
        return "the arrays are point data; the levels route (each level's spline, blended "
               "smoothly across the level boundaries) takes cell data: Point Data to Cell Data "
               "gives it";
      }
    }
  }
  Cells dlo, dc;
  Domain(amr, dlo, dc);
  double tiled = 0;
  for (unsigned k = 0; k < amr->GetNumberOfDataSets(0); ++k) {
    Cells lo, cells;
    BoxCells(amr->GetAMRBox(0, k), lo, cells);
    tiled += double(cells[0]) * cells[1] * cells[2];
  }
  if (tiled != double(dc[0]) * dc[1] * dc[2]) {
    tell = true;
    return "level 0's blocks do not tile its bounding box; the levels route needs level 0 "
           "over the whole domain";
  }
  if (std::min({dc[0], dc[1], dc[2]}) < 4) return "level 0 spans fewer than 4 cells on an axis";
  return {};
}

std::vector<double> BlockIndex(vtkOverlappingAMR* amr, unsigned level, unsigned k,
                               const ScatteredInput::ArraySelection& select,
                               const IndexSettings& settings, std::string& warning) {
  vtkUniformGrid* grid = amr->GetDataSet(level, k);
  bool cells = true;
  IndexArrays arrays = select(grid, cells);
  arrays.validMask = nullptr; // covered cells are replaced, blanked or not
  const int count = int(grid->GetNumberOfCells());
  schlieren::IndexField field;
  try {
    field = ComputeRefractiveIndex(arrays, settings, {count, 1, 1});
  } catch (const InvalidInput& e) {
    throw InvalidInput(BlockText(level, k) + ": " + e.what());
  }
  if (!field.warning.empty()) warning += (warning.empty() ? "" : " ") + field.warning;
  return std::move(field.n);
}

std::size_t BlockCells(vtkOverlappingAMR* amr, unsigned level, unsigned k) {
  Cells lo, cells;
  BoxCells(amr->GetAMRBox(level, k), lo, cells);
  return std::size_t(cells[0]) * std::size_t(cells[1]) * std::size_t(cells[2]);
}

schlieren::LevelHierarchy LevelsOf(vtkOverlappingAMR* amr, std::vector<std::vector<double>> n,
                                   double lengthScale, const double centre[3]) {
  schlieren::LevelHierarchy h;
  const unsigned levels = amr->GetNumberOfLevels();
  h.ratio = levels > 1 ? amr->GetRefinementRatio(0u) : 2;
  Cells dlo, dc;
  Domain(amr, dlo, dc);
  h.cells0 = dc;
  double h0[3];
  amr->GetSpacing(0, h0);
  const double* origin = amr->GetOrigin();
  double o[3];
  for (int a = 0; a < 3; ++a)
    o[a] = (origin[a] + dlo[std::size_t(a)] * h0[a] - centre[a]) * lengthScale;
  h.spacing0 = {h0[0] * lengthScale, h0[1] * lengthScale, h0[2] * lengthScale};
  h.origin = {o[0], o[1], o[2]};
  h.levels.resize(levels);
  long scale = 1;
  std::size_t block = 0;
  for (unsigned l = 0; l < levels; ++l, scale *= h.ratio) {
    for (unsigned k = 0; k < amr->GetNumberOfDataSets(l); ++k, ++block) {
      schlieren::LevelBox box;
      BoxCells(amr->GetAMRBox(l, k), box.lo, box.cells);
      for (std::size_t a = 0; a < 3; ++a)
        box.lo[a] -= int(dlo[a] * scale);
      box.n = std::move(n[block]);
      h.levels[l].push_back(std::move(box));
    }
  }
  for (unsigned l = levels; l-- > 1;)
    Restrict(h.levels[l - 1], h.levels[l], h.ratio);
  return h;
}

InputGrid LevelsGrid(vtkOverlappingAMR* amr) {
  InputGrid g;
  DomainBounds(amr, g.lo, g.hi, g.centre);
  double hf[3];
  amr->GetSpacing(amr->GetNumberOfLevels() - 1, hf);
  std::copy(hf, hf + 3, g.layer);
  g.kind = "vtkOverlappingAMR";
  return g;
}

void AddLevelsMarker(const schlieren::LevelHierarchy& levels, vtkImageData* film) {
  vtkNew<vtkIntArray> marker;
  marker->SetName("AMRLevels");
  marker->InsertNextValue(int(levels.levels.size()));
  film->GetFieldData()->AddArray(marker);
}

bool RenderLevels(vtkAlgorithm* self, const schlieren::Scene& scene, vtkOverlappingAMR* amr,
                  std::vector<std::vector<double>> n, vtkImageData* film, vtkImageData* map) {
  const InputGrid g = LevelsGrid(amr);
  const schlieren::LevelHierarchy levels = LevelsOf(amr, std::move(n), scene.lengthScale, g.centre);
  ProgressAdapter progress(self, true);
  const schlieren::RenderOutputs out =
      schlieren::renderLevels(scene, levels, OptionsFor(self, map != nullptr), &progress,
                              {g.centre[0], g.centre[1], g.centre[2]});
  if (out.cancelled) return false;
  WriteOutputs(scene, out.image, out.layout, g, film, map);
  AddLevelsMarker(levels, film);
  return true;
}

void RenderLevels(vtkAlgorithm* self, const schlieren::Scene& scene, vtkOverlappingAMR* amr,
                  const ScatteredInput::ArraySelection& select, vtkImageData* film,
                  vtkImageData* map) {
  std::string warning;
  std::vector<std::vector<double>> n;
  for (unsigned l = 0; l < amr->GetNumberOfLevels(); ++l)
    for (unsigned k = 0; k < amr->GetNumberOfDataSets(l); ++k)
      n.push_back(BlockIndex(amr, l, k, select, scene.medium, warning));
  if (!warning.empty()) vtkWarningWithObjectMacro(self, << warning);
  RenderLevels(self, scene, amr, std::move(n), film, map);
}

} // namespace schlierenvtk
