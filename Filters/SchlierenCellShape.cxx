#include "SchlierenCellShape.h"

#include "vtkCell.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkTetra.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace schlierenvtk {

namespace {

// A cell's volume and centroid from its tetrahedra (VTK's own
// decomposition). For the linear types with a fixed node order, VTK's
// tetrahedra of a sound cell all have one orientation (all negative for a
// cell whose nodes run the other way, which is harmless); both orientations
// mean the cell folds through itself, and its volume and centroid mean
// nothing. The centroid is the volume's, not the corners' mean: a pyramid's
// mean sits at a fifth of its height, its centroid at a quarter.
void CellVolume(vtkGenericCell* cell, vtkIdList* ids, vtkPoints* tets, CellShape& s) {
  // Triangulate keeps the points' type: float would round a mesh far from
  // the origin to its cells' size.
  if (tets->GetDataType() != VTK_DOUBLE) tets->SetDataTypeToDouble();
  cell->Triangulate(0, ids, tets);
  double positive = 0, negative = 0, moment[3] = {0, 0, 0};
  for (vtkIdType t = 0; t + 3 < tets->GetNumberOfPoints(); t += 4) {
    double p[4][3];
    for (int k = 0; k < 4; ++k)
      tets->GetPoint(t + k, p[k]);
    const double v = vtkTetra::ComputeVolume(p[0], p[1], p[2], p[3]);
    (v > 0 ? positive : negative) += std::fabs(v);
    s.signedVolume += v;
    for (int a = 0; a < 3; ++a) {
      const double c = 0.25 * (p[0][a] + p[1][a] + p[2][a] + p[3][a]);
      moment[a] += std::fabs(v) * c;
      s.signedMoment[a] += v * c;
    }
  }
  s.volume = positive + negative;
  if (s.volume > 0) {
    for (int a = 0; a < 3; ++a)
      s.centroid[a] = moment[a] / s.volume;
  }
  const int type = cell->GetCellType();
  const bool fixedOrder =
      type == VTK_TETRA || type == VTK_HEXAHEDRON || type == VTK_WEDGE || type == VTK_PYRAMID;
  // Round-off on a collapsed edge stays far below a millionth of the volume.
  s.tangled = fixedOrder && std::min(positive, negative) > 1e-6 * s.volume;
}

// Whether a polyhedron's faces close one surface, oriented alike: each edge
// in two faces, once each way.
bool ClosedAndOriented(vtkCell* cell) {
  std::vector<std::pair<vtkIdType, vtkIdType>> edges;
  for (int f = 0; f < cell->GetNumberOfFaces(); ++f) {
    vtkIdList* ids = cell->GetFace(f)->GetPointIds();
    const vtkIdType k = ids->GetNumberOfIds();
    for (vtkIdType i = 0; i < k; ++i)
      edges.emplace_back(ids->GetId(i), ids->GetId((i + 1) % k));
  }
  std::vector<std::pair<vtkIdType, vtkIdType>> reversed(edges.size());
  std::transform(edges.begin(), edges.end(), reversed.begin(),
                 [](const auto& e) { return std::make_pair(e.second, e.first); });
  std::sort(edges.begin(), edges.end());
  std::sort(reversed.begin(), reversed.end());
  return !edges.empty() && std::adjacent_find(edges.begin(), edges.end()) == edges.end() &&
         edges == reversed;
}

// Every triangle of a polyhedron's faces, each face a fan about its
// corners' mean: visit(mid, p, q) in the faces' own orientation.
template <class Visit> void ForFaceFans(vtkCell* cell, const Visit& visit) {
  for (int f = 0; f < cell->GetNumberOfFaces(); ++f) {
    vtkPoints* pts = cell->GetFace(f)->GetPoints();
    const vtkIdType k = pts->GetNumberOfPoints();
    double mid[3] = {0, 0, 0};
    for (vtkIdType i = 0; i < k; ++i) {
      double p[3];
      pts->GetPoint(i, p);
      for (int a = 0; a < 3; ++a)
        mid[a] += p[a] / static_cast<double>(k);
    }
    for (vtkIdType i = 0; i < k; ++i) {
      double p[3], q[3];
      pts->GetPoint(i, p);
      pts->GetPoint((i + 1) % k, q);
      visit(mid, p, q);
    }
  }
}

// A polyhedron's volume and centroid from its faces (the divergence theorem:
// signed tetrahedra from a point to each face's fan about its corners'
// mean), exact for concave cells too, where VTK's tetrahedra fill the convex
// hull. The faces must close one oriented surface; otherwise the tetrahedra's
// figures stand. `origin`: any point serves; the corners' mean keeps
// round-off small.
void PolyhedronVolume(vtkCell* cell, const double origin[3], CellShape& s) {
  if (!ClosedAndOriented(cell)) return;
  double o[3] = {origin[0], origin[1], origin[2]}; // ComputeVolume takes no const
  double volume = 0, moment[3] = {0, 0, 0};
  ForFaceFans(cell, [&](double* mid, double* p, double* q) {
    const double v = vtkTetra::ComputeVolume(o, mid, p, q);
    volume += v;
    for (int a = 0; a < 3; ++a)
      moment[a] += v * 0.25 * (o[a] + mid[a] + p[a] + q[a]);
  });
  if (!(std::fabs(volume) > 0)) return;
  for (int a = 0; a < 3; ++a)
    s.centroid[a] = moment[a] / volume;
  s.volume = std::fabs(volume);
  s.signedVolume = volume;
  std::copy(moment, moment + 3, s.signedMoment);
}

// The solid angle that the triangle p q r subtends at o, signed by the
// triangle's orientation seen from o (Van Oosterom and Strackee's formula).
double SignedSolidAngle(const double o[3], const double p[3], const double q[3],
                        const double r[3]) {
  double a[3], b[3], c[3];
  for (int i = 0; i < 3; ++i) {
    a[i] = p[i] - o[i];
    b[i] = q[i] - o[i];
    c[i] = r[i] - o[i];
  }
  const auto dot = [](const double* u, const double* v) {
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  };
  const double triple = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                        a[2] * (b[0] * c[1] - b[1] * c[0]);
  const double la = std::sqrt(dot(a, a)), lb = std::sqrt(dot(b, b)), lc = std::sqrt(dot(c, c));
  const double below = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
  return 2.0 * std::atan2(triple, below);
}

// The solid angle that the tetrahedron's faces opposite its vertex o subtend
// there.
double SolidAngle(const double o[3], const double p[3], const double q[3], const double r[3]) {
  return std::fabs(SignedSolidAngle(o, p, q, r));
}

// How many times a polyhedron's faces wind around x (the solid angle they
// subtend, over 4 pi; each face a fan about its corners' mean, as
// PolyhedronVolume takes it): 1 or -1 inside, 0 outside, concave or not.
double Winding(vtkCell* cell, const double x[3]) {
  double omega = 0;
  ForFaceFans(cell,
              [&](double* mid, double* p, double* q) { omega += SignedSolidAngle(x, mid, p, q); });
  return omega / (4.0 * std::acos(-1.0));
}

// Whether cells a and b carry the same tuples in every array the index reads.
// The arrays the index reads.
std::vector<vtkDataArray*> ReadArrays(const IndexArrays& arrays) {
  std::vector<vtkDataArray*> read = arrays.fractions;
  for (vtkDataArray* x : {arrays.density, arrays.pressure, arrays.temperature})
    if (x) read.push_back(x);
  return read;
}

bool SameValues(const std::vector<vtkDataArray*>& read, vtkIdType a, vtkIdType b) {
  for (vtkDataArray* x : read)
    if (x->GetTuple1(a) != x->GetTuple1(b)) return false;
  return true;
}

// Whether pieces (tetrahedra and pyramids of ds, their apex last) close
// around their apex: each edge of their bases in exactly two of them.
bool ClosedAroundApex(vtkDataSet* ds, const std::vector<vtkIdType>& pieces, vtkIdList* ids) {
  std::vector<std::pair<vtkIdType, vtkIdType>> edges;
  for (vtkIdType c : pieces) {
    ds->GetCellPoints(c, ids);
    const vtkIdType base = ids->GetNumberOfIds() - 1;
    for (vtkIdType i = 0; i < base; ++i) {
      const vtkIdType a = ids->GetId(i), b = ids->GetId((i + 1) % base);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size(); i += 2)
    if (i + 1 >= edges.size() || edges[i] != edges[i + 1] ||
        (i + 2 < edges.size() && edges[i + 2] == edges[i]))
      return false;
  return true;
}

} // namespace

unsigned PointsInside(vtkGenericCell* cell, const double (*x)[3], int count, unsigned skip,
                      double tolerance, std::vector<double>& weights) {
  double b[6];
  cell->GetBounds(b);
  const int type = cell->GetCellType();
  int winding = -1; // whether the faces' winding decides: found out once, if asked
  const std::size_t points =
      static_cast<std::size_t>(std::max<vtkIdType>(8, cell->GetNumberOfPoints()));
  if (weights.size() < points) weights.resize(points);
  unsigned inside = 0;
  for (int k = 0; k < count; ++k) {
    if (skip >> k & 1u) continue;
    bool in = true;
    for (int a = 0; a < 3 && in; ++a)
      in = x[k][a] >= b[2 * a] - tolerance && x[k][a] <= b[2 * a + 1] + tolerance;
    // A voxel is its bounds.
    if (in && type != VTK_VOXEL) {
      if (winding < 0) winding = type == VTK_POLYHEDRON && ClosedAndOriented(cell) ? 1 : 0;
      if (winding) {
        in = std::fabs(Winding(cell, x[k])) > 0.5;
      } else {
        double closest[3], pcoords[3], dist2 = 0;
        int sub = 0;
        double y[3] = {x[k][0], x[k][1], x[k][2]}; // EvaluatePosition takes no const
        in = cell->EvaluatePosition(y, closest, sub, pcoords, dist2, weights.data()) == 1 &&
             dist2 <= tolerance * tolerance;
      }
    }
    if (in) inside |= 1u << k;
  }
  return inside;
}

CellShape ShapeOf(vtkGenericCell* cell, vtkIdList* ids, vtkPoints* tets) {
  CellShape s{};
  vtkPoints* pts = cell->GetPoints();
  const vtkIdType n = pts->GetNumberOfPoints();
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  double mean[3] = {0, 0, 0};
  for (vtkIdType k = 0; k < n; ++k) {
    double p[3];
    pts->GetPoint(k, p);
    for (int a = 0; a < 3; ++a) {
      mean[a] += p[a] / static_cast<double>(n);
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  for (int a = 0; a < 3; ++a)
    s.sides[a] = hi[a] - lo[a];
  CellVolume(cell, ids, tets, s);
  if (!(s.volume > 0)) std::copy(mean, mean + 3, s.centroid);
  if (cell->GetCellType() == VTK_POLYHEDRON) PolyhedronVolume(cell, mean, s);
  return s;
}

void CornerShares(vtkIdList* corners, vtkIdList* ids, vtkPoints* tets, double volume,
                  std::vector<double>& shares) {
  const vtkIdType k = corners->GetNumberOfIds();
  shares.assign(static_cast<std::size_t>(k), 0.0);
  double total = 0;
  for (vtkIdType t = 0; t + 3 < ids->GetNumberOfIds(); t += 4) {
    double p[4][3];
    for (int v = 0; v < 4; ++v)
      tets->GetPoint(t + v, p[v]);
    for (int v = 0; v < 4; ++v) {
      const vtkIdType id = ids->GetId(t + v);
      vtkIdType q = 0;
      while (q < k && corners->GetId(q) != id)
        ++q;
      if (q == k) continue; // a point the decomposition added
      const double omega = SolidAngle(p[v], p[(v + 1) % 4], p[(v + 2) % 4], p[(v + 3) % 4]);
      shares[static_cast<std::size_t>(q)] += omega;
      total += omega;
    }
  }
  for (double& s : shares)
    s = total > 0 ? volume * s / total : volume / static_cast<double>(k);
}

CellShape JoinShapes(std::vector<CellShape> pieces,
                     const std::vector<std::array<double, 6>>& bounds) {
  std::sort(pieces.begin(), pieces.end(), [](const CellShape& a, const CellShape& b) {
    return std::lexicographical_compare(a.centroid, a.centroid + 3, b.centroid, b.centroid + 3);
  });
  CellShape joined{};
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const CellShape& s : pieces) {
    joined.signedVolume += s.signedVolume;
    for (int a = 0; a < 3; ++a)
      joined.signedMoment[a] += s.signedMoment[a];
  }
  for (const auto& b : bounds)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], b[std::size_t(2 * a)]);
      hi[a] = std::max(hi[a], b[std::size_t(2 * a + 1)]);
    }
  joined.volume = std::fabs(joined.signedVolume);
  for (int a = 0; a < 3; ++a) {
    joined.centroid[a] = joined.signedMoment[a] / joined.signedVolume;
    joined.sides[a] = hi[a] - lo[a];
  }
  return joined;
}

std::vector<vtkIdType> SplitPolyhedra(vtkDataSet* ds, const std::vector<char>& use,
                                      const IndexArrays& arrays) {
  const vtkIdType cells = ds->GetNumberOfCells();
  std::vector<vtkIdType> whole(static_cast<std::size_t>(cells));
  for (vtkIdType c = 0; c < cells; ++c)
    whole[static_cast<std::size_t>(c)] = c;
  if (!ds->IsA("vtkUnstructuredGrid")) return whole;
  // Arrays the index check will refuse (read later, with a message) join nothing.
  const std::vector<vtkDataArray*> read = ReadArrays(arrays);
  for (vtkDataArray* x : read)
    if (x->GetNumberOfComponents() != 1 || x->GetNumberOfTuples() < cells) return whole;
  // Per point: how many cells use it; per apex: the pieces around it.
  std::vector<int> users(static_cast<std::size_t>(ds->GetNumberOfPoints()), 0);
  std::map<std::size_t, std::vector<vtkIdType>> around;
  auto ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < cells; ++c) {
    ds->GetCellPoints(c, ids);
    const vtkIdType k = ids->GetNumberOfIds();
    for (vtkIdType i = 0; i < k; ++i)
      ++users[static_cast<std::size_t>(ids->GetId(i))];
    const int type = ds->GetCellType(c);
    if ((type == VTK_TETRA || type == VTK_PYRAMID) && use[static_cast<std::size_t>(c)])
      around[static_cast<std::size_t>(ids->GetId(k - 1))].push_back(c);
  }
  for (const auto& [apex, pieces] : around) {
    // Only these pieces use the apex.
    if (pieces.size() < 2 || std::size_t(users[apex]) != pieces.size()) continue;
    bool one = ClosedAroundApex(ds, pieces, ids);
    for (std::size_t k = 1; one && k < pieces.size(); ++k)
      one = SameValues(read, pieces[k], pieces[0]);
    if (!one) continue;
    for (vtkIdType c : pieces)
      whole[static_cast<std::size_t>(c)] = pieces[0];
  }
  return whole;
}

} // namespace schlierenvtk
