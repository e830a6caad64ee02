"""pvpython test of scripts/render_time_series.py and of the filter's time handling.

    pvpython TestTimeSeries.py <Schlieren.so> <work-dir> generate
    (ctest runs the script on 1 rank into work-dir/1rank, on 2 ranks into work-dir/2ranks)
    pvpython TestTimeSeries.py <Schlieren.so> <work-dir> compare

`generate` writes a 3-step series, series_0000.vti .. series_0002.vti (40^3
points over [-20, 20] mm, SI units, point array rho, TimeValue 0, 0.5, 1):
a Gaussian density bump that moves +6 mm along x per step. `compare` checks
the two runs' PNGs (three each, pixel-identical between the runs, frames
distinct and not flat, the bump's image moving by 6 mm in pixels) and that the
filter's output carries the series' times. Exits non-zero on failure.
"""

import glob
import os
import shutil
import sys

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkDoubleArray
from vtkmodules.vtkCommonDataModel import vtkDataObject
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

from density_image import density_image

plugin, work, mode = sys.argv[1], sys.argv[2], sys.argv[3]
N, HALF, SIGMA, STEP = 40, 20e-3, 4e-3, 6e-3  # points, half width, bump radius, move (m)
TIMES = [0.0, 0.5, 1.0]
WIDTH = 128  # the render steps' --resolution (ctest): pixels per side
volumes = [os.path.join(work, "series_%04d.vti" % i) for i in range(len(TIMES))]


def centre(step):
    """The bump's x centre at a step, m: -6, 0, +6 mm."""
    return (step - 1) * STEP


if mode == "generate":
    # A fresh folder: no frames of an earlier run can stand in for this one's.
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    h = 2 * HALF / (N - 1)
    x = -HALF + h * np.arange(N)
    zz, yy, xx = np.meshgrid(x, x, x, indexing="ij")  # x fastest, as VTK stores it
    for i, t in enumerate(TIMES):
        rho = 1.2 + np.exp(-((xx - centre(i))**2 + yy**2 + zz**2) / (2 * SIGMA**2))
        image = density_image(rho, h, (-HALF, -HALF, -HALF))
        # The XML readers take a step's time from its TimeValue field data.
        time_value = vtkDoubleArray()
        time_value.SetName("TimeValue")
        time_value.InsertNextValue(t)
        image.GetFieldData().AddArray(time_value)
        writer = vtkXMLImageDataWriter()
        writer.SetFileName(volumes[i])
        writer.SetInputData(image)
        writer.SetDataModeToBinary()  # inline binary: see TestSchlierenParallel.py
        writer.Write()
        del writer  # closes the file
        print("wrote %s (t=%g, bump at x=%g mm)" % (volumes[i], t, centre(i) * 1e3))
    sys.exit(0)

failures = []


def check(ok, what):
    print(("ok     " if ok else "FAILED ") + what)
    if not ok:
        failures.append(what)


def read_png(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput()
    nx, ny, _ = data.GetDimensions()
    return numpy_support.vtk_to_numpy(data.GetPointData().GetScalars()).reshape(ny, nx).copy()


# The frames of both runs.
expected = ["schlieren_%04d.png" % i for i in range(len(TIMES))]
frames = {}
for run in ["1rank", "2ranks"]:
    found = sorted(os.path.basename(p) for p in glob.glob(os.path.join(work, run, "*.png")))
    check(found == expected, "%s: frames %s" % (run, found))
    frames[run] = [read_png(os.path.join(work, run, name)) for name in expected
                   if name in found]
    with open(os.path.join(work, run, "schlieren_steps.csv")) as f:
        rows = [line.strip().split(",") for line in f][1:]
    check([float(r[1]) for r in rows] == TIMES, "%s: schlieren_steps.csv lists times %s"
          % (run, [r[1] for r in rows]))

one, two = frames["1rank"], frames["2ranks"]
if len(one) == len(two) == len(TIMES):
    same_bytes = all(open(os.path.join(work, "1rank", n), "rb").read()
                     == open(os.path.join(work, "2ranks", n), "rb").read() for n in expected)
    same_pixels = all(a.shape == b.shape and np.array_equal(a, b) for a, b in zip(one, two))
    check(same_pixels, "the 2-rank frames equal the 1-rank frames pixel for pixel (bytes: %s)"
          % ("identical" if same_bytes else "differ"))

    # Undisturbed light is grey 128; |grey - 128| weighs the bump's image.
    pixel = 2 * HALF / WIDTH  # m per pixel: the film spans the volume's x and y
    yy, xx = np.mgrid[0:WIDTH, 0:WIDTH]
    centroids = []
    for i, frame in enumerate(one):
        check(frame.shape == (WIDTH, WIDTH), "frame %d: %s pixels" % (i, frame.shape))
        weight = np.abs(frame.astype(np.float64) - 128.0)
        disturbed = np.count_nonzero(weight)
        check(frame.min() < 128 < frame.max() and disturbed > 0.05 * frame.size,
              "frame %d is not flat: grey %d .. %d, %d pixels off 128"
              % (i, frame.min(), frame.max(), disturbed))
        if frame.shape == (WIDTH, WIDTH) and disturbed:
            centroids.append(((weight * xx).sum() / weight.sum(),
                              (weight * yy).sum() / weight.sum()))
    for i in range(len(one)):
        for j in range(i + 1, len(one)):
            check(not np.array_equal(one[i], one[j]), "frames %d and %d differ" % (i, j))
    if len(centroids) == len(TIMES):
        for i, (cx, cy) in enumerate(centroids):
            # Pixel k's centre lies at -HALF + (k + 1/2) pixel.
            want = (centre(i) + HALF) / pixel - 0.5
            check(abs(cx - want) < 0.5 and abs(cy - (WIDTH - 1) / 2) < 0.5,
                  "frame %d: the bump's image centred at (%.2f, %.2f) px, expected (%.2f, %.2f)"
                  % (i, cx, cy, want, (WIDTH - 1) / 2))
        moves = np.diff([c[0] for c in centroids])
        check(np.all(np.abs(moves - STEP / pixel) < 0.5),
              "the image moves %s px per step, expected %.2f" % (np.round(moves, 2), STEP / pixel))

# The filter passes the series' time through: TIME_STEPS on its outputs'
# information, DATA_TIME_STEP on each output data object.
from paraview.simple import *  # noqa: E402,F401,F403 (the ParaView scripting API)
LoadPlugin(plugin, ns=globals())
img = SchlierenImage(Input=OpenDataFile(volumes))
img.Density = ["POINTS", "rho"]
img.ImageResolution = [16, 16]
alg = img.GetClientSideObject()
alg.UpdateInformation()
for port in range(2):
    info = alg.GetOutputInformation(port)
    steps = list(info.Get(SDDP.TIME_STEPS())) if info.Has(SDDP.TIME_STEPS()) else None
    check(steps == TIMES, "output %d: TIME_STEPS %s" % (port, steps))
for t in TIMES:
    alg.UpdateTimeStep(t)
    for port in range(2):
        data = alg.GetOutputDataObject(port)
        info = data.GetInformation()
        stamp = info.Get(vtkDataObject.DATA_TIME_STEP()) if info.Has(
            vtkDataObject.DATA_TIME_STEP()) else None
        check(stamp == t and data.GetNumberOfPoints() == 16 * 16,
              "t=%g: output %d has DATA_TIME_STEP %s, %d points" % (
                  t, port, stamp, data.GetNumberOfPoints()))

# The camera run (--sensor Camera --read-noise 3 --noise-seed 5, 2 ranks): each
# frame is 16-bit counts equal to the filter's own for that step, seed 5 + i.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "scripts"))
from grey_png import film_uv  # noqa: E402 (the script's own helper)

found = sorted(os.path.basename(p) for p in glob.glob(os.path.join(work, "camera", "*.png")))
check(found == expected, "camera: frames %s" % found)
cam = SchlierenImage(Input=OpenDataFile(volumes))
cam.Density = ["POINTS", "rho"]
cam.Mode = "Shadowgraph"  # the script's default
cam.ImageResolution = [WIDTH, WIDTH]
cam.ScreenDistance = 1.0
cam.Sensor = "Camera"
cam.ReadNoise = 3.0
cam_alg = cam.GetClientSideObject()
for i, name in enumerate(expected):
    if name not in found:
        continue
    frame = read_png(os.path.join(work, "camera", name))
    cam.NoiseSeed = 5 + i
    cam_alg.UpdateTimeStep(TIMES[i])
    own = film_uv(cam_alg.GetOutputDataObject(0), "+Z", "Counts")  # rows up v, as read_png
    check(frame.dtype == np.uint16 and frame.shape == (WIDTH, WIDTH),
          "camera frame %d: 16-bit, %s pixels" % (i, frame.shape))
    check(np.array_equal(frame, own), "camera frame %d equals the filter's counts for seed %d"
          % (i, 5 + i))
    corner = frame[:16, :16].astype(np.float64)  # undisturbed light: 2047.5 +- 20.5
    check(abs(corner.mean() - 2047.5) < 7 and 250 < corner.var() < 600,
          "camera frame %d: undisturbed counts mean %.1f, variance %.0f (Poisson and read "
          "noise: 420)" % (i, corner.mean(), corner.var()))
if len(found) == len(expected):
    first = read_png(os.path.join(work, "camera", expected[0]))
    second = read_png(os.path.join(work, "camera", expected[1]))
    check(not np.array_equal(first[:16, :16], second[:16, :16]),
          "camera frames 0 and 1 carry their own noise")

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
