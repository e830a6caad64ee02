"""pvbatch test of curvilinear grids (.pvts) of cell data over MPI ranks:
one rank samples them at the cells' centres (a lattice a point shorter per
axis); each rank reads only its logical piece and ghost layers (one more
than for point data), takes its cells' centres and traces them; the films
equal the 1-rank films to the bit.

    pvbatch TestCurvilinearOnRanks.py <Schlieren.so> <work-dir> write
    mpiexec -n N pvbatch TestCurvilinearOnRanks.py <Schlieren.so> <work-dir> compare

The grid is long along k (cut along k), with light across and along the
cuts. Every case must go through the pieces (PieceTrace rows for every
rank, no "Rendering on rank 0 alone" warning), hand rays over where light
crosses the cuts, and have no rank read the whole grid. A grid long along
i whose i runs down x (its middle cell left-handed, so one rank traces it
with i reversed) is cut along i: each rank's piece is mirrored, and its
films, of point and of cell data, are the 1-rank films too.
Fails by raising: under pvbatch a sys.exit() on rank 0 would leave the other
ranks waiting and get them killed.
"""

import os
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkStructuredGrid
from vtkmodules.vtkIOParallelXML import vtkXMLPStructuredGridWriter

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rank_checks import against_one_rank, piece_render, write_pieces  # noqa: E402

plugin, work, mode = sys.argv[1], sys.argv[2], sys.argv[3]
ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
print("ranks: %d, mode: %s" % (ranks, mode))
LoadPlugin(plugin, remote=True, ns=globals())

H = 1e-3  # 1 mm cells
# name: (points per axis, the lens's centre, i down x); each has more points
# along its long axis than a piece of 60 cells and its 49 ghost layers.
GRIDS = {
    "long_k": ((25, 21, 121), (12 * H, 10 * H, 60 * H), False),
    "left": ((121, 21, 25), (60 * H, 10 * H, 12 * H), True),
}


def path_of(grid):
    return os.path.join(work, grid + ".pvts")


def write_grid(grid):
    """A warped structured grid as 4 pieces: its k layers bent along x and
    y, its points moved along x inside; point data rho and cell data rho_c
    (the mean of each cell's corners' rho)."""
    dims, lens, left = GRIDS[grid]
    x, y, z = (H * np.arange(d) for d in dims)
    zz, yy, xx = np.meshgrid(z, y, x, indexing="ij")
    lx, ly, lz = x[-1], y[-1], z[-1]
    wz = zz + 1.5 * H * np.sin(2 * np.pi * xx / lx) * np.cos(np.pi * yy / ly)
    wx = xx + 1.0 * H * np.sin(np.pi * xx / lx) * np.sin(np.pi * zz / lz)
    r2 = (wx - lens[0])**2 + (yy - lens[1])**2 + (wz - lens[2])**2
    g = 12.0 * np.exp(-r2 / (2 * 2.5e-3**2))
    rho = 1.2 + np.where(g > 1e-14 * 12.0, g, 0.0)  # quiet far out: bricks to skip
    if left:
        wx, yy, wz, rho = (np.ascontiguousarray(v[:, :, ::-1]) for v in (wx, yy, wz, rho))
    points = vtkPoints()
    points.SetData(numpy_support.numpy_to_vtk(
        np.stack([wx.ravel(), yy.ravel(), wz.ravel()], axis=1).copy(), deep=True))
    sg = vtkStructuredGrid()
    sg.SetDimensions(*dims)
    sg.SetPoints(points)
    array = numpy_support.numpy_to_vtk(rho.ravel(), deep=True)
    array.SetName("rho")
    sg.GetPointData().AddArray(array)
    c = 0.5 * (rho[1:] + rho[:-1])
    c = 0.5 * (c[:, 1:] + c[:, :-1])
    c = 0.5 * (c[:, :, 1:] + c[:, :, :-1])
    carray = numpy_support.numpy_to_vtk(c.ravel(), deep=True)
    carray.SetName("rho_c")
    sg.GetCellData().AddArray(carray)
    write_pieces(vtkXMLPStructuredGridWriter(), sg, path_of(grid))


CELLS = dict(Density=["CELLS", "rho_c"])
CASES = {
    # name: (grid, settings, whether the light crosses the cuts)
    "cells_z": ("long_k", dict(ViewAxis="+Z", ScreenDistance=0.3, **CELLS), True),
    "cells_x_custom": ("long_k", dict(ViewAxis="+X", ScreenDistance=0.3, Accuracy="Custom",
                                      StepSize=0.5, LongestStep=8.0, **CELLS), False),
    # Along i both ways: rays outside the curved k faces run along them past
    # their holder's piece and meet the grid again.
    "left_cells": ("left", dict(ViewAxis="-X", ScreenDistance=0.3, Accuracy="Draft", **CELLS),
                   True),
    "left_cells_back": ("left", dict(ViewAxis="+X", ScreenDistance=0.3, Accuracy="Draft",
                                     **CELLS), True),
    "left_points": ("left", dict(ViewAxis="+Z", ScreenDistance=0.3, Density=["POINTS", "rho"]),
                    False),
}


def render(grid, settings):
    reader = XMLPartitionedStructuredGridReader(FileName=[path_of(grid)])
    img = SchlierenImage(Input=reader)
    film, rows, held, warnings, _ = piece_render(img, settings)
    Delete(img)
    Delete(reader)
    return film, rows, held, warnings


if mode == "write":
    os.makedirs(work, exist_ok=True)
    for grid in GRIDS:
        write_grid(grid)

problems = []
films = {}
for name, (grid, settings, crossing) in CASES.items():
    film, rows, held, warnings = render(grid, settings)
    films[name] = film
    line = "%-14s mean %.6f min %.4f max %.4f" % (name, film.mean(), film.min(), film.max())
    if mode != "write":
        ref = np.load(os.path.join(work, "curvilinear_reference.npz"))[name]
        line += against_one_rank(film, ref, ranks, problems, name)
        said = " ".join(warnings)
        if "rank 0 alone" in said:
            problems.append("%s: rendered on rank 0 alone (%r)" % (name, said[:300]))
        if rows.shape[0] != ranks or held.shape[0] != ranks:
            problems.append("%s: PieceTrace and PieceMemory have %d and %d rows for %d ranks"
                            % (name, rows.shape[0], held.shape[0], ranks))
        else:
            line += "; rounds %d, handed over %d, cells per rank %s, samples per rank %s" % (
                rows[:, 0].max(), rows[:, 1].sum(), "/".join(str(int(c)) for c in rows[:, 4]),
                "/".join(str(int(v)) for v in held[:, 0]))
            if crossing and rows[:, 1].sum() == 0:
                problems.append("%s: no ray was handed over" % name)
            # The samples: the points, or the cells' centres (one fewer per
            # axis). Rank 0's piece, at a face, holds at most 60 cells and 49
            # layers of its 120 (a middle piece on 3 ranks may hold all).
            dims = np.array(GRIDS[grid][0]) - (1 if settings["Density"][0] == "CELLS" else 0)
            if (held[:, 0] <= 0).any() or held[0, 0] >= float(np.prod(dims)):
                problems.append("%s: rank 0 read the whole grid or a rank none of it (samples "
                                "per rank %s)" % (name, "/".join(str(int(v)) for v in held[:, 0])))
            # Each rank owns its share of the whole lattice's cells.
            if rows[:, 4].sum() != float(np.prod(dims - 1)):
                problems.append("%s: the ranks own %d cells of the lattice's %d" % (
                    name, rows[:, 4].sum(), np.prod(dims - 1)))
    print(line)

if mode == "write":
    np.savez(os.path.join(work, "curvilinear_reference.npz"), **films)
    print("wrote the references")
elif ranks < 2:
    problems.append("expected at least 2 ranks, got %d" % ranks)
if problems:
    raise RuntimeError("; ".join(problems))
if mode != "write":
    print("the %d-rank films equal the 1-rank films" % ranks)
