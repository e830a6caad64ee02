"""Film-plane irradiance to 8-bit grey PNGs, for the example scripts.

The filter's film image is one layer thick along the view axis; its image
axes (u, v) are (y, z) for +-X views, (z, x) for +-Y and (x, y) for +-Z.
"""

import os

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkPNGWriter

IMAGE_AXES = {"X": (1, 2), "Y": (2, 0), "Z": (0, 1)}  # world axes of u and v per view


def film_uv(film, view_axis, name="Irradiance"):
    """A film or source-map array (Irradiance, Counts, Deflection, ...) as a
    [v, u] array ([v, u, components] for several components; rows up v,
    columns along u), for a film on the focus plane (FilmPlane 'Focus
    Plane')."""
    nx, ny, nz = film.GetDimensions()
    # VTK stores x fastest: numpy axis 2 - a holds world axis a.
    cube = numpy_support.vtk_to_numpy(film.GetPointData().GetArray(name))
    cube = cube.reshape(nz, ny, nx, -1)
    u, v = IMAGE_AXES[view_axis.strip("+-")]
    picture = cube.transpose(2 - v, 2 - u, 2 - (3 - u - v), 3)[:, :, 0, :]
    return picture[:, :, 0] if picture.shape[2] == 1 else picture


def irradiance_uv(film, view_axis):
    """The film's Irradiance as a [v, u] array (rows up v, columns along u)."""
    return film_uv(film, view_axis, "Irradiance")


def write_png(path, values, name):
    """Writes a [v, u] array of unsigned 8- or 16-bit values (or [v, u, 3] of
    8-bit RGB) as a PNG of that depth; PNG rows run from the bottom, so v
    points up."""
    height, width = values.shape[:2]
    picture = vtkImageData()
    picture.SetDimensions(width, height, 1)
    pixels = numpy_support.numpy_to_vtk(
        np.ascontiguousarray(values).reshape(height * width, -1), deep=True)
    pixels.SetName(name)
    picture.GetPointData().SetScalars(pixels)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(picture)
    writer.Write()


def write_counts_png(path, counts):
    """Writes a [v, u] array of camera counts as they are: an 8-bit PNG for
    unsigned char counts, a 16-bit PNG for unsigned short; v points up."""
    write_png(path, counts, "Counts")


def write_grey_png(path, irradiance, grey_per_irradiance):
    """Writes a [v, u] irradiance array as grey = irradiance x scale, clamped to
    0 .. 255; v points up."""
    grey = np.clip(np.rint(irradiance * grey_per_irradiance), 0, 255).astype(np.uint8)
    write_png(path, grey, "grey")


def render_film(img, label):
    """Updates a Schlieren Image proxy and returns its film (fetched) and the
    render time in s; exits naming `label` if no film came out."""
    import time

    from paraview import servermanager

    start = time.perf_counter()
    img.UpdatePipeline()
    seconds = time.perf_counter() - start
    film = servermanager.Fetch(img, 0)
    if film.GetPointData().GetArray("Irradiance") is None:
        raise SystemExit("the filter produced no %s image (see the error above)" % label)
    return film, seconds


def render_to_png(img, output, background, label, view_axis, rows_along_u=False):
    """Updates a Schlieren Image proxy, writes its film as a PNG with the
    background irradiance mid-grey (rows up v, or up u with rows_along_u) and
    returns a one-line summary with the render time."""
    film, seconds = render_film(img, label)
    irradiance = irradiance_uv(film, view_axis)
    if rows_along_u:
        irradiance = irradiance.T
    write_grey_png(output, irradiance, 127.5 / background)
    return ("%s: render time %.2f s, image %d x %d pixels (irradiance %.3f .. %.3f, mean %.4f)"
            % (label, seconds, irradiance.shape[1], irradiance.shape[0], irradiance.min(),
               irradiance.max(), irradiance.mean()))
