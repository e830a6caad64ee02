"""Render a shadowgraph of the bundled demo volume with the Schlieren plugin.

    pvbatch Data/render_demo.py [--plugin build/.../Schlieren.so] [--output PNG] ...

Reads Data/demo_volume.vti (point array "rho", kg/m^3, SI coordinates), looks
along +Y (blast wave on the left, plume on the right, z up), and writes the
film-plane irradiance as an 8-bit grey PNG, one image pixel per PNG pixel:
irradiance 0 .. 2 onto black .. white, undisturbed light (1) mid-grey. Prints
the render time, the image size and the PNG's path.
"""

import argparse
import os
import sys
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkPNGWriter

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--plugin", default=os.path.join(
    root, "build", "lib", "paraview-5.11", "plugins", "Schlieren", "Schlieren.so"))
parser.add_argument("--input", default=os.path.join(here, "demo_volume.vti"))
parser.add_argument("--output", default=os.path.join(root, "build", "demo", "shadowgraph.png"))
parser.add_argument("--screen-distance", type=float, default=1.0,
                    help="metres from the volume's mid-plane to the focus plane")
parser.add_argument("--resolution", type=int, default=512, help="pixels per side")
args = parser.parse_args()

if not os.path.exists(args.plugin):
    sys.exit("render_demo: no plugin at %s (build it first: bash scripts/demo.sh)" % args.plugin)
LoadPlugin(args.plugin, ns=globals())

reader = XMLImageDataReader(FileName=[args.input])
reader.PointArrayStatus = ["rho"]
reader.UpdatePipeline()

img = SchlierenImage(Input=reader)
img.Density = ["POINTS", "rho"]
img.Mode = "Shadowgraph"
img.ViewAxis = "+Y"
img.ImageResolution = [args.resolution, args.resolution]
# 1 m: the blast wave's dense shell focuses to a bright ring inside a dark band
# and the plume's cells show, before caustics (from about 2 m) widen the ring.
img.ScreenDistance = args.screen_distance

start = time.perf_counter()
img.UpdatePipeline()
seconds = time.perf_counter() - start

film = servermanager.Fetch(img, 0)
array = film.GetPointData().GetArray("Irradiance")
if array is None:
    sys.exit("render_demo: the filter produced no image (see the error above)")
# For a +-Y view the image axes are (u, v) = (z, x); VTK stores x fastest, so
# the values reshape to [z, x]: rows up the volume, columns along x.
nx, _, nz = film.GetDimensions()
irradiance = numpy_support.vtk_to_numpy(array).reshape(nz, nx)
grey = np.clip(np.rint(irradiance * 127.5), 0, 255).astype(np.uint8)

picture = vtkImageData()
picture.SetDimensions(nx, nz, 1)  # PNG rows from the bottom: z up, x to the right
pixels = numpy_support.numpy_to_vtk(grey.ravel(), deep=True)
pixels.SetName("grey")
picture.GetPointData().SetScalars(pixels)
os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
writer = vtkPNGWriter()
writer.SetFileName(args.output)
writer.SetInputData(picture)
writer.Write()

print("render time: %.2f s" % seconds)
print("image: %d x %d pixels (irradiance %.3f .. %.3f, mean %.4f)"
      % (nx, nz, irradiance.min(), irradiance.max(), irradiance.mean()))
print(os.path.abspath(args.output))
