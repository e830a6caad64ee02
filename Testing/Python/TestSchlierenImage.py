"""pvpython test of the Schlieren plugin: load it by path, feed it a NumPy-made
Gaussian density bump, set every property from Python and check numbers: the
shadowgraph's thin-lens law (Custom numerics and the default Standard preset)
and a knife-edge schlieren image with both source models.

    pvpython --force-offscreen-rendering TestSchlierenImage.py <Schlieren.so>

Exits non-zero on failure.
"""

import math
import sys
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData

failures = []


def check(ok, what):
    print(("ok     " if ok else "FAILED ") + what)
    if not ok:
        failures.append(what)


LoadPlugin(sys.argv[1], ns=globals())

# rho = rho0 + D exp(-r^2 / (2 s^2)) on 64^3 points over [-20, 20] mm, SI units.
RHO0, D, S, K, L = 1.2, 2.0, 5e-3, 2.3e-4, 1.0
N, HALF = 64, 20e-3
h = 2 * HALF / (N - 1)
x = -HALF + h * np.arange(N)
zz, yy, xx = np.meshgrid(x, x, x, indexing="ij")  # x fastest in memory, as VTK stores it
rho = RHO0 + D * np.exp(-(xx**2 + yy**2 + zz**2) / (2 * S * S))

image = vtkImageData()
image.SetDimensions(N, N, N)
image.SetSpacing(h, h, h)
image.SetOrigin(-HALF, -HALF, -HALF)
array = numpy_support.numpy_to_vtk(rho.ravel(), deep=True)
array.SetName("rho")
image.GetPointData().AddArray(array)

source = PVTrivialProducer()
source.GetClientSideObject().SetOutput(image)

img = SchlierenImage(Input=source)
# The defaults, as the XML gives them to Python.
defaults = {"MassFractions": [], "GladstoneDaleCoefficient": 0.0, "Wavelength": 532e-9,
            "Mode": "Schlieren", "ViewAxis": "+Z", "ImageResolution": [0, 0],
            "ScreenDistance": 0.0, "LengthScale": 1.0, "BeamSubdivision": 2, "StepSize": 1.0, "StepTolerance": 1e-7,
            "Integrator": "Taylor RK4", "BFEC": 0, "Sampling": "Box",
            "Gradient": "Spline Derivative", "Accuracy": "Standard", "FocalLength": 1.0,
            "CutoffShape": "Knife Edge", "KnifeEdgeAngle": 0.0, "Cutoff": 0.5,
            "StopDiameter": 2e-3, "StopInnerDiameter": 1.5e-3, "SourceShape": "Slit",
            "SourceSize": 1e-3, "SourceModel": "Analytic", "SourceSamples": 256,
            "LensModel": "Ideal", "LensDistance": 0.0, "LensRadius1": 0.0, "LensRadius2": 0.0,
            "LensThickness": 0.01, "GlassIndex": 1.5, "LensAperture": 0.0,
            "DensitySource": "Density Array", "GasConstant": 287.05, "BackgroundPressure": 0.0,
            "SpeciesCoefficients": "", "Upsampling": 1, "ImageWindow": [0.0, 0.0, 0.0, 0.0],
            "FilmPlane": "Focus Plane", "Sensor": "Irradiance", "BitDepth": "12",
            "FullWellCapacity": 20000.0, "BackgroundLevel": 0.5, "Gamma": 1.0, "ReadNoise": 0.0,
            "ShotNoise": 1, "NoiseSeed": 0, "FillFactor": 1.0}
for name, value in defaults.items():
    got = img.GetPropertyValue(name)
    got = list(got) if name in ("MassFractions", "ImageResolution", "ImageWindow") else got
    check(got == value, "default %s = %r (got %r)" % (name, value, got))
img.Density = ["POINTS", "rho"]
img.Mode = "Shadowgraph"
img.ViewAxis = "+Z"
img.ImageResolution = [101, 101]  # odd: a pixel centre on the axis
img.ScreenDistance = L
img.GladstoneDaleCoefficient = K
img.Wavelength = 532e-9
img.LengthScale = 1.0
img.MassFractions = []
# The numerics as set below, not a preset's.
img.Accuracy = "Custom"
img.BeamSubdivision = 2
img.StepSize = 0.5
img.Integrator = "Taylor RK4"
img.BFEC = 0
img.Sampling = "Box"
img.Gradient = "Spline Derivative"
img.UpdatePipeline()


def film_of(proxy, port=0):
    data = servermanager.Fetch(proxy, idx=port)
    return data


def irradiance(data):
    values = numpy_support.vtk_to_numpy(data.GetPointData().GetArray("Irradiance"))
    dims = data.GetDimensions()
    return values.reshape(dims[1], dims[0])  # [v, u] for a +Z view


n_inf = 1 + K * RHO0
phi0 = K * D * math.sqrt(2 * math.pi) * S / n_inf
expected = 1 / (1 - L * phi0 / S**2) ** 2


def check_film(data, label, tolerance):
    check(data.GetDimensions() == (101, 101, 1), label + ": 101 x 101 x 1 film")
    e = irradiance(data)
    centre = e[50, 50]
    error = centre / expected - 1
    print("%s: centre irradiance %.5f, thin-lens law %.5f, relative error %+.4f"
          % (label, centre, expected, error))
    check(abs(error) < tolerance, "%s: centre irradiance within %g" % (label, tolerance))
    du, dv = data.GetSpacing()[0], data.GetSpacing()[1]
    u = data.GetOrigin()[0] + du * np.arange(101)
    v = data.GetOrigin()[1] + dv * np.arange(101)
    r = np.hypot(*np.meshgrid(u, v))
    far = e[r > 3.5 * S].mean()
    power = e.sum() * du * dv / (2 * HALF) ** 2  # light in over light out of the window
    print("%s: far-field mean %.5f, film power / window power %.6f" % (label, far, power))
    check(abs(far - 1) < 0.01, label + ": far-field mean within 1% of 1")
    check(abs(power - 1) < 2e-3, label + ": power within 0.2%")
    return e


film = film_of(img)
check(abs(film.GetOrigin()[2] - L) < 1e-12, "focus plane at z = L")
baseline = check_film(film, "defaults", 0.01)

smap = film_of(img, 1)
pd = smap.GetPointData()
check(pd.GetArray("Deflection") is not None and
      pd.GetArray("Deflection").GetNumberOfComponents() == 2, "source map: Deflection (2)")
check(pd.GetArray("OpticalPathDifference") is not None, "source map: OpticalPathDifference")
opd = numpy_support.vtk_to_numpy(pd.GetArray("OpticalPathDifference")).reshape(101, 101)
print("axis OPD %.4e m, expected %.4e m" % (opd[50, 50], n_inf * phi0))
check(abs(opd[50, 50] / (n_inf * phi0) - 1) < 0.01, "source map: axis OPD within 1%")


def set_numerics(integrator, bfec, gradient, sampling, subdivision, step):
    """The Custom numerics, in the order the panel lists them."""
    img.Integrator = integrator
    img.BFEC = bfec
    img.Gradient = gradient
    img.Sampling = sampling
    img.BeamSubdivision = subdivision
    img.BeamRefinement = "Uniform"
    img.StepSize = step
    img.StepTolerance = 0.0  # fixed steps (BFEC needs them)


# The other numerics, set from Python, reach the same law.
set_numerics("Euler RK4", 1, "Finite Difference", "Impulse", 3, 0.25)
img.UpdatePipeline()
check_film(film_of(img), "Euler RK4 + BFEC, finite differences, impulse", 0.02)

img.Gradient = "Spectral"
img.Upsampling = 2
img.UpdatePipeline()
check_film(film_of(img), "Euler RK4 + BFEC, spectral gradient, upsampling 2, impulse", 0.02)
img.Upsampling = 1

set_numerics("Taylor RK4", 0, "Spline Derivative", "Box", 2, 0.5)

# The default preset reaches the same law.
img.Accuracy = "Standard"
img.UpdatePipeline()
check_film(film_of(img), "Standard accuracy", 0.01)
img.Accuracy = "Custom"

# The same volume in millimetres, through Length Scale.
mm = vtkImageData()
mm.DeepCopy(image)
mm.SetSpacing(h * 1e3, h * 1e3, h * 1e3)
mm.SetOrigin(-HALF * 1e3, -HALF * 1e3, -HALF * 1e3)
source.GetClientSideObject().SetOutput(mm)
source.MarkModified(source)
img.LengthScale = 1e-3
img.UpdatePipeline()
film_mm = film_of(img)
check(abs(film_mm.GetSpacing()[0] - 40.0 / 101) < 1e-9,
      "millimetres: pixel size 40/101 mm (got %g)" % film_mm.GetSpacing()[0])
difference = float(np.max(np.abs(irradiance(film_mm) - baseline)))
print("millimetres: largest difference from the image in metres %.3g" % difference)
# Round-off in the scaled coordinates may give the beam mesh one column more or
# less, so the two agree to the mesh's discretisation error, not to round-off.
check(difference < 2e-3, "millimetres: the same image as in metres (within 2e-3)")

# Schlieren: a knife edge along the image u axis (angle 0) blocking 37.5 % of
# a 2 mm slit image, f2 = 1 m; the camera focused on the mid-plane. The bump is
# a converging lens: it sends light at +v towards -v, which the edge (blocking
# from -v) stops, so +v darkens and -v brightens; far from it the background
# is 1 - Cutoff. Draft accuracy: the sampled source traces its 64 directions
# one after the other. Its undisturbed background is a whole number of
# directions out of 64, so the Cutoff is one: 24/64.
source.GetClientSideObject().SetOutput(image)
source.MarkModified(source)
img.LengthScale = 1.0
img.Mode = "Schlieren"
img.ScreenDistance = 0.0
img.ImageResolution = [64, 64]
img.Accuracy = "Draft"
img.FocalLength = 1.0
img.CutoffShape = "Knife Edge"
img.KnifeEdgeAngle = 0.0
img.Cutoff = 0.375
img.SourceShape = "Slit"
img.SourceSize = 2e-3
schlieren = {}
for model in ("Analytic", "Sampled"):
    img.SourceModel = model
    start = time.perf_counter()
    img.UpdatePipeline()
    seconds = time.perf_counter() - start
    data = film_of(img)
    check(data.GetDimensions() == (64, 64, 1), model + ": 64 x 64 x 1 film")
    e = irradiance(data)
    du, dv = data.GetSpacing()[0], data.GetSpacing()[1]
    u = data.GetOrigin()[0] + du * np.arange(64)
    v = data.GetOrigin()[1] + dv * np.arange(64)
    uu, vv = np.meshgrid(u, v)
    r = np.hypot(uu, vv)
    corner = e[r > 5 * S]  # deflection below 1e-7 rad there
    c_up = e[np.argmin(abs(v - S)), np.argmin(abs(u))] / 0.625 - 1
    c_down = e[np.argmin(abs(v + S)), np.argmin(abs(u))] / 0.625 - 1
    print("%s source: %.2f s; background %.6f .. %.6f over %d pixels (1 - Cutoff = 0.625); "
          "contrast at v = +s %.4f, at v = -s %.4f" % (model, seconds, corner.min(), corner.max(),
                                                      corner.size, c_up, c_down))
    check(corner.size > 50 and abs(corner - 0.625).max() < 1e-4,
          model + ": background 1 - Cutoff within 1e-4")
    check(c_up < -0.2 and c_down > 0.2, model + ": +v darker, -v brighter")
    schlieren[model] = e
difference = np.abs(schlieren["Sampled"] - schlieren["Analytic"])
rms = float(np.sqrt(np.mean(difference**2)))
print("sampled (64 directions) against analytic source: largest difference %.3g, RMS %.3g "
      "(background 0.625)" % (difference.max(), rms))
# The sampled model's error falls as 1 / directions (here: 6.1e-3 largest,
# 1.8e-3 RMS with 64; 1.5e-3 and 4.3e-4 with 256).
check(difference.max() < 0.01 and rms < 3e-3,
      "the two source models agree (largest difference 0.01, RMS 3e-3)")
img.SourceModel = "Analytic"
img.Mode = "Shadowgraph"
img.ImageResolution = [101, 101]
img.ScreenDistance = L

# Shown as a slice by default, in a film view of its own, as Grey8 in grey
# over 0 .. 255 (GreyRange 0 .. 2: undisturbed light at mid-grey) in a colour
# map of its own, facing the camera.
rep = Show(img)
check(rep.Representation == "Slice", "default representation is Slice (got %s)"
      % rep.Representation)
film_view = GetActiveView()
check(film_view.GetXMLName() == "SchlierenFilmView", "shown in a Schlieren Film view (got %s)"
      % film_view.GetXMLName())
lut = rep.LookupTable
check(rep.UseSeparateColorMap == 1 and lut is not None and rep.ColorArrayName[1] == "Grey8"
      and list(lut.RGBPoints) == [0.0, 0.0, 0.0, 0.0, 255.0, 1.0, 1.0, 1.0]
      and lut.AutomaticRescaleRangeMode == "Never",
      "the film's own colour map: Grey8 in Grayscale over 0 .. 255, kept (got %s, %s)"
      % (list(rep.ColorArrayName), list(lut.RGBPoints) if lut else None))


def grey_range(proxy):
    field = servermanager.Fetch(proxy).GetFieldData().GetArray("GreyRange")
    return [field.GetValue(0), field.GetValue(1)]


check(grey_range(img) == [0.0, 2.0], "the shadowgraph's GreyRange: 0 .. 2")
film_view.UpdatePropertyInformation()
direction = np.subtract(film_view.CameraPosition, film_view.CameraFocalPoint)
check(abs(direction[0]) < 1e-9 and abs(direction[1]) < 1e-9 and direction[2] > 0
      and list(film_view.CameraViewUp) == [0.0, 1.0, 0.0],
      "the camera looks down on the +Z film, v up (from %s, up %s)"
      % (list(direction), list(film_view.CameraViewUp)))
# A knife edge's film: GreyRange 0 .. 2 (1 - Cutoff), shown as Grey8 over
# 0 .. 255; the camera's: Counts over their full scale.
for mode, sensor, top, shown in (("Schlieren", "Irradiance", 2 * (1 - 0.375), 255),
                                 ("Shadowgraph", "Camera", 4095, 4095)):
    other = SchlierenImage(Input=source)
    other.Density = ["POINTS", "rho"]
    other.ImageResolution = [32, 32]
    other.Mode = mode
    other.Cutoff = 0.375
    other.Sensor = sensor
    other_rep = Show(other, film_view)
    points = list(other_rep.LookupTable.RGBPoints)
    check(abs(points[4] - shown) < 1e-12 and points[:4] == [0.0, 0.0, 0.0, 0.0]
          and abs(grey_range(other)[1] - top) < 1e-12,
          "%s, %s: GreyRange 0 .. %g, grey over 0 .. %g (got %s)"
          % (mode, sensor, top, shown, points))
    Delete(other)

# The camera's counts through ParaView's own writers, 16-bit PNG and TIFF, in
# the x-y plane (here from a +Y view), and back.
from vtkmodules.vtkIOImage import vtkPNGReader, vtkTIFFReader  # noqa: E402
import os  # noqa: E402
import tempfile  # noqa: E402

img.ViewAxis = "+Y"
img.ImageResolution = [48, 40]
img.Sensor = "Camera"
img.BitDepth = 16
img.ReadNoise = 4.0
img.FilmPlane = "XY Plane"
img.UpdatePipeline()
camera_film = film_of(img)
counts = numpy_support.vtk_to_numpy(camera_film.GetPointData().GetArray("Counts"))
check(camera_film.GetDimensions() == (48, 40, 1) and counts.dtype == np.uint16,
      "camera film: 48 x 40 x 1, unsigned short Counts")
folder = tempfile.mkdtemp()
for extension, reader_type in (("png", vtkPNGReader), ("tiff", vtkTIFFReader)):
    path = os.path.join(folder, "counts." + extension)
    SaveData(path, proxy=img)
    reader = reader_type()
    reader.SetFileName(path)
    if extension == "tiff":
        reader.SetOrientationType(4)  # rows from the bottom, as VTK stores them
    reader.Update()
    back = reader.GetOutput()
    values = numpy_support.vtk_to_numpy(back.GetPointData().GetScalars())
    check(back.GetDimensions() == (48, 40, 1) and values.dtype == np.uint16
          and np.array_equal(values.ravel(), counts.ravel()),
          "%s through SaveData: 16-bit, the counts exactly (%d .. %d)"
          % (extension.upper(), counts.min(), counts.max()))
img.Sensor = "Irradiance"
img.FilmPlane = "Focus Plane"
img.ViewAxis = "+Z"
img.ImageResolution = [101, 101]

# A bad input reports an error and leaves the output empty.
bad = vtkImageData()
bad.DeepCopy(image)
bad_rho = bad.GetPointData().GetArray("rho")
bad_rho.SetTuple1(5, -1.0)
source.GetClientSideObject().SetOutput(bad)
source.MarkModified(source)
img.LengthScale = 1.0
print("(an error message about a negative density is expected next)")
img.UpdatePipeline()
check(film_of(img).GetNumberOfPoints() == 0, "negative density: empty output")

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
