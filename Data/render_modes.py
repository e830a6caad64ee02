"""Render the graded filter, colour wheel, interferometry and BOS images of the demo volume.

    pvbatch Data/render_modes.py [--plugin build/.../Schlieren.so] [--output-dir DIR] [--resolution N]

Reads Data/demo_volume.vti as Data/render_demo.py does (point array "rho",
looking along +Y, z up) and writes, one image pixel per PNG pixel:
  graded_filter.png   schlieren head f2 = 1 m, 1 mm slit, Graded Filter 5 mm
                      wide across x: irradiance 0 .. 1 onto black .. white
                      (background 0.5, mid-grey);
  colour_wheel.png    0.2 mm circular source, Colour Wheel saturating at
                      0.5 mm (0.5 mrad): the film's Colour times its
                      irradiance (held to 1);
  interferogram.png   Interferometry at 532 nm, infinite fringe: 0 .. 1 onto
                      black .. white;
  bos.png             Background Oriented Schlieren, random dots of 3 pixels
                      0.5 m before the mid-plane: Irradiance - ReferenceIrradiance,
                      -0.5 .. 0.5 onto black .. white;
  bos_background.png  the BOS Irradiance itself (the dots seen through the flow).
Prints each render time.
"""

import os
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from vtkmodules.util import numpy_support

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "scripts"))
from grey_png import IMAGE_AXES, film_uv, render_film, write_grey_png, write_png  # noqa: E402
from demo_volume import demo_image, demo_volume  # noqa: E402 (scripts/demo_volume.py)
from plugin_script import ROOT, load_plugin, plugin_parser  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
parser = plugin_parser(__doc__.splitlines()[0], os.path.join(here, "demo_volume.vti"))
parser.add_argument("--output-dir", default=os.path.join(ROOT, "build", "demo"))
parser.add_argument("--resolution", type=int, default=256, help="pixels per side")
args = parser.parse_args()

load_plugin(args.plugin, "render_modes", "build it first: bash scripts/demo.sh", globals())
reader = demo_volume(args.input)


def render(label, **properties):
    """The film of one render (z up, x right) and its render time."""
    img = demo_image(SchlierenImage(Input=reader), args.resolution, **properties)
    film, seconds = render_film(img, label)
    print("%s: render time %.2f s, %d x %d pixels" % (label, seconds, args.resolution,
                                                     args.resolution))
    return film


def grey(film, name="Irradiance"):
    return film_uv(film, "Y", name).T  # rows up z, columns along x


def colour_uv(film):
    """The film's Colour as [z, x, 3] (rows up z)."""
    nx, ny, nz = film.GetDimensions()
    cube = numpy_support.vtk_to_numpy(film.GetPointData().GetArray("Colour")).reshape(nz, ny, nx, 3)
    u, v = IMAGE_AXES["Y"]
    return cube.transpose(2 - v, 2 - u, 2 - (3 - u - v), 3)[:, :, 0, :].transpose(1, 0, 2)


out = args.output_dir
film = render("graded filter", Mode="Schlieren", ScreenDistance=0.0, FocalLength=1.0,
              CutoffShape="Graded Filter", GradedWidth=5e-3, KnifeEdgeAngle=0.0,
              SourceShape="Slit", SourceSize=1e-3)
write_grey_png(os.path.join(out, "graded_filter.png"), grey(film), 255.0)

film = render("colour wheel", Mode="Schlieren", ScreenDistance=0.0, FocalLength=1.0,
              CutoffShape="Colour Wheel", ColourWheelRadius=5e-4, SourceShape="Circle",
              SourceSize=2e-4)
rgb = colour_uv(film) * np.minimum(grey(film), 1.0)[:, :, None]
write_png(os.path.join(out, "colour_wheel.png"),
          np.clip(np.rint(rgb * 255), 0, 255).astype(np.uint8), "rgb")

film = render("interferometry", Mode="Interferometry", ScreenDistance=0.0,
              Wavelength=532e-9, ReferenceTilt=[0.0, 0.0])
write_grey_png(os.path.join(out, "interferogram.png"), grey(film), 255.0)

film = render("background oriented schlieren", Mode="Background Oriented Schlieren",
              BackgroundDistance=0.5, DotSize=0.0, DotDensity=0.5, PatternSeed=1)
write_grey_png(os.path.join(out, "bos.png"),
               grey(film) - grey(film, "ReferenceIrradiance") + 0.5, 255.0)
write_grey_png(os.path.join(out, "bos_background.png"), grey(film), 255.0)
print(os.path.abspath(out))
