"""pvpython test of what a new user meets first, through paraview.simple as the
GUI drives it: an error then a fix renders a new film; Density, Pressure and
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
