"""pvpython test of composite input as one scene: the bundled demo volume
cut in two halves along x, given as a multiblock, against the same samples as
one unstructured leaf (the reconstruction's route).

    pvpython --force-offscreen-rendering TestComposite.py <Schlieren.so> <demo_volume.vti>

Checks: two unstructured halves give the one leaf's film to the bit (the
points of their common face are one sample, and the fit does not depend on
how the samples are split); an image half beside an unstructured half renders
as one scene (no gap at the seam taken for a solid body, the film within 2 %
of the one leaf's contrast); a multiblock of surfaces alone is refused.
Exits non-zero on failure.
"""

import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
from vtkmodules.vtkFiltersCore import vtkAppendFilter
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter
from vtkmodules.vtkImagingCore import vtkExtractVOI
from vtkmodules.vtkIOXML import vtkXMLImageDataReader

failures = []


def check(ok, what):
    print(("ok     " if ok else "FAILED ") + what)
    if not ok:
        failures.append(what)


LoadPlugin(sys.argv[1], ns=globals())
reader = vtkXMLImageDataReader()
reader.SetFileName(sys.argv[2])
reader.Update()
image = reader.GetOutput()
e = image.GetExtent()
middle = (e[0] + e[1]) // 2


def half(lo, hi):
    voi = vtkExtractVOI()
    voi.SetInputData(image)
    voi.SetVOI(lo, hi, e[2], e[3], e[4], e[5])
    voi.Update()
    return voi.GetOutput()


def unstructured(ds):
    append = vtkAppendFilter()
    append.SetInputData(ds)
    append.Update()
    return append.GetOutput()


def blocks(*leaves):
    mb = vtkMultiBlockDataSet()
    for k, leaf in enumerate(leaves):
        mb.SetBlock(k, leaf)
    return mb


def film(data):
    source = PVTrivialProducer()
    source.GetClientSideObject().SetOutput(data)
    f = SchlierenImage(Input=source)
    f.Density = ["POINTS", "rho"]
    f.ViewAxis = "+Y"
    f.ScreenDistance = 0.1
    f.ImageResolution = [96, 96]
    f.ReconstructionSpacing = 0.001
    f.UpdatePipeline()
    out = servermanager.Fetch(f)
    array = out.GetPointData().GetArray("Irradiance") if out else None
    Delete(f)
    return vtk_to_numpy(array).astype(np.float64) if array is not None else None


left, right = half(e[0], middle), half(middle, e[1])
one = film(unstructured(image))
check(one is not None and one.std() > 1e-3, "the one leaf renders (contrast %.4f)" % one.std())
two = film(blocks(unstructured(left), unstructured(right)))
check(two is not None and np.array_equal(one, two),
      "two unstructured halves give the one leaf's film to the bit")
mixed = film(blocks(left, unstructured(right)))
rms = np.sqrt(np.mean((mixed - one) ** 2)) if mixed is not None else np.inf
check(rms < 0.02 * one.std(),
      "an image half beside an unstructured half is one scene (RMS %.2e, %.2f %% of the contrast)"
      % (rms, 100 * rms / one.std()))
surface = vtkGeometryFilter()
surface.SetInputData(image)
surface.Update()
check(film(blocks(surface.GetOutput())) is None, "a multiblock of a surface alone is refused")

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
