#ifndef SchlierenCellShape_h
#define SchlierenCellShape_h
// The geometry a cell's samples stand for: its centroid, box and volume (cell
// data), its corners' shares of its volume (point data), and the polyhedra a
// reader cut into pieces.
#include "SchlierenRefractiveIndex.h"

#include "vtkType.h"

#include <array>
#include <vector>

class vtkDataSet;
class vtkGenericCell;
class vtkIdList;
class vtkPoints;

namespace schlierenvtk {

// What one cell contributes: its centroid, bounding-box sides and volume,
// in dataset units; tangled: it folds through itself in part (VTK's
// tetrahedra of it take both orientations).
struct CellShape {
  double centroid[3], sides[3], volume;
  bool tangled;
  // The volume and its first moment with VTK's orientation kept (negative
  // where the cell's nodes run the other way): a piece of a polyhedron that
  // is not star-shaped about its pieces' apex turns over, and subtracts.
  double signedVolume, signedMoment[3];
};

// The shape of `cell` (as vtkDataSet::GetCell gives it). `ids` and `tets`
// receive VTK's tetrahedra of it, which CornerShares reads.
CellShape ShapeOf(vtkGenericCell* cell, vtkIdList* ids, vtkPoints* tets);

// Which of the `count` points x (dataset units) lie inside `cell`, within
// `tolerance` of it, a bit each (points whose bit `skip` sets are not
// tested): VTK's own test, past a test of the cell's bounds (a voxel's
// whole test), except for a polyhedron whose faces close one oriented
// surface, which holds a point where its faces wind around it (VTK's own
// test takes in the convex hull of a concave one). `weights`: scratch.
unsigned PointsInside(vtkGenericCell* cell, const double (*x)[3], int count, unsigned skip,
                      double tolerance, std::vector<double>& weights);

// The volume each corner of a cell stands for: the cell's volume shared in
// proportion to the solid angle the cell fills at the corner (from its
// tetrahedra, `ids` and `tets` as ShapeOf leaves them). A point's samples
// then count the space around it, not how many cells meet there: equal
// shares give the even and odd points of a grid cut into 5 tetrahedra a
// cube 5 to 1 apart in volume, and so reaches that hold too few samples.
void CornerShares(vtkIdList* corners, vtkIdList* ids, vtkPoints* tets, double volume,
                  std::vector<double>& shares);

// The shape of a polyhedron from its pieces' shapes and bounds (xmin, xmax,
// ymin, ...): their signed volumes and moments summed in an order of their
// own (by centroid), so that the same pieces in any order give the same bits.
CellShape JoinShapes(std::vector<CellShape> pieces,
                     const std::vector<std::array<double, 6>>& bounds);

// Polyhedra cut into pieces (as ParaView's OpenFOAM reader does by default,
// Decompose polyhedra): tetrahedra and pyramids around a point that only
// they use, as their last (apex), whose faces through the apex close around
// it (each edge of their bases in two of them), all carrying one value in
// `arrays` (arrays of one component and a value per cell). Each
// piece as a sample of its own would hold the polyhedron's value away from
// where it stands, and the fit would draw the pieces (lines along the walls
// where a dual or snapped mesh has its polyhedra). Per cell: the first cell
// of its polyhedron, or itself. Cells not in `use` are never joined.
std::vector<vtkIdType> SplitPolyhedra(vtkDataSet* ds, const std::vector<char>& use,
                                      const IndexArrays& arrays);

} // namespace schlierenvtk

#endif
