"""Hexahedral meshes graded 100:1 toward a wall, measured: n x 2n x n cells
over a 0.1 m cube, the layers along y a geometric progression from the wall
y = 0, cell data of a thin boundary layer (density falling by 0.05 kg/m^3
over 1 mm at the wall) and a bump near it. Each mesh is rendered as a
shadowgraph along z (0.1 m screen distance) on the one lattice at the typical
spacing (ReconstructionLevels 1), on the graded levels (0, automatic) and on
one lattice at the levels' finest spacing (ReconstructionSpacing),
against the analytic field sampled on a uniform image of 129 x 1025 x 129
points (1/1024 of the side along y, finer than the finest level; 1/128
across). Each render runs in a process of its own: its peak resident memory
(ru_maxrss) and the memory the mesh alone holds, the reconstruction's samples
(the film's ReconstructionSamples: lattice nodes or level cells; the medium
holds about 4 bytes of coefficients per sample), RMS and largest film error
in units of the undisturbed irradiance, over the film and within 5 mm of the
wall, and the render's time. Figures only: nothing is asserted.

    pvpython --force-offscreen-rendering Benchmarks/graded.py <Schlieren.so> [n ...]
"""

import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

SIDE = 0.1      # m
RES = [256, 256]
STRETCH = 100.0
DELTA = 0.01 * SIDE  # the boundary layer's thickness, m
REFERENCE = (129, 1025, 129)
PVPYTHON = os.environ.get("PVPYTHON", shutil.which("pvpython") or "pvpython")


def density(x, y, z):
    bump = np.exp(-((x - 0.5 * SIDE) ** 2 + (y - 0.12 * SIDE) ** 2 + (z - 0.5 * SIDE) ** 2)
                  / (2 * (0.06 * SIDE) ** 2))
    return 1.2 - 0.05 * np.exp(-y / DELTA) + 0.02 * bump


def wall_faces(layers):
    r = STRETCH ** (1.0 / (layers - 1))
    widths = r ** np.arange(layers)
    return np.concatenate([[0], np.cumsum(widths)]) / widths.sum() * SIDE


def worker(plugin, case, n, out):
    from paraview.simple import LoadPlugin, PVTrivialProducer, Delete
    from paraview import servermanager
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData, vtkRectilinearGrid
    from vtkmodules.vtkFiltersCore import vtkAppendFilter
    LoadPlugin(plugin, ns=globals())
    if case == "reference":
        img = vtkImageData()
        img.SetDimensions(*REFERENCE)
        img.SetSpacing(*[SIDE / (d - 1) for d in REFERENCE])
        z, y, x = np.meshgrid(*[np.arange(d) * SIDE / (d - 1) for d in REFERENCE[::-1]],
                              indexing="ij")
        rho = numpy_support.numpy_to_vtk(density(x, y, z).ravel(), deep=True)
        rho.SetName("rho")
        img.GetPointData().AddArray(rho)
        data, association, cells = img, "POINTS", 0
    else:
        rg = vtkRectilinearGrid()
        rg.SetDimensions(n + 1, 2 * n + 1, n + 1)
        even = np.linspace(0, SIDE, n + 1)
        ys = wall_faces(2 * n)
        for setter, values in ((rg.SetXCoordinates, even), (rg.SetYCoordinates, ys),
                               (rg.SetZCoordinates, even)):
            setter(numpy_support.numpy_to_vtk(values, deep=True))
        app = vtkAppendFilter()  # an unstructured grid of hexahedra
        app.SetInputData(rg)
        app.Update()
        data = app.GetOutput()
        xc = 0.5 * (even[1:] + even[:-1])
        yc = 0.5 * (ys[1:] + ys[:-1])
        z, y, x = np.meshgrid(xc, yc, xc, indexing="ij")
        rho = numpy_support.numpy_to_vtk(density(x, y, z).ravel(), deep=True)
        rho.SetName("rho")
        data.GetCellData().AddArray(rho)
        association, cells = "CELLS", data.GetNumberOfCells()
    src = PVTrivialProducer()
    src.GetClientSideObject().SetOutput(data)
    src.UpdatePipeline()
    held = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    f = globals()["SchlierenImage"](Input=src)
    f.Density = [association, "rho"]
    f.Mode = "Shadowgraph"
    f.ScreenDistance = 0.1
    f.ImageResolution = RES
    if case == "lattice":
        f.ReconstructionLevels = 1
    if case.startswith("fine:"):  # one lattice at the finest level's spacing
        f.ReconstructionLevels = 1
        f.ReconstructionSpacing = float(case[5:])
    start = time.time()
    f.UpdatePipeline()
    elapsed = time.time() - start
    d = servermanager.Fetch(f)
    film = numpy_support.vtk_to_numpy(d.GetPointData().GetArray("Irradiance"))
    np.save(out, film.reshape(RES[1], RES[0]))
    levels = d.GetFieldData().GetArray("ReconstructionLevels")
    samples = d.GetFieldData().GetArray("ReconstructionSamples")
    Delete(f)
    print(json.dumps({
        "cells": cells, "time": elapsed, "held_mb": held,
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "levels": int(levels.GetValue(0)) if levels else 0,
        "samples": float(samples.GetValue(0)) if samples else 0.0}))


def run(plugin, case, n, folder):
    out = os.path.join(folder, "%s-%d.npy" % (case, n))
    text = subprocess.run([PVPYTHON, "--force-offscreen-rendering", __file__, plugin,
                           "--case", case, str(n), out], check=True, capture_output=True,
                          text=True).stdout
    line = [t for t in text.splitlines() if t.startswith("{")][-1]
    return json.loads(line), np.load(out)


def main(plugin, sizes):
    with tempfile.TemporaryDirectory() as folder:
        ref, reference = run(plugin, "reference", 0, folder)
        v = (np.arange(RES[1]) + 0.5) / RES[1] * SIDE  # film rows along y
        wall = v < 0.05 * SIDE
        print("reference: the analytic field on a %d x %d x %d image, %.1f s, peak %.0f MB"
              % (REFERENCE + (ref["time"], ref["peak_mb"])))
        print("%6s %-8s %6s %10s %8s %8s %10s %10s %10s %10s %7s"
              % ("cells", "route", "levels", "samples", "mesh MB", "peak MB", "RMS", "max",
                 "RMS wall", "max wall", "time s"))
        for n in sizes:
            cases = ["lattice", "levels", None]
            typical = finest = 0.0
            for case in cases:
                if case is None:  # one lattice at the levels' finest spacing
                    case = "fine:%.9g" % finest
                r, film = run(plugin, case, n, folder)
                if case == "lattice":  # the typical spacing, from the lattice's nodes
                    typical = SIDE / (round(r["samples"] ** (1.0 / 3.0)) - 1)
                if case == "levels":
                    finest = typical / 2 ** (r["levels"] - 1)
                err = film - reference
                label = "fine" if case.startswith("fine") else case
                print("%6d %-8s %6d %10.0f %8.0f %8.0f %10.3e %10.3e %10.3e %10.3e %7.2f"
                      % (r["cells"], label, r["levels"], r["samples"], r["held_mb"], r["peak_mb"],
                         np.sqrt(np.mean(err ** 2)), np.abs(err).max(),
                         np.sqrt(np.mean(err[wall] ** 2)), np.abs(err[wall]).max(), r["time"]))
                sys.stdout.flush()


if __name__ == "__main__":
    if "--case" in sys.argv:
        at = sys.argv.index("--case")
        worker(sys.argv[1], sys.argv[at + 1], int(sys.argv[at + 2]), sys.argv[at + 3])
    else:
        main(sys.argv[1], [int(a) for a in sys.argv[2:]] or [16, 24, 32])
