"""Render a shadowgraph and a schlieren image of ParaView's disk_out_ref.ex2 with the plugin.

    pvpython --force-offscreen-rendering Data/render_disk_out_ref.py [--plugin .../Schlieren.so] ...

Reads Data/disk_out_ref.ex2 (ParaView's tutorial data, see Data/README.md)
with the Exodus II reader, merges its block, resamples it to a uniform image
(Resample To Image; points outside the mesh get vtkValidPointMask = 0 and the
filter fills them with a smooth continuation of the valid field) and
images it looking along +X: the image's horizontal axis is y, its vertical
axis z (up; the gas comes in at the top, flows down onto the hot disk that
tops a central cylinder and leaves through the annulus around it at the
bottom).

Assumptions, as the file carries no units: coordinates in cm (Length Scale
0.01); Temp in K; Pres a gauge offset in Pa on top of 101325 Pa (it is below
0.03, so it barely matters); AsH3, GaMe3, CH4 and H2 are mass fractions
(they sum to 1). The density is the ideal gas's, p W / (R T), with the
mixture's molar mass from the mass fractions. H2 and CH4 take the built-in
Gladstone-Dale table's coefficients; AsH3 and GaMe3 are not in it, and take
estimates from their molar refractivities (K = 3 R_m / (2 W), R_m about 15
and 30 cm^3/mol; see Data/README.md), with their molar masses.

The disk and the cylinder under it are not part of the mesh: Resample To
Image marks them invalid, the filter fills them (and the corners around the
pipe) with a smooth continuation of the gas around them, and light crosses
them as if they were gas: the disk casts no silhouette.

Writes each film-plane irradiance as an 8-bit grey PNG, one image pixel per
PNG pixel (square pixels: the height follows the window's aspect ratio), with
undisturbed light mid-grey: the shadowgraph's irradiance 0 .. 2 onto black ..
white, the schlieren image's 0 .. 2 (1 - Cutoff). The schlieren bench: an
ideal schlieren head of focal length 1 m, a slit whose image is 0.5 mm high, a
knife edge along the image's horizontal (y) axis covering half of it (Knife
Edge Angle 0: it blocks from -z, so light deflected upwards brightens), the
camera focused on the volume's mid-plane. Prints each render time and image
size, the schlieren PNG's path and, last, the shadowgraph PNG's path.
"""

import os
import sys

from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "scripts"))
from grey_png import render_to_png  # noqa: E402 (scripts/grey_png.py)
from plugin_script import (add_knife_edge_arguments, add_png_arguments, load_plugin,  # noqa: E402
                           plugin_parser, with_properties)

# Gladstone-Dale coefficient (m^3/kg) and molar mass (kg/mol) of the two species
# the built-in table lacks; K = 3 R_m / (2 W) with R_m = 15 and 30 cm^3/mol.
SPECIES_COEFFICIENTS = "AsH3 2.89e-4 77.945e-3; GaMe3 3.92e-4 114.83e-3"

here = os.path.dirname(os.path.abspath(__file__))
parser = plugin_parser(__doc__.splitlines()[0], os.path.join(here, "disk_out_ref.ex2"))
add_png_arguments(parser, "disk_out_ref")
parser.add_argument("--samples", type=int, default=96,
                    help="Resample To Image points per axis")
parser.add_argument("--width", type=int, default=256,
                    help="image pixels along y (the height follows the aspect ratio)")
parser.add_argument("--screen-distance", type=float, default=5.0,
                    help="shadowgraph: metres from the volume's mid-plane to the focus plane")
add_knife_edge_arguments(parser, source_size=0.5e-3)
args = parser.parse_args()

load_plugin(args.plugin, "render_disk_out_ref", "build it first", globals())

reader = ExodusIIReader(FileName=[args.input])
reader.PointVariables = ["Temp", "V", "Pres", "AsH3", "GaMe3", "CH4", "H2"]
merged = MergeBlocks(Input=reader)
volume = ResampleToImage(Input=merged)
volume.SamplingDimensions = [args.samples] * 3
volume.UpdatePipeline()
bounds = volume.GetDataInformation().GetBounds()
height = max(1, int(round(args.width * (bounds[5] - bounds[4]) / (bounds[3] - bounds[2]))))


def make_image(**properties):
    img = SchlierenImage(Input=volume)
    img.DensitySource = "Ideal Gas"
    img.Pressure = ["POINTS", "Pres"]
    img.Temperature = ["POINTS", "Temp"]
    img.BackgroundPressure = 101325.0
    img.MassFractions = ["AsH3", "GaMe3", "CH4", "H2"]
    img.SpeciesCoefficients = SPECIES_COEFFICIENTS
    img.LengthScale = 0.01
    img.ViewAxis = "+X"
    img.ImageResolution = [args.width, height]
    return with_properties(img, properties)


def render(img, output, background, label):
    """Renders, writes the PNG (background mid-grey); returns a summary."""
    return render_to_png(img, output, background, label, "X")  # z up, y right


shadowgraph = make_image(Mode="Shadowgraph", ScreenDistance=args.screen_distance)
shadowgraph_summary = render(shadowgraph, args.output, 1.0, "shadowgraph")

schlieren = make_image(Mode="Schlieren", ScreenDistance=0.0, FocalLength=1.0,
                       CutoffShape="Knife Edge", KnifeEdgeAngle=0.0, Cutoff=args.cutoff,
                       SourceShape="Slit", SourceSize=args.source_size)
schlieren_summary = render(schlieren, args.schlieren_output,
                           1.0 - args.cutoff if args.cutoff < 1.0 else 1.0, "schlieren")

print("resampled to %d^3 points over y %.2f .. %.2f, z %.2f .. %.2f (cm)"
      % (args.samples, bounds[2], bounds[3], bounds[4], bounds[5]))
print(shadowgraph_summary)
print(schlieren_summary + ", background 1 - Cutoff = %g" % (1.0 - args.cutoff))
print("schlieren PNG: %s" % os.path.abspath(args.schlieren_output))
print(os.path.abspath(args.output))
