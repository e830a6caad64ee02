"""A shadowgraph of a .vti density volume with vtkSchlierenImageFilter in a plain VTK pipeline.

    pvpython Examples/render_shadowgraph.py [--input Data/demo_volume.vti] [--output PNG]
                                            [--resolution 256] [--screen-distance 1.0]

Uses the installed Python module (`from schlieren import vtkSchlierenImageFilter`), not the
ParaView plugin: with the Debian package it is on pvpython's path already; for another prefix,
PYTHONPATH=<prefix>/lib/python3/dist-packages. The light travels along +Y; the PNG has z up and
x to the right, irradiance 0 .. 2 onto black .. white (undisturbed light mid-grey), as
Examples/RenderVti.cxx writes it.
"""

import argparse
import os

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkDataObject, vtkImageData
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkIOXML import vtkXMLImageDataReader

from schlieren import vtkSchlierenImageFilter

HERE = os.path.dirname(os.path.abspath(__file__))


def shadowgraph(path, resolution=256, screen_distance=1.0, density="rho"):
    """The film image (vtkImageData, point array Irradiance) of the volume at `path`."""
    reader = vtkXMLImageDataReader()
    reader.SetFileName(path)
    shadow = vtkSchlierenImageFilter()
    shadow.SetInputConnection(reader.GetOutputPort())
    shadow.SetInputArrayToProcess(0, 0, 0, vtkDataObject.FIELD_ASSOCIATION_POINTS, density)
    shadow.SetModeToShadowgraph()
    shadow.SetViewAxisToPlusY()
    shadow.SetImageResolution(resolution, resolution)
    shadow.SetScreenDistance(screen_distance)  # m, from the volume's mid-plane
    shadow.Update()
    film = shadow.GetOutput(0)
    if film.GetPointData().GetArray("Irradiance") is None:
        raise SystemExit("no image: the filter said why above")
    return film


def write_png(film, path):
    """Writes the film as 8-bit grey. Viewed along +Y the image axes are (z, x) and VTK
    stores x fastest: the values in order are the rows of a picture with x across, z up."""
    nx, _, nz = film.GetDimensions()
    irradiance = numpy_support.vtk_to_numpy(film.GetPointData().GetArray("Irradiance"))
    grey = np.clip(np.rint(127.5 * irradiance), 0, 255).astype(np.uint8)
    picture = vtkImageData()
    picture.SetDimensions(nx, nz, 1)
    picture.GetPointData().SetScalars(numpy_support.numpy_to_vtk(grey, deep=True))
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(picture)
    writer.Write()
    return irradiance


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--input", default=os.path.join(HERE, "..", "Data", "demo_volume.vti"))
    parser.add_argument("--output", default="shadowgraph.png")
    parser.add_argument("--resolution", type=int, default=256, help="pixels per side")
    parser.add_argument("--screen-distance", type=float, default=1.0, help="metres")
    args = parser.parse_args()
    film = shadowgraph(args.input, args.resolution, args.screen_distance)
    irradiance = write_png(film, args.output)
    print("%s: %d x %d pixels, irradiance %.4g .. %.4g, mean %.4f"
          % (args.output, args.resolution, args.resolution, irradiance.min(), irradiance.max(),
             irradiance.mean()))


if __name__ == "__main__":
    main()
