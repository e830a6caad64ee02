"""pvpython test of what a new user meets first, through paraview.simple as the
GUI drives it: the demo volume's film at every default shows the flow (a
contrast floor); square pixels by default, on image data and on an
unstructured grid, whose film is announced where it lies; an error then a fix
renders a new film, on image data and on an unstructured grid; Density, Pressure and
Temperature default to the arrays named like them on an OpenFOAM-like set of
arrays (p first), and an input without a density-like array is an error; the
film saves as PNG and TIFF from Save Data with the default sensor (Grey8).

    pvpython --force-offscreen-rendering TestFirstSight.py <Schlieren.so> <demo_volume.vti>

Exits non-zero on failure.
"""

import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline

failures = []


def check(ok, what):
    print(("ok     " if ok else "FAILED ") + what)
    if not ok:
        failures.append(what)


LoadPlugin(sys.argv[1], ns=globals())
DEMO = sys.argv[2]


def watch_errors(proxy):
    """The filter's error messages, as a list that fills while it runs."""
    errors = []

    @calldata_type(VTK_STRING)
    def on_error(caller, event, message):
        errors.append(message.strip().split("\n")[-1])

    proxy.GetClientSideObject().AddObserver("ErrorEvent", on_error)
    return errors


def film_points(proxy):
    return proxy.GetDataInformation().GetNumberOfPoints()


# --- An error, then the fix: the next update renders a new film -------------
reader = XMLImageDataReader(FileName=[DEMO])
reader.UpdatePipeline()
img = SchlierenImage(Input=reader)
img.ImageResolution = [48, 48]
errors = watch_errors(img)
img.UpdatePipeline()
check(film_points(img) == 48 * 48 and not errors, "the demo volume renders at first")
img.Wavelength = 1.0  # out of range
print("(an error message about Wavelength is expected next)")
img.UpdatePipeline()
check(film_points(img) == 0, "Wavelength 1: the film is empty")
check(len(errors) == 1 and "Wavelength" in errors[0],
      "Wavelength 1: one error, naming Wavelength (got %d)" % len(errors))
img.Wavelength = 532e-9
img.ImageResolution = [40, 40]
img.UpdatePipeline()
check(film_points(img) == 40 * 40, "fixed: a new 40 x 40 film (%d points)" % film_points(img))
check(len(errors) == 1, "fixed: no further error")
Delete(img)

# --- The first Apply: every default, the demo volume ------------------------
first = SchlierenImage(Input=reader)
first.UpdatePipeline()
film = servermanager.Fetch(first)
grey = numpy_support.vtk_to_numpy(film.GetPointData().GetArray("Grey8")).astype(float)
levels = len(np.unique(grey))
print("first Apply: %s, %s pixels, Grey8 standard deviation %.1f levels, %d distinct levels"
      % (first.Mode, film.GetDimensions(), grey.std(), levels))
# Measured: 32.0 levels, 256 distinct (a shadowgraph at ScreenDistance 0, the
# earlier default: 0.5 levels, 5 distinct).
check(grey.std() > 16 and levels > 128,
      "first Apply: the film shows the flow (Grey8 spread above 16 levels, over 128 levels)")
Delete(first)


# --- Square pixels by default --------------------------------------------------
def slab(nx, ny, nz):
    """A 3:1 (x:y) volume of air with a density bump, as image data."""
    image = vtkImageData()
    image.SetDimensions(nx, ny, nz)
    image.SetSpacing(1e-3, 1e-3, 1e-3)
    zz, yy, xx = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    rho = 1.2 + 0.5 * np.exp(-((xx - nx / 2) ** 2 + (yy - ny / 2) ** 2) / 8.0)
    array = numpy_support.numpy_to_vtk(rho.ravel(), deep=True)
    array.SetName("rho")
    image.GetPointData().AddArray(array)
    source = PVTrivialProducer()
    source.GetClientSideObject().SetOutput(image)
    source.UpdatePipeline()
    return source


def placed(proxy):
    """The film's dimensions, pixel spacing, and the whole extent announced for it."""
    alg = proxy.GetClientSideObject()
    data = alg.GetOutputDataObject(0)
    whole = alg.GetOutputInformation(0).Get(vtkStreamingDemandDrivenPipeline.WHOLE_EXTENT())
    return data.GetDimensions(), data.GetSpacing(), tuple(whole), tuple(data.GetExtent())


wide = slab(61, 21, 5)  # 60 x 20 mm across the +Z view
square = SchlierenImage(Input=wide)
square.UpdatePipeline()
dims, spacing, whole, extent = placed(square)
check(dims[:2] == (512, 171) and abs(spacing[0] / spacing[1] - 1) < 0.01,
      "0 0 on a 3:1 window: 512 x 171 pixels, square to 1%% (%s, spacing %.4g x %.4g mm)"
      % (dims, spacing[0] * 1e3, spacing[1] * 1e3))
square.ImageResolution = [0, 40]
square.UpdatePipeline()
dims = placed(square)[0]
check(dims[:2] == (120, 40), "0 40: u follows from v, 120 x 40 pixels (%s)" % (dims,))
square.ImageResolution = [0, 0]
square.ImageWindow = [0.0, 0.0, 0.02, 0.01]  # 2:1
square.UpdatePipeline()
dims = placed(square)[0]
check(dims[:2] == (512, 256), "0 0 on a 2:1 Image Window: 512 x 256 pixels (%s)" % (dims,))
Delete(square)

# An unstructured grid's bounds are known only once it is read: the film is
# announced where it was placed, so that what follows asks for what exists,
# and a second update does not render again.
cells = Tetrahedralize(Input=wide)
loose = SchlierenImage(Input=cells)
loose.ImageResolution = [0, 0]
loose.UpdatePipeline()
dims, spacing, whole, extent = placed(loose)
check(dims[:2] == (512, 171) and whole == extent,
      "unstructured 3:1: 512 x 171 pixels, announced as they lie (whole %s, extent %s)"
      % (whole, extent))
stamp = loose.GetClientSideObject().GetOutputDataObject(0).GetMTime()
loose.UpdatePipeline()
below = Calculator(Input=loose, Function="Irradiance")
below.UpdatePipeline()
check(loose.GetClientSideObject().GetOutputDataObject(0).GetMTime() == stamp
      and below.GetDataInformation().GetNumberOfPoints() == 512 * 171,
      "unstructured: updated again and read downstream without a new render")

# Sized once: a grid already read renders once however often it is updated
# (bounds whose square pixel count rounds at a half once re-rendered on every
# update), and a time series whose bounds move is sized again once, not at
# every step.
from vtkmodules.vtkCommonDataModel import vtkRectilinearGrid  # noqa: E402
from vtkmodules.util.vtkAlgorithm import VTKPythonAlgorithmBase  # noqa: E402


def renders_of(proxy):
    """A counter of the filter's renders (its StartEvents)."""
    count = [0]

    def on_start(caller, event):
        count[0] += 1

    proxy.GetClientSideObject().AddObserver("StartEvent", on_start)
    return count


def rectilinear(x1, y1, nx=33, ny=9, nz=5):
    grid = vtkRectilinearGrid()
    grid.SetDimensions(nx, ny, nz)
    for axis, (lo, hi, n) in enumerate(((-0.02, x1, nx), (-0.02, y1, ny), (0.0, 0.1, nz))):
        c = numpy_support.numpy_to_vtk(np.linspace(lo, hi, n), deep=True)
        (grid.SetXCoordinates, grid.SetYCoordinates, grid.SetZCoordinates)[axis](c)
    xx = np.tile(np.linspace(-0.02, x1, nx), ny * nz)
    rho = numpy_support.numpy_to_vtk(1.2 + 0.3 * np.exp(-((xx - 0.5 * x1) / 0.05) ** 2),
                                     deep=True)
    rho.SetName("rho")
    grid.GetPointData().AddArray(rho)
    return grid


held = PVTrivialProducer()
held.GetClientSideObject().SetOutput(rectilinear(1.004, 0.121))
held.UpdatePipeline()
once = SchlierenImage(Input=held)
count = renders_of(once)
once.UpdatePipeline()
first = count[0]
for _ in range(3):
    once.UpdatePipeline()
    once.GetClientSideObject().Update(0)
check(count[0] == first and placed(once)[0][:2] == (512, 71),
      "a grid already read: %d render(s), none more after 3 updates (%d); %s pixels"
      % (first, count[0], placed(once)[0][:2]))
Delete(once)
Delete(held)


class MovingBounds(VTKPythonAlgorithmBase):
    """A rectilinear grid 0.1 (1 + t) long at times 0 .. 3."""

    def __init__(self):
        VTKPythonAlgorithmBase.__init__(self, nInputPorts=0, nOutputPorts=1,
                                        outputType="vtkRectilinearGrid")

    def RequestInformation(self, request, inInfo, outInfo):
        info = outInfo.GetInformationObject(0)
        info.Set(vtkStreamingDemandDrivenPipeline.TIME_STEPS(), [0.0, 1.0, 2.0, 3.0], 4)
        info.Set(vtkStreamingDemandDrivenPipeline.TIME_RANGE(), [0.0, 3.0], 2)
        return 1

    def RequestData(self, request, inInfo, outInfo):
        info = outInfo.GetInformationObject(0)
        t = info.Get(vtkStreamingDemandDrivenPipeline.UPDATE_TIME_STEP()) if info.Has(
            vtkStreamingDemandDrivenPipeline.UPDATE_TIME_STEP()) else 0.0
        vtkRectilinearGrid.GetData(outInfo).ShallowCopy(
            rectilinear(0.1 * (1 + t) - 0.02, 0.08, nx=17, ny=9))
        return 1


moving = MovingBounds()
stand_in = PVTrivialProducer()
stand_in.GetClientSideObject().SetOutput(rectilinear(0.08, 0.08, nx=17, ny=9))
series = SchlierenImage(Input=stand_in)
algorithm = series.GetClientSideObject()  # the filter, on a time-aware VTK source
algorithm.SetInputConnection(moving.GetOutputPort())
algorithm.SetInputArrayToProcess(0, 0, 0, 0, "rho")
starts = renders_of(series)
sizes = []
for t in (0.0, 1.0, 2.0, 3.0):
    algorithm.UpdateTimeStep(t)
    algorithm.Update(1)  # the map too, as UpdatePipeline asks for both
    sizes.append(algorithm.GetOutputDataObject(0).GetDimensions()[:2])
print("moving bounds: films %s in %d renders" % (sizes, starts[0]))
check(starts[0] <= 5, "moving bounds: %d renders for 4 steps (at most one more, to size the "
      "film again)" % starts[0])
Delete(series)
Delete(stand_in)

# An error, then the fix, on the unstructured grid: one error, then a film.
errors = watch_errors(loose)
loose.Wavelength = 1.0
print("(an error message about Wavelength is expected next)")
loose.UpdatePipeline()
check(film_points(loose) == 0 and len(errors) == 1,
      "unstructured, Wavelength 1: an empty film and one error (got %d)" % len(errors))
loose.Wavelength = 532e-9
loose.UpdatePipeline()
check(film_points(loose) == 512 * 171 and len(errors) == 1,
      "unstructured, fixed: a new film, no further error")
Delete(below)
Delete(loose)
Delete(cells)

# --- Arrays by name on an OpenFOAM-like set ----------------------------------
N = 24
HALF = 20e-3
h = 2 * HALF / (N - 1)
x = -HALF + h * np.arange(N)
zz, yy, xx = np.meshgrid(x, x, x, indexing="ij")
bump = 1.2 + 2.0 * np.exp(-(xx**2 + yy**2 + zz**2) / (2 * 5e-3**2))


def openfoam_like(with_rho):
    image = vtkImageData()
    image.SetDimensions(N, N, N)
    image.SetSpacing(h, h, h)
    image.SetOrigin(-HALF, -HALF, -HALF)
    arrays = [("p", np.full(bump.size, 101325.0)), ("T", 101325.0 / (287.05 * bump.ravel())),
              ("U", np.zeros((bump.size, 3)))]
    if with_rho:
        arrays.append(("rho", bump.ravel()))
    arrays.append(("alphat", np.zeros(bump.size)))
    for name, values in arrays:
        array = numpy_support.numpy_to_vtk(values, deep=True)
        array.SetName(name)
        image.GetPointData().AddArray(array)
    source = PVTrivialProducer()
    source.GetClientSideObject().SetOutput(image)
    source.UpdatePipeline()
    return source


def irradiance(proxy):
    data = servermanager.Fetch(proxy)
    return numpy_support.vtk_to_numpy(data.GetPointData().GetArray("Irradiance"))


source = openfoam_like(with_rho=True)
auto = SchlierenImage(Input=source)
auto.ImageResolution = [32, 32]
auto.ScreenDistance = 1.0
print("defaults: Density %s, Pressure %s, Temperature %s"
      % (list(auto.Density), list(auto.Pressure), list(auto.Temperature)))
check(list(auto.Density)[-1] == "Automatic", "Density defaults to Automatic, not the first array")
errors = watch_errors(auto)
auto.UpdatePipeline()
chosen = SchlierenImage(Input=source)
chosen.ImageResolution = [32, 32]
chosen.ScreenDistance = 1.0
chosen.Density = ["POINTS", "rho"]
chosen.UpdatePipeline()
picked = irradiance(auto)
check(not errors and np.array_equal(picked, irradiance(chosen)),
      "Automatic renders rho's film (spread %.4f)" % picked.std())
auto.DensitySource = "Ideal Gas"
auto.UpdatePipeline()
# T = p / (R rho): the ideal gas by name gives rho's film again, to round-off.
check(not errors and np.abs(irradiance(auto) - picked).max() < 1e-4,
      "Ideal Gas by name: p and T give rho's film")
Delete(chosen)
Delete(auto)

bare = SchlierenImage(Input=openfoam_like(with_rho=False))
bare.ImageResolution = [32, 32]
errors = watch_errors(bare)
print("(an error message about the missing density array is expected next)")
bare.UpdatePipeline()
check(film_points(bare) == 0 and len(errors) == 1 and "p, T, U, alphat" in errors[0]
      and "named like a density" in errors[0],
      "no density-like array: an error listing the arrays, an empty film")

# --- Save Data as PNG and TIFF with the default sensor ------------------------
import os  # noqa: E402
import tempfile  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGReader, vtkTIFFReader  # noqa: E402

saved = SchlierenImage(Input=reader)
saved.ImageResolution = [40, 30]
saved.FilmPlane = "XY Plane"  # flat in z, as image writers want it
saved.UpdatePipeline()
film = servermanager.Fetch(saved)
grey = numpy_support.vtk_to_numpy(film.GetPointData().GetArray("Grey8"))
lit = numpy_support.vtk_to_numpy(film.GetPointData().GetArray("Irradiance"))
low, high = [film.GetFieldData().GetArray("GreyRange").GetValue(i) for i in range(2)]
expected = np.clip(np.round((lit - low) * 255.0 / (high - low)), 0, 255)
# (Within a level: Grey8 comes from the double irradiance, the array is float.)
check(film.GetPointData().GetScalars().GetName() == "Grey8" and grey.dtype == np.uint8
      and np.abs(grey - expected).max() <= 1,
      "Grey8: the film's scalars, Irradiance over GreyRange as 0 .. 255 (%d .. %d)"
      % (grey.min(), grey.max()))
folder = tempfile.mkdtemp()
for extension, reader_type in (("png", vtkPNGReader), ("tiff", vtkTIFFReader)):
    path = os.path.join(folder, "film." + extension)
    SaveData(path, proxy=saved)
    back_reader = reader_type()
    back_reader.SetFileName(path)
    if extension == "tiff":
        back_reader.SetOrientationType(4)  # rows from the bottom, as VTK stores them
    back_reader.Update()
    back = back_reader.GetOutput()
    values = (numpy_support.vtk_to_numpy(back.GetPointData().GetScalars())
              if back.GetPointData().GetScalars() else np.zeros(0))
    check(back.GetDimensions() == (40, 30, 1) and values.dtype == np.uint8
          and np.array_equal(values.ravel(), grey.ravel()),
          "%s through Save Data with the default sensor: 8-bit, Grey8 exactly"
          % extension.upper())

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
