"""Distributed tracing, measured: a partitioned .pvti volume rendered on N ranks.

    pvbatch Benchmarks/distributed.py <Schlieren.so> <dir> write <n>
        [rectilinear | curvilinear | stretched | masked]  # n^3 samples, 8 pieces
    mpiexec -n N /usr/bin/time -f "maxrss %M KB" \\
        pvbatch Benchmarks/distributed.py <Schlieren.so> <dir> run [baseline | grid-gradient]
            [rectilinear | curvilinear | stretched | masked] [cells] [film=256]

    python3 Benchmarks/distributed.py <Schlieren.so> <dir> measure [ranks ...]
        [rectilinear | curvilinear | stretched | masked] [cells] [film=256]

`rectilinear`: the same volume as an evenly spaced vtkRectilinearGrid (`.pvtr`, read with
`XMLPartitionedRectilinearGridReader`), which takes the uniform route. `curvilinear`: the same
volume on a vtkStructuredGrid whose points are moved by a cell's sine waves (`.pvts`, read with
`XMLPartitionedStructuredGridReader`): pieces of the curvilinear medium, owned by logical cells.
`stretched`: the density as cell data of a stretched vtkRectilinearGrid (`.pvtr`, n + 1 points a
side, its cells growing from 1 to 2 mm across each axis): pieces of the curvilinear medium
cut by the grid's logical extent.
`masked`: the `.pvti` volume with a ball of radius n/8 points outside the data
(`vtkValidPointMask` = 0, as Resample To Image marks a body): n is read whole on each piece and the
masked samples are filled over the whole volume.

`cells`: the curvilinear grid's density as cell data (`rho_c`, the mean of each cell's corners,
written with it), whose samples are the cells' centres.

`film=N`: an N x N film (default 256), to tell what grows with the film from
what falls with the rank count.

`run` prints the render's wall time, rank 0's time in each stage its progress names, and,
from the film's PieceTrace field data,
each rank's rounds, rays handed over and received, bytes sent and received and
owned cells, and from PieceMemory its piece's samples, the values of n it held
whole and its build's bytes a sample at the peak (the memory check's figure); /usr/bin/time prints each rank's peak
resident memory. `baseline` loads the plugin and the reader's information only
(the memory pvbatch holds before any data). `measure` runs both on each rank
count (default 1 2 4; Open MPI's --oversubscribe) and prints each rank's peak
and its rise over the baseline of the same rank.
"""

import os
import sys

plugin, work, mode = sys.argv[1], sys.argv[2], sys.argv[3]

if mode == "measure":
    from rank_runs import launch_ranks

    def launch(ranks, what):
        peaks, out = launch_ranks(ranks, os.path.abspath(__file__), [plugin, work, "run"] + what)
        return {r: mb for r, (mb, _) in peaks.items()}, out

    kind = [a for a in sys.argv[4:]
            if a in ("rectilinear", "curvilinear", "stretched", "masked", "cells")
            or a.startswith("film=")]
    for ranks in [int(a) for a in sys.argv[4:] if a.isdigit()] or [1, 2, 4]:
        base, _ = launch(ranks, ["baseline"] + kind)
        peak, out = launch(ranks, kind)
        print("%d rank(s):" % ranks)
        for line in out.splitlines():
            if line.startswith(("wall", "rank ")) and "maxrss" not in line:
                print("  " + line)
        for r in sorted(peak):
            print("  rank %d: peak %.0f MB, rise %+.0f MB over the baseline's %.0f MB"
                  % (r, peak[r], peak[r] - base.get(r, 0), base.get(r, 0)))
        sys.stdout.flush()
    sys.exit(0)

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager
from vtkmodules.util import numpy_support
from rank_runs import StageClock  # noqa: E402

rectilinear = "rectilinear" in sys.argv[4:]
curvilinear = "curvilinear" in sys.argv[4:]
stretched = "stretched" in sys.argv[4:]
masked = "masked" in sys.argv[4:]
volume = os.path.join(work, "volume.pvtr" if rectilinear else
                      "volume.pvts" if curvilinear else
                      "stretched.pvtr" if stretched else
                      "volume_masked.pvti" if masked else "volume.pvti")
LoadPlugin(plugin, remote=True, ns=globals())

if mode == "write":
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Testing",
                                    "Python"))
    from density_image import density_image  # Testing/Python/density_image.py
    from vtkmodules.vtkIOParallelXML import vtkXMLPImageDataWriter
    n = int(sys.argv[4])
    h = 1e-3
    x = h * (np.arange(n) - n / 2)
    if stretched:
        # Cells from h to 2h wide; the samples at their midpoints.
        i = np.arange(n + 1)
        edges = h * (i + 0.5 * i**2 / n)
        edges -= 0.5 * (edges[0] + edges[-1])
        x = 0.5 * (edges[1:] + edges[:-1])
    rho = np.full((n, n, n), 1.2, dtype=np.float32)
    # Three bumps; the rest quiet (bricks to skip), as in a jet or a plume.
    for (cx, cy, cz, s, a) in ((0.1, -0.05, 0.0, 0.06, 1.0), (-0.2, 0.15, 0.1, 0.04, -0.5),
                               (0.05, 0.2, -0.25, 0.03, 0.8)):
        gx = np.exp(-(x - cx * n * h)**2 / (2 * (s * n * h)**2))
        gy = np.exp(-(x - cy * n * h)**2 / (2 * (s * n * h)**2))
        gz = np.exp(-(x - cz * n * h)**2 / (2 * (s * n * h)**2))
        g = a * gz[:, None, None] * gy[None, :, None] * gx[None, None, :]
        rho += np.where(np.abs(g) > 1e-12, g, 0).astype(np.float32)
    image = density_image(rho, h)
    if masked:
        zz, yy, xx = np.meshgrid(x, x, x, indexing="ij")
        outside = xx**2 + yy**2 + zz**2 < (n * h / 8)**2
        valid = numpy_support.numpy_to_vtk((~outside).astype(np.uint8).ravel(), deep=True)
        valid.SetName("vtkValidPointMask")
        image.GetPointData().AddArray(valid)
        del zz, yy, xx, outside
    os.makedirs(work, exist_ok=True)
    writer = vtkXMLPImageDataWriter()
    if rectilinear or stretched:
        # The same coordinates along each axis: the points, or the cells' edges.
        from vtkmodules.vtkCommonDataModel import vtkRectilinearGrid
        from vtkmodules.vtkIOParallelXML import vtkXMLPRectilinearGridWriter
        coordinates = edges if stretched else h * np.arange(n)
        grid = vtkRectilinearGrid()
        grid.SetDimensions(*[coordinates.size] * 3)
        axis = numpy_support.numpy_to_vtk(coordinates, deep=True)
        grid.SetXCoordinates(axis)
        grid.SetYCoordinates(axis)
        grid.SetZCoordinates(axis)
        data = grid.GetCellData() if stretched else grid.GetPointData()
        data.AddArray(image.GetPointData().GetArray("rho"))
        image = grid
        writer = vtkXMLPRectilinearGridWriter()
    if curvilinear:
        from vtkmodules.vtkCommonCore import vtkPoints
        from vtkmodules.vtkCommonDataModel import vtkStructuredGrid
        from vtkmodules.vtkIOParallelXML import vtkXMLPStructuredGridWriter
        zz, yy, xx = np.meshgrid(x, x, x, indexing="ij")
        span = x[-1] - x[0]
        # Interior waves of a cell: the faces stay planes, the pieces are not boxes.
        xs = xx + h * np.sin(np.pi * (xx - x[0]) / span) * np.sin(2 * np.pi * zz / span)
        zs = zz + h * np.sin(np.pi * (zz - x[0]) / span) * np.sin(2 * np.pi * yy / span)
        points = vtkPoints()
        points.SetData(numpy_support.numpy_to_vtk(
            np.stack([xs.ravel(), yy.ravel(), zs.ravel()], axis=1).copy(), deep=True))
        grid = vtkStructuredGrid()
        grid.SetDimensions(n, n, n)
        grid.SetPoints(points)
        grid.GetPointData().AddArray(image.GetPointData().GetArray("rho"))
        c = rho.astype(np.float64)
        c = 0.5 * (c[1:] + c[:-1])
        c = 0.5 * (c[:, 1:] + c[:, :-1])
        c = 0.5 * (c[:, :, 1:] + c[:, :, :-1])
        cells = numpy_support.numpy_to_vtk(c.astype(np.float32).ravel(), deep=True)
        cells.SetName("rho_c")
        grid.GetCellData().AddArray(cells)
        image = grid
        writer = vtkXMLPStructuredGridWriter()
    writer.SetFileName(volume)
    writer.SetInputData(image)
    writer.SetNumberOfPieces(8)
    writer.SetStartPiece(0)
    writer.SetEndPiece(7)
    writer.SetDataModeToBinary()
    writer.Write()
    print("wrote %s" % volume)
    sys.exit(0)

reader = (XMLPartitionedRectilinearGridReader if rectilinear or stretched else
          XMLPartitionedStructuredGridReader if curvilinear else
          XMLPartitionedImageDataReader)(FileName=[volume])
if stretched:
    reader.CellArrayStatus = ["rho"]
elif "cells" in sys.argv[4:]:
    reader.CellArrayStatus = ["rho_c"]
    reader.PointArrayStatus = []
else:
    reader.PointArrayStatus = ["rho"] + (["vtkValidPointMask"] if masked else [])
img = SchlierenImage(Input=reader)
img.Density = (["CELLS", "rho"] if stretched else
               ["CELLS", "rho_c"] if "cells" in sys.argv[4:] else ["POINTS", "rho"])
img.Mode = "Shadowgraph"
img.ViewAxis = "+X"  # across the first cuts: every ray is handed over
side = int(([a[5:] for a in sys.argv[4:] if a.startswith("film=")] or ["256"])[0])
img.ImageResolution = [side, side]
img.ScreenDistance = 0.5
if "grid-gradient" in sys.argv[4:]:
    # Built from the whole arrays on one rank too (not by slabs): the memory
    # budget's case.
    img.Gradient = "Finite Difference"


def render():
    # Rank 0's time in each stage its progress names (the film's assembly is
    # "depositing the beams": each rank's own beams, then the films summed).
    clock = StageClock(img.GetClientSideObject())
    clock.start()
    img.UpdatePipeline()
    wall = clock.stop()
    print("rank 0's stages: " + clock.report())
    data = servermanager.Fetch(img, 0)
    stats = data.GetFieldData().GetArray("PieceTrace")
    print("wall %.2f s" % wall)
    if stats is not None:
        rows = numpy_support.vtk_to_numpy(stats).reshape(-1, stats.GetNumberOfComponents())
        for r, row in enumerate(rows):
            # The ray states are all of one size: what a rank receives, in bytes.
            per_ray = rows[:, 3].sum() / max(1, rows[:, 1].sum())
            print("rank %d: rounds %d, handed over %d, received %d, bytes sent %d, bytes "
                  "received %d, owned cells %d, beams deposited %d, exit states held at "
                  "once %d, beam vertices held %d" % (r, row[0], row[1], row[2], row[3],
                                                    row[2] * per_ray, row[4], row[5],
                                                    row[6] if row.size > 6 else -1,
                                                    row[7] if row.size > 7 else -1))
    memory = data.GetFieldData().GetArray("PieceMemory")
    if memory is not None:
        rows = numpy_support.vtk_to_numpy(memory).reshape(-1, 3)
        for r, row in enumerate(rows):
            print("rank %d: piece of %d samples, %d of n held whole, its build %.2f bytes a "
                  "sample at the peak" % (r, row[0], row[1], row[2]))
    e = numpy_support.vtk_to_numpy(data.GetPointData().GetArray("Irradiance"))
    np.save(os.path.join(work, "film_%d.npy" % servermanager.vtkProcessModule.GetProcessModule()
                         .GetNumberOfLocalPartitions()), e)


# The baseline ends as the run does (an early exit would end the other ranks
# before their /usr/bin/time reports).
if len(sys.argv) > 4 and sys.argv[4] == "baseline":
    reader.UpdatePipelineInformation()
    print("baseline")
else:
    render()
