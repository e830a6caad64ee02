#pragma once
// The whole volume's grid without samples, on every rank of a distributed
// render (SchlierenDistributed.h): an image's from the pipeline's
// information, a rectilinear grid's from the coordinates of the ranks'
// pieces (each rank reads only its own extent). Internal to the filter.
#include "SchlierenDistributed.h"

#include "vtkSmartPointer.h"

#include <array>

class vtkAlgorithm;
class vtkDataSet;
class vtkInformation;

namespace schlierenvtk {

// Collective: the whole grid, no arrays. For a rectilinear grid the ranks'
// coordinates are gathered (a few values per axis from each rank).
vtkSmartPointer<vtkDataSet> WholeGrid(schlieren::PieceExchange& exchange, vtkInformation* inInfo,
                                      vtkDataSet* piece, const Pieces& pieces);

// The point extent of a structured piece (image, rectilinear or structured grid).
void ExtentOf(vtkDataSet* piece, int extent[6]);

// The axes of a whole rectilinear grid whose coordinates decrease (none for
// an image).
std::array<bool, 3> DecreasingAxes(vtkDataSet* whole);

// Along the axes marked reversed (decreasing rectilinear coordinates, which
// are traced increasing, or the i of a grid whose middle cell is
// left-handed): each rank's cells, and a point extent, in the traced order.
Pieces Mirrored(const Pieces& pieces, const std::array<bool, 3>& reversed);
void MirrorExtent(const int whole[6], const std::array<bool, 3>& reversed, int extent[6]);

// Collective: the input read again as one piece of its whole extent, on
// every rank (an upstream filter may need all of them), for a render on
// rank 0 alone.
vtkDataSet* ReadWhole(vtkAlgorithm* self, const int whole[6]);

} // namespace schlierenvtk
