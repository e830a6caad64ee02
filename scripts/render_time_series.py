"""Render every time step of a density series to numbered grey PNGs with the Schlieren plugin.

    pvbatch scripts/render_time_series.py --plugin <Schlieren.so> --output-dir DIR
        [--density rho] [--resolution 256 256] [--mode Shadowgraph|Schlieren]
        [--view-axis +Z] [--length-scale 1] [--screen-distance 1]
        [--sensor Irradiance|Camera] [--bit-depth 12] [--full-well 20000]
        [--background-level 0.5] [--gamma 1] [--read-noise 0] [--no-shot-noise]
        [--noise-seed 0] [--fill-factor 1] FILE [FILE ...]
    mpiexec -n 2 pvbatch --symmetric scripts/render_time_series.py ...   (same arguments)

FILE: .vti files forming a series (one step each, in the order given, timed
by their TimeValue field data where they carry one, else 0, 1, 2, ...) or
one .pvd. Step i goes to DIR/schlieren_<i, 4 digits>.png; DIR/schlieren_steps.csv
lists each step's time and file. The frames are film-plane irradiance with
one fixed linear mapping, grey = 128 x irradiance clamped to 0 .. 255
(undisturbed light, 1, is grey 128), so that frames compare with each other
and between runs. A PNG is W x H pixels as --resolution says: columns along
the filter's image axis u, rows up its axis v ((u, v) = (y, z) for a +-X view,
(z, x) for +-Y, (x, y) for +-Z).

With --sensor Camera the frames are the camera's counts as recorded (the
filter's Counts array, not rescaled): 16-bit PNGs, 8-bit for --bit-depth 8.
Step i uses noise seed --noise-seed + i, so that each frame has its own noise,
as a camera's frames do; a frame's counts depend on its seed only.

Under MPI, rank r of R renders steps r, r + R, ... on its own: each rank drives
its local VTK pipeline for the whole volume (piece 0 of 1), so no rank waits
for another. That needs pvbatch's --symmetric, where every rank runs this
script; the proxies' own updates would be collective and render one step on
all ranks at once.
"""

import argparse
import csv
import os
import sys
import time

from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.vtkCommonDataModel import vtkDataObject

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grey_png import film_uv, write_counts_png, write_grey_png  # noqa: E402 (next to this script)

# The fixed mapping: grey = 128 x irradiance, rounded, clamped to 0 .. 255
# (irradiance 0 .. 2 onto 0 .. 256). Undisturbed light, 1, is 128 exactly: a
# mid-grey of 127.5 would round the flat background to 127 or 128 by noise.
GREY_PER_IRRADIANCE = 128.0

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--plugin", required=True, help="path to Schlieren.so")
parser.add_argument("--output-dir", required=True, help="folder for the PNGs")
parser.add_argument("--density", default="rho", help="density array, kg/m^3 (point or cell data)")
parser.add_argument("--resolution", type=int, nargs=2, default=[256, 256], metavar=("W", "H"),
                    help="image pixels")
parser.add_argument("--mode", choices=["Shadowgraph", "Schlieren"], default="Shadowgraph",
                    help="Schlieren uses the filter's default bench (knife edge, Cutoff 0.5)")
parser.add_argument("--view-axis", choices=["+X", "-X", "+Y", "-Y", "+Z", "-Z"], default="+Z",
                    help="direction of the light (negative ones as --view-axis=-Y: argparse "
                    "would take -Y for an option)")
parser.add_argument("--length-scale", type=float, default=1.0, help="metres per dataset unit")
parser.add_argument("--screen-distance", type=float, default=1.0,
                    help="metres from the volume's mid-plane to the focus plane")
parser.add_argument("--sensor", choices=["Irradiance", "Camera"], default="Irradiance",
                    help="Camera: write the camera's counts (16-bit PNGs, 8-bit for 8 bits)")
camera = parser.add_argument_group("camera (with --sensor Camera; the filter's properties)")
camera.add_argument("--bit-depth", type=int, default=12, help="BitDepth: 8, 10, 12, 14 or 16")
camera.add_argument("--full-well", type=float, default=20000.0,
                    help="FullWellCapacity, electrons")
camera.add_argument("--background-level", type=float, default=0.5,
                    help="BackgroundLevel: share of full scale for undisturbed light")
camera.add_argument("--gamma", type=float, default=1.0, help="Gamma of the count law")
camera.add_argument("--read-noise", type=float, default=0.0, help="ReadNoise, electrons RMS")
camera.add_argument("--no-shot-noise", action="store_true", help="ShotNoise off")
camera.add_argument("--noise-seed", type=int, default=0,
                    help="NoiseSeed of step 0; step i uses this + i")
camera.add_argument("--fill-factor", type=float, default=1.0, help="FillFactor, 0 .. 1")
parser.add_argument("files", nargs="+", metavar="FILE", help=".vti files of a series, or one .pvd")
args = parser.parse_args()

pm = servermanager.vtkProcessModule.GetProcessModule()
rank, ranks = pm.GetPartitionId(), pm.GetNumberOfLocalPartitions()
if ranks > 1 and not pm.GetSymmetricMPIMode():
    # Only rank 0 runs the script here; the others serve its proxies.
    sys.exit("render_time_series: under MPI every rank renders its own steps: add --symmetric, "
             "as in: mpiexec -n %d pvbatch --symmetric %s ..." % (ranks, sys.argv[0]))
for path in [args.plugin] + args.files:
    if not os.path.exists(path):
        sys.exit("render_time_series: no such file: %s" % path)
LoadPlugin(args.plugin, ns=globals())

reader = OpenDataFile(args.files if len(args.files) > 1 else args.files[0])
if reader is None:
    sys.exit("render_time_series: ParaView has no reader for %s" % args.files[0])
# The arrays the reader announces (name, status pairs), read without loading any data.
point_arrays = list(reader.GetProperty("PointArrayInfo"))[0::2]
cell_arrays = list(reader.GetProperty("CellArrayInfo"))[0::2]
if args.density in point_arrays:
    association = "POINTS"
elif args.density in cell_arrays:
    association = "CELLS"
else:
    sys.exit("render_time_series: no array '%s' in %s (point arrays: %s, cell arrays: %s)"
             % (args.density, args.files[0], point_arrays, cell_arrays))

img = SchlierenImage(Input=reader)
img.Density = [association, args.density]
img.Mode = args.mode
img.ViewAxis = args.view_axis
img.ImageResolution = args.resolution
img.LengthScale = args.length_scale
img.ScreenDistance = args.screen_distance
img.Sensor = args.sensor
if args.sensor == "Camera":
    img.BitDepth = args.bit_depth
    img.FullWellCapacity = args.full_well
    img.BackgroundLevel = args.background_level
    img.Gamma = args.gamma
    img.ReadNoise = args.read_noise
    img.ShotNoise = 0 if args.no_shot_noise else 1
    img.FillFactor = args.fill_factor
alg = img.GetClientSideObject()  # this rank's own vtkSchlierenImageFilter

times = [float(t) for t in reader.GetProperty("TimestepValues")]  # empty: no time information
steps = max(len(times), 1)
os.makedirs(args.output_dir, exist_ok=True)
names = [os.path.join(args.output_dir, "schlieren_%04d.png" % i) for i in range(steps)]
if rank == 0:
    # Written up front from what every rank knows: no rank waits for the others.
    with open(os.path.join(args.output_dir, "schlieren_steps.csv"), "w", newline="") as f:
        table = csv.writer(f)
        table.writerow(["step", "time", "file"])
        for i, name in enumerate(names):
            table.writerow([i, repr(times[i]) if times else "", os.path.basename(name)])


def write_png(film, name):
    """Irradiance to 8-bit grey by the fixed mapping, or the camera's counts as
    they are: columns along u, rows up v."""
    if args.sensor == "Camera":
        write_counts_png(name, film_uv(film, args.view_axis, "Counts"))
    else:
        write_grey_png(name, film_uv(film, args.view_axis), GREY_PER_IRRADIANCE)


for i in range(rank, steps, ranks):
    start = time.perf_counter()
    if args.sensor == "Camera":
        img.NoiseSeed = args.noise_seed + i  # pushed to this rank's own filter
    # Piece 0 of 1 on every rank: the filter renders piece 0 only.
    if times:
        alg.UpdateTimeStep(times[i], 0, 1, 0)
    else:
        alg.UpdatePiece(0, 1, 0)
    film = alg.GetOutputDataObject(0)
    if film.GetPointData().GetArray("Irradiance") is None:
        sys.exit("render_time_series: step %d: the filter produced no image (see the error above)"
                 % i)
    write_png(film, names[i])
    # The time the image was rendered at, as the pipeline stamped it.
    info = film.GetInformation()
    shown = info.Get(vtkDataObject.DATA_TIME_STEP()) if info.Has(vtkDataObject.DATA_TIME_STEP()) \
        else (times[i] if times else None)
    print("step %d/%d t=%s -> %s (%.1f s%s)"
          % (i, steps, "-" if shown is None else "%g" % shown, names[i],
             time.perf_counter() - start, ", rank %d" % rank if ranks > 1 else ""), flush=True)
