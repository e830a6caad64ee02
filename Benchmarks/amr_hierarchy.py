"""AMR hierarchies for the pvpython benchmarks (amr.py, unstructured.py): a
field sampled at cell centres on every level's grids, blanked as VTK blanks
AMR, and the same field on a uniform image."""

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import (vtkAMRBox, vtkAMRUtilities, vtkImageData,
                                           vtkOverlappingAMR, vtkUniformGrid)


def cell_centres(lo, cells, h):
    """x, y, z of the cell centres of cells lo .. lo + cells - 1 at spacing h (x fastest)."""
    c = [(lo[a] + np.arange(cells[a]) + 0.5) * h for a in range(3)]
    z, y, x = np.meshgrid(c[2], c[1], c[0], indexing="ij")
    return x, y, z


def _with_cells(grid, lo, cells, h, field, name):
    grid.SetDimensions(*[c + 1 for c in cells])
    grid.SetOrigin(*[i * h for i in lo])
    grid.SetSpacing(h, h, h)
    values = numpy_support.numpy_to_vtk(np.ravel(field(*cell_centres(lo, cells, h))), deep=True)
    values.SetName(name)
    grid.GetCellData().AddArray(values)
    return grid


def overlapping(levels, h0, field, name="rho", ratio=2):
    """levels: per level (coarse first), its blocks as (lo, cells) in that
    level's cells; level l at spacing h0 / ratio^l; origin 0."""
    amr = vtkOverlappingAMR()
    amr.Initialize(len(levels), [len(blocks) for blocks in levels])
    amr.SetOrigin([0, 0, 0])
    for level, blocks in enumerate(levels):
        h = h0 / ratio ** level
        amr.SetSpacing(level, [h] * 3)
        amr.SetRefinementRatio(level, ratio)
        for k, (lo, cells) in enumerate(blocks):
            amr.SetAMRBox(level, k, vtkAMRBox(lo, [lo[a] + cells[a] - 1 for a in range(3)]))
            amr.SetDataSet(level, k, _with_cells(vtkUniformGrid(), lo, cells, h, field, name))
    vtkAMRUtilities.BlankCells(amr)
    return amr


def cell_image(cells, h, field, name="rho"):
    """The field at the cell centres of a uniform image of cells^3 at spacing h, origin 0."""
    return _with_cells(vtkImageData(), [0, 0, 0], [cells] * 3, h, field, name)
