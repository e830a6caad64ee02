"""Render a shadowgraph and a schlieren image of the bundled demo volume with the Schlieren plugin.

    pvbatch Data/render_demo.py [--plugin build/.../Schlieren.so] [--output PNG] ...

Reads Data/demo_volume.vti (point array "rho", kg/m^3, SI coordinates), looks
along +Y (blast wave on the left, plume on the right, z up), and writes each
film-plane irradiance as an 8-bit grey PNG, one image pixel per PNG pixel,
with undisturbed light mid-grey: the shadowgraph's irradiance 0 .. 2 onto
black .. white; the schlieren image's 0 .. 2 (1 - Cutoff), so that its
background (1 - Cutoff) is mid-grey too. The schlieren bench: an ideal
schlieren head of focal length 1 m, a slit whose image is 1 mm high, a knife
edge along the image's vertical (z) axis covering half of it (Knife Edge
Angle 0: the edge runs along u = z and blocks from -x, so light deflected
towards +x brightens), the camera focused on the volume's mid-plane. Prints
each render time and image size, the schlieren PNG's path and, last, the
shadowgraph PNG's path.
"""

import os
import sys

from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "scripts"))
from grey_png import render_to_png  # noqa: E402 (scripts/grey_png.py)
from demo_volume import demo_image, demo_volume  # noqa: E402 (scripts/demo_volume.py)
from plugin_script import (add_knife_edge_arguments, add_png_arguments, load_plugin,  # noqa: E402
                           plugin_parser)

here = os.path.dirname(os.path.abspath(__file__))
parser = plugin_parser(__doc__.splitlines()[0], os.path.join(here, "demo_volume.vti"))
add_png_arguments(parser, "demo")
parser.add_argument("--screen-distance", type=float, default=1.0,
                    help="shadowgraph: metres from the volume's mid-plane to the focus plane")
parser.add_argument("--resolution", type=int, default=512, help="pixels per side")
parser.add_argument("--focal-length", type=float, default=1.0,
                    help="schlieren: focal length of the schlieren head, m")
add_knife_edge_arguments(parser, source_size=1e-3)
parser.add_argument("--knife-angle", type=float, default=0.0,
                    help="schlieren: knife edge angle from the image u (z) axis, degrees")
args = parser.parse_args()

load_plugin(args.plugin, "render_demo", "build it first: bash scripts/demo.sh", globals())

reader = demo_volume(args.input)


def make_image(**properties):
    return demo_image(SchlierenImage(Input=reader), args.resolution, **properties)


def render(img, output, background, label):
    """Renders, writes the PNG (background mid-grey); returns a summary."""
    return render_to_png(img, output, background, label, "Y", rows_along_u=True)  # z up, x right


# 1 m: the blast wave's dense shell focuses to a bright ring inside a dark band
# and the plume's cells show, before caustics (from about 2 m) widen the ring.
shadowgraph = make_image(Mode="Shadowgraph", ScreenDistance=args.screen_distance)
shadowgraph_summary = render(shadowgraph, args.output, 1.0, "shadowgraph")

# The blast wave deflects by up to 2 mrad, the plume by 0.1 to 0.4 mrad: with
# a 1 mm slit image half covered (a = 0.5 mm at f2 = 1 m) the plume stays in
# the linear range (|contrast| = f2 eps / a below 1) and only the shock's
# shell saturates. An edge along z shows deflection along x, across the plume.
schlieren = make_image(Mode="Schlieren", ScreenDistance=0.0, FocalLength=args.focal_length,
                       CutoffShape="Knife Edge", KnifeEdgeAngle=args.knife_angle,
                       Cutoff=args.cutoff, SourceShape="Slit", SourceSize=args.source_size)
schlieren_summary = render(schlieren, args.schlieren_output,
                           1.0 - args.cutoff if args.cutoff < 1.0 else 1.0, "schlieren")

print(shadowgraph_summary)
print(schlieren_summary + ", background 1 - Cutoff = %g" % (1.0 - args.cutoff))
print("schlieren PNG: %s" % os.path.abspath(args.schlieren_output))
print(os.path.abspath(args.output))
