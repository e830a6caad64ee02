"""Zoomed films of the demo volume against its full film, through the plugin.

    pvpython Benchmarks/zoom_window.py [--plugin Schlieren.so] [--out DIR] [--label NAME]

Renders Data/demo_volume.vti along +Y at 512 x 512: the full film, and 2x and
4x ImageWindows (on the full film's pixel edges) around the plume and around
the blast wave; Shadowgraph at ScreenDistance 0.5 m and Schlieren at 0 (the
demo's knife-edge bench). Prints one line per render: mode, window, seconds
(the filter's update, and the process's CPU time), TracedRays, and the largest difference of the window's
pixels, averaged over each full-film pixel, from the full film's. Writes each
film's irradiance to DIR/<label>-<mode>-<window>.npy. Run it once per build
and alternate the builds: the machine's speed drifts.
"""

import argparse
import os
import time

import numpy as np
from paraview.simple import Delete, LoadPlugin, XMLImageDataReader, servermanager
from vtkmodules.util import numpy_support

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--plugin", default=os.path.join(
    ROOT, "build", "lib", "paraview-5.11", "plugins", "Schlieren", "Schlieren.so"))
parser.add_argument("--input", default=os.path.join(ROOT, "Data", "demo_volume.vti"))
parser.add_argument("--out", default=os.path.join(ROOT, "build", "zoom"))
parser.add_argument("--label", default="run")
parser.add_argument("--modes", default="Shadowgraph,Schlieren")
parser.add_argument("--guide", action="store_true",
                    help="instead: the view-and-film guide's 4x window on the blast wave's edge "
                         "(u -9 .. 13 mm, v -17 .. 5 mm), shadowgraph at 1 m, and its full film")
args = parser.parse_args()
LoadPlugin(args.plugin, ns=globals())
os.makedirs(args.out, exist_ok=True)

N, LO, SIDE = 512, -0.044, 0.088
PIXEL = SIDE / N
# (first full-film pixel along u = z, along v = x, full-film pixels per side)
WINDOWS = {"full": (0, 0, N), "plume2x": (128, 221, 256), "plume4x": (192, 285, 128),
           "blast2x": (140, 41, 256), "blast4x": (204, 105, 128)}
MODES = {
    "Shadowgraph": dict(Mode="Shadowgraph", ScreenDistance=0.5),
    "Schlieren": dict(Mode="Schlieren", ScreenDistance=0.0, FocalLength=1.0,
                      CutoffShape="Knife Edge", KnifeEdgeAngle=0.0, Cutoff=0.5,
                      SourceShape="Slit", SourceSize=1e-3),
}

reader = XMLImageDataReader(FileName=[args.input])
reader.PointArrayStatus = ["rho"]
reader.UpdatePipeline()

if args.guide:
    MODES = {"Shadowgraph": dict(Mode="Shadowgraph", ScreenDistance=1.0)}
    WINDOWS = {"full": (0, 0, N), "guide4x": (-0.009, -0.017, 0.013, 0.005)}
for mode in args.modes.split(",") if not args.guide else ["Shadowgraph"]:
    full = None
    for name, where in WINDOWS.items():
        img = SchlierenImage(Input=reader)
        img.Density = ["POINTS", "rho"]
        img.ViewAxis = "+Y"
        img.ImageResolution = [N, N]
        for key, value in MODES[mode].items():
            setattr(img, key, value)
        if len(where) == 4:
            img.ImageWindow = list(where)  # not on the full film's pixel edges
        elif name != "full":
            i0, j0, side = where
            img.ImageWindow = [LO + i0 * PIXEL, LO + j0 * PIXEL, LO + (i0 + side) * PIXEL,
                               LO + (j0 + side) * PIXEL]
        t0, c0 = time.perf_counter(), time.process_time()
        img.UpdatePipeline()
        seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
        film = servermanager.Fetch(img)
        if film.IsA("vtkMultiBlockDataSet"):
            film = film.GetBlock(0)
        rays = film.GetFieldData().GetArray("TracedRays").GetValue(0)
        nx, ny, nz = film.GetDimensions()
        # +Y: u = z, v = x; VTK stores x fastest, so [z, y, x] -> [u, v].
        cube = numpy_support.vtk_to_numpy(film.GetPointData().GetArray("Irradiance"))
        picture = cube.reshape(nz, ny, nx)[:, 0, :]  # [u, v]
        np.save(os.path.join(args.out, "%s-%s-%s.npy" % (args.label, mode, name)), picture)
        if full is None:
            full = picture
            worst = 0.0
        elif len(where) == 4:
            worst = float("nan")
        else:
            zoom = N // side
            binned = picture.reshape(side, zoom, side, zoom).mean(axis=(1, 3))
            worst = float(np.abs(binned - full[i0:i0 + side, j0:j0 + side]).max())
        print("%s %s %s %.2f s (CPU %.2f s) %d rays, largest pixel difference from the full "
              "film %.3g" % (args.label, mode, name, seconds, cpu, rays, worst), flush=True)
        Delete(img)
