#include "SchlierenScatteredInput.h"

#include "SchlierenAMRCheck.h"
#include "SchlierenCellShape.h"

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
#include "vtkUnstructuredGrid.h"

#include "schlieren/support/Error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>
#include <utility>
#include <vector>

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
    if (auto* ds = vtkDataSet::SafeDownCast(input)) f(ds, std::string(), 0u);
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
    f(ds, name, it->GetCurrentFlatIndex());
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

// The shape of the polyhedron whose pieces are `first` and `rest` (cells of
// ds, SplitPolyhedra), each piece checked as a cell of its own.
CellShape JoinedShape(vtkDataSet* ds, vtkIdType first, const std::vector<vtkIdType>& rest,
                      const std::string& leaf, vtkGenericCell* cell, vtkIdList* ids,
                      vtkPoints* tets) {
  std::vector<CellShape> shapes;
  std::vector<std::array<double, 6>> bounds;
  const auto add = [&](vtkIdType c) {
    shapes.push_back(SoundShape(ds, c, leaf, cell, ids, tets));
    bounds.emplace_back();
    ds->GetCellBounds(c, bounds.back().data());
  };
  add(first);
  for (vtkIdType c : rest)
    add(c);
  return JoinShapes(std::move(shapes), bounds);
}

// A node's coverage is read off kProbes points about it, at the corners of a
// box kProbeOffset lattice cells across (its sides in the ratio
// kProbeShape, so that no probe lies on a plane of two axes or on the
// diagonal planes through the node): the share of them in cells is the share
// of the node's neighbourhood that cells fill, exact for walls, edges and
// corners along the axes, and for a wall of any slope through the node.
constexpr int kProbes = 8;
constexpr double kProbeOffset = 0.05;
constexpr double kProbeShape[3] = {1.0, 0.77, 0.59};
double ProbeSign(int k, int a) {
  return (k >> a) & 1 ? 1.0 : -1.0;
}

// Per node, its share of cells (schlieren::kCoverageFull the whole) from
// its probes in cells (`probes`, a bit each), of those within the lattice's
// bounds; at least 1 where any probe is in a cell.
std::vector<std::uint8_t> CoverageShares(const schlieren::Lattice& index,
                                         const std::vector<std::uint8_t>& probes) {
  std::vector<std::uint8_t> shares(probes.size(), 0);
  for (std::size_t q = 0; q < probes.size(); ++q) {
    if (!probes[q]) continue;
    // Probes past the lattice's first or last node lie outside the data.
    const auto ijk = index.ijk(q);
    unsigned within = 0;
    for (int k = 0; k < kProbes; ++k) {
      bool in = true;
      for (int a = 0; a < 3; ++a) {
        const std::size_t i = ijk[static_cast<std::size_t>(a)];
        in = in && !(i == 0 && ProbeSign(k, a) < 0) &&
             !(i + 1 == index.dims[static_cast<std::size_t>(a)] && ProbeSign(k, a) > 0);
      }
      if (in) within |= 1u << k;
    }
    const int held = __builtin_popcount(probes[q] & within), of = __builtin_popcount(within);
    shares[q] = static_cast<std::uint8_t>(
        held == 0 ? 1 : (schlieren::kCoverageFull * held + of / 2) / std::max(1, of));
  }
  return shares;
}

// One leaf's probes in cells (`leaf`, a bit each per node) added to every
// leaf's so far (`covered`); `twice`: nodes with a probe in two leaves.
void AddLeafProbes(const std::vector<std::uint8_t>& leaf, std::vector<std::uint8_t>& covered,
                   std::vector<std::uint8_t>& twice) {
  for (std::size_t q = 0; q < leaf.size(); ++q) {
    if (covered[q] & leaf[q]) twice[q] = 1;
    covered[q] = static_cast<std::uint8_t>(covered[q] | leaf[q]);
  }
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

// Exact, order-free sums of a point's cell shares (its volume and sides):
// each share as an integer count of a unit fixed by the data's largest
// extent, so that the shares of a point whose cells lie on several ranks add
// up to one rank's sum bit for bit. With 2^100 units over the extent (cubed
// for volumes) a share below 2^-48 of the largest loses bits only beyond a
// double's 53.
__extension__ typedef unsigned __int128 Wide;
constexpr int kUnitBits = 100, kChunkBits = 43, kChunks = 3;

int UnitExponent(double extent, int power) {
  return power * (std::ilogb(extent) + 1) - kUnitBits;
}
Wide Quantised(double x, int unit) {
  return Wide(std::nearbyint(std::ldexp(x, -unit)));
}
double Dequantised(Wide q, int unit) {
  return std::ldexp(double(q), unit);
}
// As doubles (each chunk exact), for the exchange.
void PutChunks(Wide q, std::vector<double>& out) {
  const Wide mask = (Wide(1) << kChunkBits) - 1;
  for (int k = 0; k < kChunks; ++k)
    out.push_back(double((q >> (kChunkBits * k)) & mask));
}
Wide Chunks(const double* c) {
  Wide q = 0;
  for (int k = 0; k < kChunks; ++k)
    q += Wide(c[k]) << (kChunkBits * k);
  return q;
}

// A cell sample's record: centroid, sides, volume (dataset units), n.
constexpr std::size_t kCellRecord = 8;
// A point sample's record: position, n (least and most: leaves may differ),
// cells around, the volume and the sides' sum (chunks), the leaf's index.
constexpr std::size_t kPointRecord = 6 + 4 * kChunks + 1;
constexpr std::size_t kVolumeAt = 6, kSidesAt = kVolumeAt + kChunks, kLeafAt = kPointRecord - 1;

double LargestExtent(const InputGrid& g) {
  return std::max({g.hi[0] - g.lo[0], g.hi[1] - g.lo[1], g.hi[2] - g.lo[2]});
}

// The samples in one order whatever their ranks: by position, then value,
// volume and sides (samples equal in all are interchangeable).
void SortSamples(schlieren::ScatteredSamples& s) {
  std::vector<std::size_t> order(s.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  auto key = [&s](std::size_t i) {
    return std::array<double, 8>{s.position[3 * i],   s.position[3 * i + 1], s.position[3 * i + 2],
                                 s.value[i],          s.volume[i],           s.extent[3 * i],
                                 s.extent[3 * i + 1], s.extent[3 * i + 2]};
  };
  std::sort(order.begin(), order.end(),
            [&key](std::size_t a, std::size_t b) { return key(a) < key(b); });
  schlieren::ScatteredSamples sorted = s.sameSettings();
  sorted.position.resize(s.position.size());
  sorted.extent.resize(s.extent.size());
  sorted.volume.resize(s.size());
  sorted.value.resize(s.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    for (std::size_t a = 0; a < 3; ++a) {
      sorted.position[3 * k + a] = s.position[3 * i + a];
      sorted.extent[3 * k + a] = s.extent[3 * i + a];
    }
    sorted.volume[k] = s.volume[i];
    sorted.value[k] = s.value[i];
  }
  s = std::move(sorted);
}

std::string NoVolumeMessage(const std::string& type, int leaves) {
  return "the " + type + " holds no volumetric cells that are not blanked (" +
         std::to_string(leaves) +
         " dataset leaves, all surfaces, empty or hidden): give the volume "
         "(for OpenFOAM, its internalMesh)";
}

} // namespace

vtkDataSet* StructuredGrid(vtkDataObject* input) {
  if (IsStructured(input)) return vtkDataSet::SafeDownCast(input);
  if (!vtkCompositeDataSet::SafeDownCast(input)) return nullptr;
  // A faulty AMR is refused on the scattered route, by name (ScatteredInput::describe).
  if (!AMRProblem(input).empty()) return nullptr;
  vtkDataSet* sole = nullptr;
  int volumetric = 0;
  ForEachLeaf(input, [&](vtkDataSet* ds, const std::string&, unsigned) {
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

int ScatteredInput::FindLeaves() {
  this->Leaves.clear();
  const std::string amr = AMRProblem(this->Input);
  if (!amr.empty()) throw InvalidInput(amr);
  int leaves = 0;
  ForEachLeaf(this->Input, [&](vtkDataSet* ds, const std::string& name, unsigned id) {
    ++leaves;
    if (!HasVolumetricCells(ds)) return; // a surface: bends no light
    Leaf leaf;
    leaf.Data = ds;
    leaf.Name = name;
    leaf.Id = double(id);
    try {
      leaf.Arrays = this->Select(ds, leaf.Cells);
    } catch (const InvalidInput& e) {
      throw InvalidInput(name.empty() ? e.what() : name + ": " + e.what());
    }
    leaf.Arrays.validMask = nullptr; // blanking is by cells here
    leaf.Use = UsableCells(ds);
    if (leaf.Cells) {
      leaf.Whole = SplitPolyhedra(ds, leaf.Use, leaf.Arrays);
      for (vtkIdType c = 0; c < ds->GetNumberOfCells(); ++c) {
        const std::size_t i = static_cast<std::size_t>(c);
        if (leaf.Use[i] && leaf.Whole[i] == c) ++leaf.Samples;
      }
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
  return leaves;
}

namespace {

// The bounds of `leaves` into lo, hi (dataset units).
void LeafBounds(const std::vector<ScatteredInput::Leaf>& leaves, const std::string& type,
                double lo[3], double hi[3]) {
  for (int a = 0; a < 3; ++a) {
    lo[a] = INFINITY;
    hi[a] = -INFINITY;
  }
  for (const ScatteredInput::Leaf& leaf : leaves) {
    double b[6];
    leaf.Data->GetBounds(b);
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(b[2 * a]) || !std::isfinite(b[2 * a + 1])) {
        throw InvalidInput((leaf.Name.empty() ? type : leaf.Name) +
                           ": a point has a non-finite coordinate");
      }
      lo[a] = std::min(lo[a], b[2 * a]);
      hi[a] = std::max(hi[a], b[2 * a + 1]);
    }
  }
}

// The grid of bounds lo, hi holding `samples` samples in `leaves` volumetric leaves.
schlieren::SampleGrid Described(InputGrid& g, const double lo[3], const double hi[3],
                                double samples, std::size_t leaves, bool composite,
                                const std::string& type, double lengthScale) {
  g = InputGrid{};
  double volume = 1;
  for (int a = 0; a < 3; ++a) {
    g.lo[a] = lo[a];
    g.hi[a] = hi[a];
    g.centre[a] = 0.5 * (g.lo[a] + g.hi[a]);
    volume *= g.hi[a] - g.lo[a];
  }
  const double layer = std::cbrt(volume / samples);
  for (double& l : g.layer)
    l = layer > 0 ? layer : 1.0;
  g.kind = leaves == 1 && !composite ? type
                                     : type + " (" + std::to_string(leaves) + " volumetric leaves)";
  schlieren::SampleGrid s;
  s.scattered = true;
  s.scatteredSamples = samples;
  s.bounds = BoxFromCentre(g.lo, g.hi, g.centre, lengthScale);
  s.centre = {g.centre[0], g.centre[1], g.centre[2]};
  s.kind = g.kind;
  return s;
}

} // namespace

schlieren::SampleGrid ScatteredInput::describe(double lengthScale) {
  if (this->Whole.Done) return this->Whole.Description;
  this->LengthScale = lengthScale;
  const int leaves = this->FindLeaves();
  const std::string type = this->Input ? this->Input->GetClassName() : "(none)";
  if (this->Leaves.empty()) throw InvalidInput(NoVolumeMessage(type, leaves));
  double lo[3], hi[3], samples = 0;
  LeafBounds(this->Leaves, type, lo, hi);
  for (const Leaf& leaf : this->Leaves)
    samples += static_cast<double>(leaf.Samples);
  return Described(this->Grid, lo, hi, samples, this->Leaves.size(),
                   vtkCompositeDataSet::SafeDownCast(this->Input) != nullptr, type, lengthScale);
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

void ScatteredInput::Records(std::vector<double>& records, std::vector<double>& points,
                             std::string& warning) {
  auto cell = vtkSmartPointer<vtkGenericCell>::New();
  auto ids = vtkSmartPointer<vtkIdList>::New();
  auto tets = vtkSmartPointer<vtkPoints>::New();
  const double extent = LargestExtent(this->Grid);
  const int volumeUnit = UnitExponent(extent, 3), sideUnit = UnitExponent(extent, 1);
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
      std::map<vtkIdType, std::vector<vtkIdType>> pieces; // a polyhedron's other pieces
      for (vtkIdType c = 0; c < cells; ++c) {
        const vtkIdType w = leaf.Whole[static_cast<std::size_t>(c)];
        if (w != c) pieces[w].push_back(c);
      }
      for (vtkIdType c = 0; c < cells; ++c) {
        if (!leaf.Use[static_cast<std::size_t>(c)] || leaf.Whole[static_cast<std::size_t>(c)] != c)
          continue;
        const auto split = pieces.find(c);
        const CellShape shape = split == pieces.end()
                                    ? SoundShape(ds, c, leaf.Name, cell, ids, tets)
                                    : JoinedShape(ds, c, split->second, leaf.Name, cell, ids, tets);
        records.insert(records.end(), shape.centroid, shape.centroid + 3);
        records.insert(records.end(), shape.sides, shape.sides + 3);
        records.push_back(shape.volume);
        records.push_back(field.n[static_cast<std::size_t>(c)]);
      }
      continue;
    }
    // Point data: each used point stands for its share of the cells around it.
    const std::size_t count = static_cast<std::size_t>(ds->GetNumberOfPoints());
    std::vector<Wide> volume(count, 0), sides(3 * count, 0);
    std::vector<int> around(count, 0);
    std::vector<double> shares;
    for (vtkIdType c = 0; c < cells; ++c) {
      if (!leaf.Use[static_cast<std::size_t>(c)]) continue;
      const CellShape shape = SoundShape(ds, c, leaf.Name, cell, ids, tets);
      vtkIdList* corners = cell->GetPointIds();
      const vtkIdType k = corners->GetNumberOfIds();
      CornerShares(corners, ids, tets, shape.volume, shares);
      Wide side[3];
      for (int a = 0; a < 3; ++a)
        side[a] = Quantised(shape.sides[a], sideUnit);
      for (vtkIdType q = 0; q < k; ++q) {
        const std::size_t p = static_cast<std::size_t>(corners->GetId(q));
        volume[p] += Quantised(shares[static_cast<std::size_t>(q)], volumeUnit);
        for (int a = 0; a < 3; ++a)
          sides[3 * p + static_cast<std::size_t>(a)] += side[a];
        ++around[p];
      }
    }
    for (std::size_t p = 0; p < count; ++p) {
      if (around[p] == 0) continue;
      double x[3];
      ds->GetPoint(static_cast<vtkIdType>(p), x);
      points.insert(points.end(), x, x + 3);
      points.push_back(field.n[p]);
      points.push_back(field.n[p]);
      points.push_back(double(around[p]));
      PutChunks(volume[p], points);
      for (std::size_t a = 0; a < 3; ++a)
        PutChunks(sides[3 * p + a], points);
      points.push_back(leaf.Id);
    }
  }
}

schlieren::ScatteredSamples ScatteredInput::Canonical(const std::vector<double>& records,
                                                      const std::vector<double>& points,
                                                      double* perLeafSamples) const {
  schlieren::ScatteredSamples s;
  const double ls = this->LengthScale;
  const double* centre = this->Grid.centre;
  auto add = [&](const double p[3], const double sides[3], double volume, double n) {
    for (int a = 0; a < 3; ++a) {
      s.position.push_back((p[a] - centre[a]) * ls);
      s.extent.push_back(sides[a] * ls);
    }
    s.volume.push_back(volume * ls * ls * ls);
    s.value.push_back(n);
  };
  for (std::size_t r = 0; r + kCellRecord <= records.size(); r += kCellRecord) {
    const double* c = &records[r];
    add(c, c + 3, c[6], c[7]);
  }
  double samples = double(records.size() / kCellRecord);
  // A point that cells on several ranks or leaves share (their common face)
  // is one sample, standing for all its cells: counted twice it would weigh
  // double there. (Positions to float precision of the data's size: leaves
  // in float and in double points meet at the same face.)
  const double quantum = 1e-6 * LargestExtent(this->Grid);
  const std::size_t n = points.size() / kPointRecord;
  std::vector<std::array<long long, 3>> keys(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t a = 0; a < 3; ++a)
      keys[i][a] = std::llround((points[i * kPointRecord + a] - centre[a]) / quantum);
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i)
    order[i] = i;
  auto rank = [&](std::size_t i) {
    const double* p = &points[i * kPointRecord];
    return std::make_tuple(keys[i], p[kLeafAt], p[0], p[1], p[2]);
  };
  std::sort(order.begin(), order.end(),
            [&rank](std::size_t a, std::size_t b) { return rank(a) < rank(b); });
  const double extent = LargestExtent(this->Grid);
  const int volumeUnit = UnitExponent(extent, 3), sideUnit = UnitExponent(extent, 1);
  for (std::size_t first = 0; first < n;) {
    std::size_t last = first;
    const double* lead = &points[order[first] * kPointRecord];
    double x[3] = {lead[0], lead[1], lead[2]}, least = lead[3], most = lead[4], around = 0;
    Wide volume = 0, sides[3] = {0, 0, 0};
    double leaf = -1;
    for (; last < n && keys[order[last]] == keys[order[first]]; ++last) {
      const double* p = &points[order[last] * kPointRecord];
      if (std::lexicographical_compare(p, p + 3, x, x + 3)) std::copy(p, p + 3, x);
      least = std::min(least, p[3]);
      most = std::max(most, p[4]);
      around += p[5];
      volume += Chunks(p + kVolumeAt);
      for (std::size_t a = 0; a < 3; ++a)
        sides[a] += Chunks(p + kSidesAt + kChunks * a);
      if (p[kLeafAt] != leaf) samples += 1; // one sample per leaf, as describe counts
      leaf = p[kLeafAt];
    }
    // Leaves that disagree at a shared point meet halfway.
    const double value = least == most ? least : 0.5 * (least + most);
    double mean[3];
    for (std::size_t a = 0; a < 3; ++a)
      mean[a] = Dequantised(sides[a], sideUnit) / around;
    add(x, mean, Dequantised(volume, volumeUnit), value);
    first = last;
  }
  if (perLeafSamples) *perLeafSamples = samples;
  // NaN values are named first (validate): they have no place in an order.
  s.validate();
  SortSamples(s);
  return s;
}

schlieren::ScatteredSamples ScatteredInput::scattered(std::string& warning) {
  if (this->Whole.Done) {
    warning = this->Whole.SamplesWarning;
    return std::move(this->Whole.Samples);
  }
  std::vector<double> records, points;
  this->Records(records, points, warning);
  return this->Canonical(records, points, nullptr);
}

std::vector<std::uint8_t> ScatteredInput::Coverage(const Leaf& leaf,
                                                   const schlieren::UniformGrid& lattice) const {
  const std::size_t nodes = lattice.sampleCount();
  std::vector<std::uint8_t> covered(nodes, 0);
  const double ls = this->LengthScale;
  const double* centre = this->Grid.centre;
  const double step = std::min({lattice.spacing.x, lattice.spacing.y, lattice.spacing.z}) / ls;
  const double tolerance = 1e-6 * step;
  const double offset[3] = {kProbeOffset * lattice.spacing.x / ls,
                            kProbeOffset * lattice.spacing.y / ls,
                            kProbeOffset * lattice.spacing.z / ls};
  const schlieren::Lattice index(lattice.dims);
  auto locator = vtkSmartPointer<vtkStaticCellLocator>::New();
  locator->SetDataSet(leaf.Data);
  locator->BuildLocator();
  const int maxPoints = std::max(8, leaf.Data->GetMaxCellSize());
  bool polyhedra = false;
  if (auto* ug = vtkUnstructuredGrid::SafeDownCast(leaf.Data))
    polyhedra = ug->GetFaces() != nullptr;
  vtkSMPThreadLocalObject<vtkGenericCell> cells;
  vtkSMPThreadLocalObject<vtkIdList> candidates;
  vtkSMPTools::For(0, static_cast<vtkIdType>(nodes), [&](vtkIdType begin, vtkIdType end) {
    vtkGenericCell* cell = cells.Local();
    vtkIdList* near = candidates.Local();
    std::vector<double> weights(static_cast<std::size_t>(maxPoints)); // grows, never shrinks
    for (vtkIdType q = begin; q < end; ++q) {
      const auto ijk = index.ijk(static_cast<std::size_t>(q));
      const schlieren::Vec3 p =
          lattice.worldFromIndex({double(ijk[0]), double(ijk[1]), double(ijk[2])});
      double x[3] = {p.x / ls + centre[0], p.y / ls + centre[1], p.z / ls + centre[2]};
      // Each probe lies off every plane of a cell through the node (the
      // cell's faces where a lattice fits the mesh) by far more than VTK's
      // own slack, so that it is inside one cell or none, whichever cells a
      // rank holds.
      double y[kProbes][3];
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < kProbes; ++k)
          y[k][a] = x[a] + ProbeSign(k, a) * kProbeShape[a] * offset[a];
      // Most nodes lie well inside the cell the locator finds them in.
      unsigned mask = 0;
      double pcoords[3];
      int sub = 0;
      const vtkIdType first =
          locator->FindCell(x, tolerance * tolerance, cell, sub, pcoords, weights.data());
      if (first >= 0 && leaf.Use[static_cast<std::size_t>(first)])
        mask = PointsInside(cell, y, kProbes, 0, tolerance, weights);
      // The other probes one by one: the locator's cell, checked, else every
      // cell whose bounds reach the probe. The locator takes the first cell
      // VTK's own test accepts, which may be a neighbour within VTK's slack
      // across a face, a blanked cell, or a concave polyhedron whose convex
      // hull holds the probe; and VTK's test of a polyhedron casts random
      // rays, so a leaf of polyhedra is searched where the locator finds
      // nothing too.
      for (int k = 0; k < kProbes && mask != 0xFFu; ++k) {
        if (mask >> k & 1u) continue;
        const unsigned bit = 1u << k;
        const vtkIdType c =
            locator->FindCell(y[k], tolerance * tolerance, cell, sub, pcoords, weights.data());
        if (c >= 0 && leaf.Use[static_cast<std::size_t>(c)])
          mask |= PointsInside(cell, y, kProbes, mask, tolerance, weights);
        if ((mask & bit) || (c < 0 && !polyhedra)) continue;
        double box[6];
        for (int a = 0; a < 3; ++a) {
          box[2 * a] = y[k][a] - tolerance;
          box[2 * a + 1] = y[k][a] + tolerance;
        }
        locator->FindCellsWithinBounds(box, near);
        for (vtkIdType n = 0; n < near->GetNumberOfIds() && !(mask & bit); ++n) {
          const vtkIdType d = near->GetId(n);
          if (d == c || !leaf.Use[static_cast<std::size_t>(d)]) continue;
          double b[6];
          leaf.Data->GetCellBounds(d, b);
          bool reaches = true;
          for (int a = 0; a < 3 && reaches; ++a)
            reaches = b[2 * a] <= box[2 * a + 1] && b[2 * a + 1] >= box[2 * a];
          if (!reaches) continue;
          leaf.Data->GetCell(d, cell);
          mask |= PointsInside(cell, y, kProbes, mask, tolerance, weights);
        }
      }
      covered[static_cast<std::size_t>(q)] = static_cast<std::uint8_t>(mask);
    }
  });
  return covered;
}

std::vector<std::uint8_t> ScatteredInput::covered(const schlieren::UniformGrid& lattice,
                                                  std::string& warning) {
  if (this->Whole.Done) {
    const schlieren::UniformGrid& g = this->Whole.Lattice;
    bool same = g.dims == lattice.dims;
    for (int a = 0; a < 3; ++a)
      same = same && g.origin[a] == lattice.origin[a] && g.spacing[a] == lattice.spacing[a];
    if (!same) {
      throw InvalidInput("the gathered samples' lattice differs from the render's: render on one "
                         "rank and report the input");
    }
    warning = this->Whole.CoverWarning;
    return std::move(this->Whole.Covered);
  }
  const std::size_t nodes = lattice.sampleCount();
  std::vector<std::uint8_t> covered(nodes, 0), twice(nodes, 0);
  for (const Leaf& leaf : this->Leaves) {
    const std::vector<std::uint8_t> mine = this->Coverage(leaf, lattice);
    AddLeafProbes(mine, covered, twice);
  }
  const schlieren::Lattice index(lattice.dims);
  warning = OverlapWarning(index, twice);
  return CoverageShares(index, covered);
}

void ScatteredInput::AgreeOnBounds(ControllerExchange& exchange, const schlieren::Scene& scene,
                                   double lo[3], double hi[3]) {
  this->LengthScale = scene.lengthScale;
  const std::string type = this->Input ? this->Input->GetClassName() : "(none)";
  // This rank's leaves and bounds.
  std::string problem;
  int leaves = 0;
  for (int a = 0; a < 3; ++a) {
    lo[a] = INFINITY;
    hi[a] = -INFINITY;
  }
  try {
    leaves = this->FindLeaves();
    LeafBounds(this->Leaves, type, lo, hi);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  // The whole input's bounds and leaves, as one rank holding it sees them.
  std::vector<double> mine{-lo[0], -lo[1], -lo[2], hi[0], hi[1], hi[2]};
  const std::vector<double> bounds = exchange.allMax(mine);
  std::vector<double> ids;
  for (const Leaf& leaf : this->Leaves)
    ids.push_back(leaf.Id);
  const std::vector<double> counts = exchange.allGather({double(ids.size()), double(leaves)});
  std::vector<std::size_t> lengths;
  this->DatasetLeaves = 0;
  for (std::size_t r = 0; r + 1 < counts.size(); r += 2) {
    lengths.push_back(std::size_t(counts[r]));
    this->DatasetLeaves = std::max(this->DatasetLeaves, counts[r + 1]);
  }
  this->LeafIds = exchange.allGatherV(ids, lengths);
  std::vector<double>& leafIds = this->LeafIds;
  std::sort(leafIds.begin(), leafIds.end());
  leafIds.erase(std::unique(leafIds.begin(), leafIds.end()), leafIds.end());
  if (leafIds.empty()) throw InvalidInput(NoVolumeMessage(type, int(this->DatasetLeaves)));
  for (int a = 0; a < 3; ++a) {
    lo[a] = -bounds[std::size_t(a)];
    hi[a] = bounds[std::size_t(a) + 3];
  }
  const bool composite = vtkCompositeDataSet::SafeDownCast(this->Input) != nullptr;
  // Bounds first: the samples' positions and units refer to them.
  Described(this->Grid, lo, hi, 1.0, leafIds.size(), composite, type, scene.lengthScale);
}

void ScatteredInput::Gather(ControllerExchange& exchange, const schlieren::Scene& scene) {
  const bool root = exchange.rank() == 0;
  this->SentSamples = this->SentBytes = 0;
  const std::string type = this->Input ? this->Input->GetClassName() : "(none)";
  std::string problem;
  double lo[3], hi[3];
  this->AgreeOnBounds(exchange, scene, lo, hi);
  const std::vector<double>& leafIds = this->LeafIds;
  const bool composite = vtkCompositeDataSet::SafeDownCast(this->Input) != nullptr;
  std::vector<double> records, points;
  std::string warning;
  try {
    this->Records(records, points, warning);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  this->SentSamples = double(records.size() / kCellRecord + points.size() / kPointRecord);
  this->SentBytes = 8.0 * double(records.size() + points.size());
  std::vector<double> allRecords = exchange.gatherV(0, records);
  records = {};
  std::vector<double> allPoints = exchange.gatherV(0, points);
  points = {};
  // Rank 0: the whole input's samples and the lattice's spacing.
  double spacing = 0;
  try {
    if (root) {
      double samples = 0;
      this->Whole.Samples = this->Canonical(allRecords, allPoints, &samples);
      this->Whole.Description = Described(this->Grid, lo, hi, samples, leafIds.size(), composite,
                                          type, scene.lengthScale);
      this->Whole.SamplesWarning = warning;
      spacing = scene.medium.reconstruction.spacing > 0
                    ? scene.medium.reconstruction.spacing * scene.lengthScale
                    : schlieren::typicalSampleSpacing(this->Whole.Samples);
      schlieren::reconstructionLattice(this->Whole.Description.bounds, spacing);
    }
  } catch (const std::exception& e) {
    problem = e.what();
  }
  allRecords = {};
  allPoints = {};
  Agree(exchange, problem);
  spacing = exchange.allMax({spacing})[0];
  const schlieren::UniformGrid lattice = schlieren::reconstructionLattice(
      BoxFromCentre(lo, hi, this->Grid.centre, scene.lengthScale), spacing);
  std::string overlap;
  std::vector<std::uint8_t> covered = this->CoverageOnRoot(exchange, lattice, overlap);
  if (root) {
    this->Whole.Lattice = lattice;
    this->Whole.Covered = std::move(covered);
    this->Whole.CoverWarning = overlap;
    this->Whole.Done = true;
  }
}

std::vector<std::uint8_t> ScatteredInput::CoverageOnRoot(ControllerExchange& exchange,
                                                         const schlieren::UniformGrid& lattice,
                                                         std::string& warning) {
  // Every rank's coverage of the lattice, leaf by leaf (a leaf's cells may
  // lie on several ranks; two leaves holding a node overlap).
  const bool root = exchange.rank() == 0;
  const std::size_t nodes = lattice.sampleCount();
  std::vector<std::uint8_t> covered(root ? nodes : 0, 0), twice(root ? nodes : 0, 0);
  for (const double id : this->LeafIds) {
    std::vector<std::uint8_t> part(nodes, 0);
    for (const Leaf& leaf : this->Leaves)
      if (leaf.Id == id) part = this->Coverage(leaf, lattice);
    this->SentBytes += double(nodes);
    const std::vector<std::uint8_t> whole = exchange.orOnRoot(0, part);
    AddLeafProbes(whole, covered, twice);
  }
  if (!root) return covered;
  const schlieren::Lattice index(lattice.dims);
  warning = OverlapWarning(index, twice);
  return CoverageShares(index, covered);
}

schlieren::ScatteredSamples ScatteredInput::Spread(ControllerExchange& exchange,
                                                   const schlieren::Scene& scene,
                                                   std::string& warning) {
  this->SentSamples = this->SentBytes = 0;
  double lo[3], hi[3];
  this->AgreeOnBounds(exchange, scene, lo, hi);
  std::vector<double> records, points;
  std::string problem;
  try {
    this->Records(records, points, warning);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  if (exchange.rank() != 0) warning.clear();
  // A point's shares go to one rank, by its key (as Canonical merges them).
  const int ranks = exchange.size();
  const double quantum = 1e-6 * LargestExtent(this->Grid);
  std::vector<std::vector<double>> parts(static_cast<std::size_t>(ranks));
  for (std::size_t r = 0; r + kPointRecord <= points.size(); r += kPointRecord) {
    std::uint64_t h = 1469598103934665603ull;
    for (std::size_t a = 0; a < 3; ++a) {
      const long long key = std::llround((points[r + a] - this->Grid.centre[a]) / quantum);
      h = (h ^ std::uint64_t(key)) * 1099511628211ull;
    }
    // Mixed (splitmix64's finaliser): the low bits alone would send a
    // rank's shares to few ranks.
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
    h ^= h >> 31;
    std::vector<double>& to = parts[std::size_t(h % std::uint64_t(ranks))];
    to.insert(to.end(), points.begin() + std::ptrdiff_t(r),
              points.begin() + std::ptrdiff_t(r + kPointRecord));
  }
  points = {};
  std::vector<double> mine;
  for (int r = 0; r < ranks; ++r) {
    if (r != exchange.rank()) {
      this->SentSamples += double(parts[std::size_t(r)].size() / kPointRecord);
      this->SentBytes += 8.0 * double(parts[std::size_t(r)].size());
    }
    std::vector<double> got = exchange.gatherV(r, parts[std::size_t(r)]);
    parts[std::size_t(r)] = {};
    if (r == exchange.rank()) mine = std::move(got);
  }
  schlieren::ScatteredSamples samples;
  double counted = 0;
  try {
    // A rank may hold none (its cells elsewhere).
    if (!records.empty() || !mine.empty()) samples = this->Canonical(records, mine, &counted);
  } catch (const std::exception& e) {
    problem = e.what();
  }
  Agree(exchange, problem);
  // The whole input's sample count, as one rank's describe() gives it.
  double total = 0;
  for (double c : exchange.allGather({counted}))
    total += c;
  const std::string type = this->Input ? this->Input->GetClassName() : "(none)";
  this->Whole.Description =
      Described(this->Grid, lo, hi, total, this->LeafIds.size(),
                vtkCompositeDataSet::SafeDownCast(this->Input) != nullptr, type, scene.lengthScale);
  return samples;
}

void SortCanonically(schlieren::ScatteredSamples& samples) {
  SortSamples(samples);
}

} // namespace schlierenvtk
