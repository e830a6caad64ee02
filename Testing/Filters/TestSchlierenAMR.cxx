// AMR hierarchies the composite route cannot take as one scene are refused
// naming the level, the block and the fix: a level of no grids, a level's
// spacing not its parent's over the ratio, a block outside the coarser
// level. Sound hierarchies (fine blocks across two coarse blocks among them,
// and a vtkNonOverlappingAMR) render.
#include "FilterTestSupport.h"

#include "vtkAMRBox.h"
#include "vtkAMRUtilities.h"
#include "vtkCellData.h"
#include "vtkNonOverlappingAMR.h"
#include "vtkOverlappingAMR.h"
#include "vtkUniformGrid.h"

#include <array>
#include <cmath>

namespace {

using schlierentest::ExpectRefused;
using schlierentest::Irradiance;
using schlierentest::UpdateCollectingErrors;

constexpr int kCoarse = 8;           // coarse cells per side of the unit cube
constexpr double kH = 1.0 / kCoarse; // their spacing (m)

// Cells lo .. lo + cells - 1 at spacing h, a density bump in the cell data.
vtkSmartPointer<vtkUniformGrid> Grid(std::array<int, 3> lo, std::array<int, 3> cells, double h) {
  auto g = vtkSmartPointer<vtkUniformGrid>::New();
  g->SetDimensions(cells[0] + 1, cells[1] + 1, cells[2] + 1);
  g->SetOrigin(lo[0] * h, lo[1] * h, lo[2] * h);
  g->SetSpacing(h, h, h);
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  rho->SetNumberOfTuples(g->GetNumberOfCells());
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c) {
    const int i = static_cast<int>(c % cells[0]), j = static_cast<int>(c / cells[0] % cells[1]),
              k = static_cast<int>(c / (cells[0] * cells[1]));
    const double x = (lo[0] + i + 0.5) * h - 0.5, y = (lo[1] + j + 0.5) * h - 0.5,
                 z = (lo[2] + k + 0.5) * h - 0.5;
    rho->SetValue(c, 1.2 + 0.3 * std::exp(-(x * x + y * y + z * z) / 0.02));
  }
  g->GetCellData()->AddArray(rho);
  return g;
}

vtkAMRBox Box(std::array<int, 3> lo, std::array<int, 3> cells) {
  return vtkAMRBox(
      lo.data(),
      std::array<int, 3>{lo[0] + cells[0] - 1, lo[1] + cells[1] - 1, lo[2] + cells[2] - 1}.data());
}

// The levels' blocks as {lo, cells} in each level's cells; ratio 2.
struct Block {
  std::array<int, 3> lo, cells;
  bool read = true; // false: its box declared, its grid missing (SetDataSet ignores null)
};
struct Hierarchy {
  std::vector<std::vector<Block>> levels;
  std::vector<double> spacing; // per level; else kH / 2^level
  std::vector<int> ratio;      // declared per level; else 2
};

vtkSmartPointer<vtkOverlappingAMR> Overlapping(const Hierarchy& spec) {
  auto amr = vtkSmartPointer<vtkOverlappingAMR>::New();
  std::vector<int> blocks;
  for (const auto& level : spec.levels)
    blocks.push_back(static_cast<int>(level.size()));
  amr->Initialize(static_cast<int>(blocks.size()), blocks.data());
  const double origin[3] = {0, 0, 0};
  amr->SetOrigin(origin);
  for (unsigned l = 0; l < spec.levels.size(); ++l) {
    const double h = l < spec.spacing.size() ? spec.spacing[l] : kH / std::pow(2.0, l);
    const double hs[3] = {h, h, h};
    amr->SetSpacing(l, hs);
    amr->SetRefinementRatio(l, l < spec.ratio.size() ? spec.ratio[l] : 2);
    for (unsigned k = 0; k < spec.levels[l].size(); ++k) {
      const Block& b = spec.levels[l][k];
      amr->SetAMRBox(l, k, Box(b.lo, b.cells));
      if (b.read) amr->SetDataSet(l, k, Grid(b.lo, b.cells, h));
    }
  }
  return amr;
}

// The whole cube coarse, the middle half fine.
Hierarchy TwoLevels() {
  return {{{{{0, 0, 0}, {kCoarse, kCoarse, kCoarse}}},
           {{{kCoarse / 2, kCoarse / 2, kCoarse / 2}, {kCoarse, kCoarse, kCoarse}}}},
          {},
          {}};
}

class FilterAMR : public ::testing::Test {
protected:
  void SetUp() override {
    this->F->SetImageResolution(16, 16);
    this->F->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "rho");
  }
  void Refused(vtkUniformGridAMR* amr, const std::vector<std::string>& fragments) {
    this->F->SetInputData(amr);
    vtkUniformGrid* coarse = amr->GetDataSet(0, 0);
    ExpectRefused(this->F, fragments, coarse ? coarse->GetCellData()->GetArray("rho") : nullptr);
  }
  // Renders without an error, the film lit.
  void Renders(vtkDataObject* input) {
    this->F->SetInputData(input);
    const auto errors = UpdateCollectingErrors(this->F);
    for (const std::string& m : errors.Filter)
      ADD_FAILURE() << m;
    vtkFloatArray* film = Irradiance(this->F->GetOutput());
    ASSERT_NE(film, nullptr);
    EXPECT_GT(film->GetRange()[1], 0.5);
  }
  vtkNew<vtkSchlierenImageFilter> F;
};

} // namespace

TEST_F(FilterAMR, SoundHierarchiesRender) {
  auto two = Overlapping(TwoLevels());
  vtkAMRUtilities::BlankCells(two);
  this->Renders(two);
  // Coarse blocks split at x = 4, a fine block across the split: it nests in
  // their union (neither alone), and a third level inside the second.
  Hierarchy split{{{{{0, 0, 0}, {4, 8, 8}}, {{4, 0, 0}, {4, 8, 8}}},
                   {{{4, 4, 4}, {8, 8, 8}}},
                   {{{12, 12, 12}, {8, 8, 8}}}},
                  {},
                  {}};
  auto three = Overlapping(split);
  vtkAMRUtilities::BlankCells(three);
  this->Renders(three);
}

TEST_F(FilterAMR, ALevelOfNoBlocks) {
  auto amr = vtkSmartPointer<vtkOverlappingAMR>::New();
  const int blocks[2] = {1, 0};
  amr->Initialize(2, blocks);
  const double origin[3] = {0, 0, 0}, h0[3] = {kH, kH, kH}, h1[3] = {kH / 2, kH / 2, kH / 2};
  amr->SetOrigin(origin);
  amr->SetSpacing(0, h0);
  amr->SetSpacing(1, h1);
  amr->SetAMRBox(0, 0, Box({0, 0, 0}, {kCoarse, kCoarse, kCoarse}));
  amr->SetDataSet(0, 0, Grid({0, 0, 0}, {kCoarse, kCoarse, kCoarse}, kH));
  this->Refused(amr, {"vtkOverlappingAMR: level 1 of 2 holds no blocks", "only the levels"});
}

TEST_F(FilterAMR, ALevelOfNullBlocks) {
  // As XMLUniformGridAMRReader gives a .vthb by default: the coarse level's
  // covered cells blanked, the fine level's grids not read.
  Hierarchy h = TwoLevels();
  h.levels[1][0].read = false;
  auto amr = Overlapping(h);
  vtkAMRUtilities::BlankCells(amr);
  this->Refused(amr, {"vtkOverlappingAMR: level 1 of 2: none of its 1 blocks holds a grid",
                      "DefaultNumberOfLevels", "read every level"});
}

TEST_F(FilterAMR, ANullBlockAmongOthers) {
  Hierarchy h = TwoLevels();
  h.levels[1] = {{{4, 4, 4}, {4, 8, 8}}, {{8, 4, 4}, {4, 8, 8}, false}};
  auto amr = Overlapping(h);
  vtkAMRUtilities::BlankCells(amr);
  this->Refused(amr, {"level 1 block 1 holds no grid (1 of level 1's 2 blocks", "a hole"});
}

TEST_F(FilterAMR, ARatioNotTheSpacings) {
  Hierarchy h = TwoLevels();
  h.ratio = {3, 2};
  this->Refused(Overlapping(h), {"level 1's spacing along x (0.0625) is not level 0's (0.125)",
                                 "declared refinement ratio 3", "SetRefinementRatio"});
}

TEST_F(FilterAMR, ASpacingNotTheRatio) {
  Hierarchy h = TwoLevels();
  h.spacing = {kH, kH / 3};
  this->Refused(Overlapping(h), {"level 1's spacing along x", "declared refinement ratio 2"});
}

TEST_F(FilterAMR, AGridAtAnotherSpacingThanItsLevel) {
  auto amr = Overlapping(TwoLevels());
  amr->GetDataSet(1, 0)->SetSpacing(kH / 4, kH / 4, kH / 4);
  this->Refused(amr,
                {"level 1 block 0: its grid's spacing along x is 0.03125, its level's 0.0625"});
}

TEST_F(FilterAMR, ABlockOutsideTheCoarserLevel) {
  // Fine cells 12 .. 19: coarse cells 6 .. 9, of which 8 and 9 lie past the
  // coarse level (0 .. 7).
  Hierarchy h = TwoLevels();
  h.levels[1] = {{{12, 12, 12}, {8, 8, 8}}};
  this->Refused(Overlapping(h), {"level 1 block 0 (cells 12 12 12 .. 19 19 19) does not nest in "
                                 "level 0: 56 of the 64 level-0 cells under it lie outside",
                                 "extend level 0 or shrink the block"});
}

TEST_F(FilterAMR, ABlockOverAGapBetweenCoarseBlocks) {
  Hierarchy h{{{{{0, 0, 0}, {3, 8, 8}}, {{5, 0, 0}, {3, 8, 8}}}, {{{4, 4, 4}, {8, 8, 8}}}}, {}, {}};
  this->Refused(Overlapping(h), {"level 1 block 0", "does not nest in level 0: 32 of the 64",
                                 "(the first, cell 3 2 2)"});
}

TEST_F(FilterAMR, AGridAwayFromItsBox) {
  auto amr = Overlapping(TwoLevels());
  amr->GetDataSet(1, 0)->SetOrigin(0.5, 0.25, 0.25);
  this->Refused(amr, {"level 1 block 0: its grid starts at x = 0.5, its AMR box (cells 4 .. 11 "
                      "at spacing 0.0625) at 0.25",
                      "place the grid at its box"});
}

// A non-overlapping hierarchy: the coarse level around the middle half (6
// slabs), the fine level in it.
TEST_F(FilterAMR, NonOverlappingRendersAndItsEmptyLevelIsRefused) {
  const std::vector<Block> coarse = {{{0, 0, 0}, {2, 8, 8}}, {{6, 0, 0}, {2, 8, 8}},
                                     {{2, 0, 0}, {4, 2, 8}}, {{2, 6, 0}, {4, 2, 8}},
                                     {{2, 2, 0}, {4, 4, 2}}, {{2, 2, 6}, {4, 4, 2}}};
  for (const bool fine : {true, false}) {
    auto amr = vtkSmartPointer<vtkNonOverlappingAMR>::New();
    const int blocks[2] = {static_cast<int>(coarse.size()), 1};
    amr->Initialize(2, blocks);
    for (unsigned k = 0; k < coarse.size(); ++k)
      amr->SetDataSet(0, k, Grid(coarse[k].lo, coarse[k].cells, kH));
    if (fine) {
      amr->SetDataSet(1, 0, Grid({4, 4, 4}, {8, 8, 8}, kH / 2));
      this->Renders(amr);
    } else {
      this->Refused(amr, {"vtkNonOverlappingAMR: level 1 of 2: none of its 1 blocks holds a grid"});
    }
  }
}

// A 2-D hierarchy (one point thick along z, its z spacing not refined, as
// ParaView's AMR Gaussian Pulse Source makes it): no volume, refused as a
// surface, not for its z spacing.
TEST_F(FilterAMR, ATwoDimensionalHierarchyIsRefusedAsASurface) {
  auto amr = vtkSmartPointer<vtkOverlappingAMR>::New();
  const int blocks[2] = {1, 1};
  amr->Initialize(2, blocks);
  const double origin[3] = {0, 0, 0};
  amr->SetOrigin(origin);
  for (unsigned l = 0; l < 2; ++l) {
    const double h = kH / (l + 1), spacing[3] = {h, h, kH};
    amr->SetSpacing(l, spacing);
    amr->SetRefinementRatio(l, 2);
    const int lo = l == 0 ? 0 : kCoarse / 2, cells = kCoarse;
    const int boxLo[3] = {lo, lo, 0}, boxHi[3] = {lo + cells - 1, lo + cells - 1, -1};
    amr->SetAMRBox(l, 0, vtkAMRBox(boxLo, boxHi));
    auto g = vtkSmartPointer<vtkUniformGrid>::New();
    g->SetDimensions(cells + 1, cells + 1, 1);
    g->SetOrigin(lo * h, lo * h, 0);
    g->SetSpacing(spacing);
    vtkNew<vtkDoubleArray> rho;
    rho->SetName("rho");
    rho->SetNumberOfTuples(g->GetNumberOfCells());
    rho->Fill(1.2);
    g->GetCellData()->AddArray(rho);
    amr->SetDataSet(l, 0, g);
  }
  this->Refused(amr, {"vtkOverlappingAMR holds no volumetric cells", "give the volume"});
}
