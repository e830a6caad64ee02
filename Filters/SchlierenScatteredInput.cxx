#include "SchlierenScatteredInput.h"

#include "SchlierenAMRCheck.h"

#include "vtkCellData.h"
#include "vtkCellTypes.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkDataSetAttributes.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRectilinearGrid.h"
#include "vtkSMPThreadLocalObject.h"
#include "vtkSMPTools.h"
#include "vtkStaticCellLocator.h"
#include "vtkStructuredGrid.h"
#include "vtkTetra.h"

#include "schlieren/support/Error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

namespace schlierenvtk {

namespace {

using schlieren::InvalidInput;

bool IsStructured(vtkDataObject* d) {
  return vtkImageData::SafeDownCast(d) || vtkRectilinearGrid::SafeDownCast(d) ||
         vtkStructuredGrid::SafeDownCast(d);
}

// Calls f(leaf, name) for every non-empty dataset leaf, in the composite's order.
template <class F> void ForEachLeaf(vtkDataObject* input, const F& f) {
  auto* composite = vtkCompositeDataSet::SafeDownCast(input);
  if (!composite) {
    if (auto* ds = vtkDataSet::SafeDownCast(input)) f(ds, std::string());
    return;
  }
  vtkSmartPointer<vtkCompositeDataIterator> it;
  it.TakeReference(composite->NewIterator());
  it->SkipEmptyNodesOn();
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem()) {
    auto* ds = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
    if (!ds) continue;
    std::string name;
    if (it->HasCurrentMetaData() && it->GetCurrentMetaData()->Has(vtkCompositeDataSet::NAME())) {
      name = it->GetCurrentMetaData()->Get(vtkCompositeDataSet::NAME());
    }
    if (name.empty()) name = "block " + std::to_string(it->GetCurrentFlatIndex());
    f(ds, name);
  }
}

bool HasVolumetricCells(vtkDataSet* ds) {
  const vtkIdType n = ds->GetNumberOfCells();
  for (vtkIdType c = 0; c < n; ++c) {
    if (vtkCellTypes::GetDimension(static_cast<unsigned char>(ds->GetCellType(c))) == 3) {
      return true;
    }
  }
  return false;
}

// A point array named as PLOT3D writes its blanking.
vtkDataArray* IBlankArray(vtkDataSet* ds) {
  for (const char* name : {"IBlank", "iblank", "IBLANK"}) {
    if (vtkDataArray* a = ds->GetPointData()->GetArray(name)) return a;
  }
  return nullptr;
}

// Per cell: volumetric, not hidden, duplicated or refined, and no corner hidden
// or blanked.
std::vector<char> UsableCells(vtkDataSet* ds) {
  const vtkIdType n = ds->GetNumberOfCells();
  std::vector<char> use(static_cast<std::size_t>(n), 0);
  vtkDataArray* cellGhosts = ds->GetCellData()->GetArray(vtkDataSetAttributes::GhostArrayName());
  vtkDataArray* pointGhosts = ds->GetPointData()->GetArray(vtkDataSetAttributes::GhostArrayName());
  vtkDataArray* iblank = IBlankArray(ds);
  // REFINEDCELL: an AMR level's cells that a finer level covers (VTK's AMR
  // blanking); vtkUniformGrid hides them, the same cells as any other leaf
  // type must be left out too.
  const int hiddenCell = vtkDataSetAttributes::HIDDENCELL | vtkDataSetAttributes::DUPLICATECELL |
                         vtkDataSetAttributes::REFINEDCELL;
  auto ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < n; ++c) {
    if (vtkCellTypes::GetDimension(static_cast<unsigned char>(ds->GetCellType(c))) != 3) continue;
    if (cellGhosts && (static_cast<int>(cellGhosts->GetTuple1(c)) & hiddenCell)) continue;
    bool ok = true;
    if (pointGhosts || iblank) {
      ds->GetCellPoints(c, ids);
      for (vtkIdType k = 0; k < ids->GetNumberOfIds() && ok; ++k) {
        const vtkIdType p = ids->GetId(k);
        if (pointGhosts &&
            (static_cast<int>(pointGhosts->GetTuple1(p)) & vtkDataSetAttributes::HIDDENPOINT)) {
          ok = false;
        }
        if (iblank && iblank->GetTuple1(p) == 0) ok = false;
      }
    }
    use[static_cast<std::size_t>(c)] = ok ? 1 : 0;
  }
  return use;
}

// What one cell contributes: its centroid, bounding-box sides and volume,
// in dataset units; tangled: it turns inside out in part (below).
struct CellShape {
  double centroid[3], sides[3], volume;
  bool tangled;
};

// A cell's volume from its tetrahedra (VTK's own decomposition, polyhedra
// included). For the linear types with a fixed node order, VTK's tetrahedra
// of a sound cell all have one orientation (all negative for a cell whose
// nodes run the other way, which is harmless); both orientations mean the
// cell folds through itself, and its volume and centroid mean nothing.
void CellVolume(vtkGenericCell* cell, vtkIdList* ids, vtkPoints* tets, CellShape& s) {
  cell->Triangulate(0, ids, tets);
  double positive = 0, negative = 0;
  for (vtkIdType t = 0; t + 3 < tets->GetNumberOfPoints(); t += 4) {
    double p[4][3];
    for (int k = 0; k < 4; ++k)
      tets->GetPoint(t + k, p[k]);
    const double v = vtkTetra::ComputeVolume(p[0], p[1], p[2], p[3]);
    (v > 0 ? positive : negative) += std::fabs(v);
  }
  s.volume = positive + negative;
  const int type = cell->GetCellType();
  const bool fixedOrder =
      type == VTK_TETRA || type == VTK_HEXAHEDRON || type == VTK_WEDGE || type == VTK_PYRAMID;
  // Round-off on a collapsed edge stays far below a millionth of the volume.
  s.tangled = fixedOrder && std::min(positive, negative) > 1e-6 * s.volume;
}

CellShape ShapeOf(vtkGenericCell* cell, vtkIdList* ids, vtkPoints* tets) {
  CellShape s{};
  vtkPoints* pts = cell->GetPoints();
  const vtkIdType n = pts->GetNumberOfPoints();
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (vtkIdType k = 0; k < n; ++k) {
    double p[3];
    pts->GetPoint(k, p);
    for (int a = 0; a < 3; ++a) {
      s.centroid[a] += p[a] / static_cast<double>(n);
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  for (int a = 0; a < 3; ++a)
    s.sides[a] = hi[a] - lo[a];
  CellVolume(cell, ids, tets, s);
  return s;
}

[[noreturn]] void Tangled(const std::string& leaf, vtkIdType cell, const CellShape& s) {
  std::ostringstream m;
  m << (leaf.empty() ? std::string() : leaf + ": ") << "cell " << cell
    << " is tangled: it folds through itself (its nodes out of order, or moved past each other; "
       "bounding box "
    << s.sides[0] << " x " << s.sides[1] << " x " << s.sides[2]
    << " dataset units): repair the mesh or blank the cell";
  throw InvalidInput(m.str());
}

[[noreturn]] void Degenerate(const std::string& leaf, vtkIdType cell, const CellShape& s) {
  std::ostringstream m;
  m << (leaf.empty() ? std::string() : leaf + ": ") << "cell " << cell << " is degenerate (volume "
    << s.volume << ", sides " << s.sides[0] << " x " << s.sides[1] << " x " << s.sides[2]
    << " dataset units): repair the mesh or blank the cell";
  throw InvalidInput(m.str());
}

// Cell c of ds, taken into `cell`: its shape, or an error naming it when it
// has no volume or folds through itself.
CellShape SoundShape(vtkDataSet* ds, vtkIdType c, const std::string& leaf, vtkGenericCell* cell,
                     vtkIdList* ids, vtkPoints* tets) {
  ds->GetCell(c, cell);
  const CellShape shape = ShapeOf(cell, ids, tets);
  if (!(shape.volume > 0)) Degenerate(leaf, c, shape);
  if (shape.tangled) Tangled(leaf, c, shape);
  return shape;
}

// Nodes that two leaves hold and whose six neighbours they hold too (so not
// just a face the leaves share): leaves that overlap without blanking.
std::string OverlapWarning(const schlieren::Lattice& index,
                           const std::vector<std::uint8_t>& twice) {
  std::size_t overlapped = 0;
  for (std::size_t q = 0; q < twice.size(); ++q) {
    if (!twice[q]) continue;
    const auto ijk = index.ijk(q);
    bool inner = true;
    for (int a = 0; a < 3 && inner; ++a) {
      const std::size_t i = ijk[static_cast<std::size_t>(a)], s = index.stride(a);
      inner =
          i > 0 && i + 1 < index.dims[static_cast<std::size_t>(a)] && twice[q - s] && twice[q + s];
    }
    if (inner) ++overlapped;
  }
  if (overlapped == 0) return {};
  std::ostringstream m;
  m << "leaves of the input overlap without blanking over " << overlapped
    << " lattice nodes: the reconstruction blends both there (each sample weighted by its "
       "cell's size); blank the cells that should not count (vtkGhostType hidden cells, or a "
       "PLOT3D IBlank of 0).";
  return m.str();
}

} // namespace

vtkDataSet* StructuredGrid(vtkDataObject* input) {
  if (IsStructured(input)) return vtkDataSet::SafeDownCast(input);
  if (!vtkCompositeDataSet::SafeDownCast(input)) return nullptr;
  // A faulty AMR is refused on the scattered route, by name (ScatteredInput::describe).
  if (!AMRProblem(input).empty()) return nullptr;
  vtkDataSet* sole = nullptr;
  int volumetric = 0;
  ForEachLeaf(input, [&](vtkDataSet* ds, const std::string&) {
    if (HasVolumetricCells(ds)) {
      ++volumetric;
      sole = ds;
    }
  });
  return volumetric == 1 && IsStructured(sole) ? sole : nullptr;
}

ScatteredInput::ScatteredInput(vtkDataObject* input, ArraySelection select,
                               const IndexSettings& settings)
    : Input(input), Select(std::move(select)), Settings(settings) {}

schlieren::SampleGrid ScatteredInput::describe(double lengthScale) {
  this->LengthScale = lengthScale;
  this->Leaves.clear();
  const std::string amr = AMRProblem(this->Input);
  if (!amr.empty()) throw InvalidInput(amr);
  int leaves = 0;
  ForEachLeaf(this->Input, [&](vtkDataSet* ds, const std::string& name) {
    ++leaves;
    if (!HasVolumetricCells(ds)) return; // a surface: bends no light
    Leaf leaf;
    leaf.Data = ds;
    leaf.Name = name;
    try {
      leaf.Arrays = this->Select(ds, leaf.Cells);
    } catch (const InvalidInput& e) {
      throw InvalidInput(name.empty() ? e.what() : name + ": " + e.what());
    }
    leaf.Arrays.validMask = nullptr; // blanking is by cells here
    leaf.Use = UsableCells(ds);
    if (leaf.Cells) {
      leaf.Samples = static_cast<std::size_t>(std::count(leaf.Use.begin(), leaf.Use.end(), 1));
    } else {
      std::vector<char> used(static_cast<std::size_t>(ds->GetNumberOfPoints()), 0);
      auto ids = vtkSmartPointer<vtkIdList>::New();
      for (vtkIdType c = 0; c < ds->GetNumberOfCells(); ++c) {
        if (!leaf.Use[static_cast<std::size_t>(c)]) continue;
        ds->GetCellPoints(c, ids);
        for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
          used[static_cast<std::size_t>(ids->GetId(k))] = 1;
        }
      }
      leaf.Samples = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
    }
    if (leaf.Samples > 0) this->Leaves.push_back(std::move(leaf));
  });
  const std::string type = this->Input ? this->Input->GetClassName() : "(none)";
  if (this->Leaves.empty()) {
    throw InvalidInput("the " + type + " holds no volumetric cells that are not blanked (" +
                       std::to_string(leaves) +
                       " dataset leaves, all surfaces, empty or hidden): give the volume "
                       "(for OpenFOAM, its internalMesh)");
  }
  InputGrid& g = this->Grid;
  g = InputGrid{};
  for (int a = 0; a < 3; ++a) {
    g.lo[a] = INFINITY;
    g.hi[a] = -INFINITY;
  }
  double samples = 0;
  for (const Leaf& leaf : this->Leaves) {
    double b[6];
    leaf.Data->GetBounds(b);
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(b[2 * a]) || !std::isfinite(b[2 * a + 1])) {
        throw InvalidInput((leaf.Name.empty() ? type : leaf.Name) +
                           ": a point has a non-finite coordinate");
      }
      g.lo[a] = std::min(g.lo[a], b[2 * a]);
      g.hi[a] = std::max(g.hi[a], b[2 * a + 1]);
    }
    samples += static_cast<double>(leaf.Samples);
  }
  double volume = 1;
  for (int a = 0; a < 3; ++a) {
    g.centre[a] = 0.5 * (g.lo[a] + g.hi[a]);
    volume *= g.hi[a] - g.lo[a];
  }
  const double layer = std::cbrt(volume / samples);
  for (double& l : g.layer)
    l = layer > 0 ? layer : 1.0;
  g.kind = this->Leaves.size() == 1 && !vtkCompositeDataSet::SafeDownCast(this->Input)
               ? type
               : type + " (" + std::to_string(this->Leaves.size()) + " volumetric leaves)";
  schlieren::SampleGrid s;
  s.scattered = true;
  s.scatteredSamples = samples;
  s.bounds = BoxFromCentre(g.lo, g.hi, g.centre, lengthScale);
  s.centre = {g.centre[0], g.centre[1], g.centre[2]};
  s.kind = g.kind;
  return s;
}

void ScatteredInput::slab(int, double*, bool) {
  throw InvalidInput("scattered input: the core asks for its samples, not slabs");
}

std::vector<double> ScatteredInput::all(std::string&) {
  throw InvalidInput("scattered input: the core asks for its samples, not a grid's");
}

double ScatteredInput::valuesPerSample() const {
  double most = 0;
  for (const Leaf& leaf : this->Leaves) {
    const IndexArrays& a = leaf.Arrays;
    most = std::max(most, double(a.fractions.size()) + (a.density ? 1.0 : 2.0) + 1.0);
  }
  return most;
}

schlieren::ScatteredSamples ScatteredInput::scattered(std::string& warning) {
  schlieren::ScatteredSamples s;
  const double ls = this->LengthScale;
  const double* centre = this->Grid.centre;
  auto cell = vtkSmartPointer<vtkGenericCell>::New();
  auto ids = vtkSmartPointer<vtkIdList>::New();
  auto tets = vtkSmartPointer<vtkPoints>::New();
  auto add = [&](const double p[3], const double sides[3], double volume, double n) {
    for (int a = 0; a < 3; ++a) {
      s.position.push_back((p[a] - centre[a]) * ls);
      s.extent.push_back(sides[a] * ls);
    }
    s.volume.push_back(volume * ls * ls * ls);
    s.value.push_back(n);
  };
  std::map<std::array<long long, 3>, std::size_t> shared; // point samples by position
  const double quantum =
      1e-6 * std::max({this->Grid.hi[0] - this->Grid.lo[0], this->Grid.hi[1] - this->Grid.lo[1],
                       this->Grid.hi[2] - this->Grid.lo[2]});
  for (const Leaf& leaf : this->Leaves) {
    vtkDataSet* ds = leaf.Data;
    const vtkIdType tuples = leaf.Cells ? ds->GetNumberOfCells() : ds->GetNumberOfPoints();
    IndexField field;
    try {
      field = ComputeRefractiveIndex(leaf.Arrays, this->Settings, {static_cast<int>(tuples), 1, 1});
    } catch (const InvalidInput& e) {
      throw InvalidInput(leaf.Name.empty() ? e.what() : leaf.Name + ": " + e.what());
    }
    if (!field.warning.empty()) {
      warning += (warning.empty() ? "" : " ") + field.warning;
    }
    const vtkIdType cells = ds->GetNumberOfCells();
    if (leaf.Cells) {
      for (vtkIdType c = 0; c < cells; ++c) {
        if (!leaf.Use[static_cast<std::size_t>(c)]) continue;
        const CellShape shape = SoundShape(ds, c, leaf.Name, cell, ids, tets);
        add(shape.centroid, shape.sides, shape.volume, field.n[static_cast<std::size_t>(c)]);
      }
      continue;
    }
    // Point data: each used point stands for its share of the cells around it.
    const std::size_t points = static_cast<std::size_t>(ds->GetNumberOfPoints());
    std::vector<double> volume(points, 0.0), sides(3 * points, 0.0);
    std::vector<int> around(points, 0);
    for (vtkIdType c = 0; c < cells; ++c) {
      if (!leaf.Use[static_cast<std::size_t>(c)]) continue;
      const CellShape shape = SoundShape(ds, c, leaf.Name, cell, ids, tets);
      vtkIdList* corners = cell->GetPointIds();
      const vtkIdType k = corners->GetNumberOfIds();
      for (vtkIdType q = 0; q < k; ++q) {
        const std::size_t p = static_cast<std::size_t>(corners->GetId(q));
        volume[p] += shape.volume / static_cast<double>(k);
        for (int a = 0; a < 3; ++a)
          sides[3 * p + static_cast<std::size_t>(a)] += shape.sides[a];
        ++around[p];
      }
    }
    for (std::size_t p = 0; p < points; ++p) {
      if (around[p] == 0) continue;
      double x[3], mean[3];
      ds->GetPoint(static_cast<vtkIdType>(p), x);
      for (int a = 0; a < 3; ++a)
        mean[a] = sides[3 * p + static_cast<std::size_t>(a)] / around[p];
      // A point that leaves share (their common face) is one sample, standing
      // for the cells of both: counted twice it would weigh double there.
      // (Positions to float precision of the data's size: leaves in float
      // and in double points meet at the same face.)
      const std::array<long long, 3> key{std::llround((x[0] - centre[0]) / quantum),
                                         std::llround((x[1] - centre[1]) / quantum),
                                         std::llround((x[2] - centre[2]) / quantum)};
      const auto known = shared.find(key);
      if (known != shared.end()) {
        s.volume[known->second] += volume[p] * ls * ls * ls;
        continue;
      }
      shared.emplace(key, s.size());
      add(x, mean, volume[p], field.n[p]);
    }
  }
  return s;
}

std::vector<std::uint8_t> ScatteredInput::covered(const schlieren::UniformGrid& lattice,
                                                  std::string& warning) {
  const std::size_t nodes = lattice.sampleCount();
  std::vector<std::uint8_t> covered(nodes, 0), twice(nodes, 0);
  const double ls = this->LengthScale;
  const double* centre = this->Grid.centre;
  const double step = std::min({lattice.spacing.x, lattice.spacing.y, lattice.spacing.z}) / ls;
  const double tolerance = 1e-6 * step, slack = 1e-4 * step;
  const schlieren::Lattice index(lattice.dims);
  for (const Leaf& leaf : this->Leaves) {
    auto locator = vtkSmartPointer<vtkStaticCellLocator>::New();
    locator->SetDataSet(leaf.Data);
    locator->BuildLocator();
    const int maxPoints = std::max(8, leaf.Data->GetMaxCellSize());
    double box[6];
    leaf.Data->GetBounds(box);
    vtkSMPThreadLocalObject<vtkGenericCell> cells;
    vtkSMPTools::For(0, static_cast<vtkIdType>(nodes), [&](vtkIdType begin, vtkIdType end) {
      vtkGenericCell* cell = cells.Local();
      std::vector<double> weights(static_cast<std::size_t>(maxPoints));
      for (vtkIdType q = begin; q < end; ++q) {
        const auto ijk = index.ijk(static_cast<std::size_t>(q));
        const schlieren::Vec3 p =
            lattice.worldFromIndex({double(ijk[0]), double(ijk[1]), double(ijk[2])});
        // Nodes on a leaf's faces lie off them by round-off (float points,
        // the lattice's own spacing): moved onto them, or the locator, which
        // looks only inside the leaf's bounds, would miss them.
        double x[3] = {p.x / ls + centre[0], p.y / ls + centre[1], p.z / ls + centre[2]};
        for (int a = 0; a < 3; ++a) {
          if (x[a] < box[2 * a] && x[a] > box[2 * a] - slack) x[a] = box[2 * a];
          if (x[a] > box[2 * a + 1] && x[a] < box[2 * a + 1] + slack) x[a] = box[2 * a + 1];
        }
        int sub;
        double pcoords[3];
        const vtkIdType c =
            locator->FindCell(x, tolerance * tolerance, cell, sub, pcoords, weights.data());
        if (c >= 0 && leaf.Use[static_cast<std::size_t>(c)]) {
          std::uint8_t& seen = covered[static_cast<std::size_t>(q)];
          if (seen) twice[static_cast<std::size_t>(q)] = 1;
          seen = 1;
        }
      }
    });
  }
  warning = OverlapWarning(index, twice);
  return covered;
}

} // namespace schlierenvtk
