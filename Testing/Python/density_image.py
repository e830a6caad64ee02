"""The density cubes of the Python tests and benchmarks as vtkImageData."""

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData


def density_image(rho, spacing, origin=(0.0, 0.0, 0.0)):
    """rho[k, j, i] (x fastest, as VTK stores it), kg/m^3, as the float point
    array "rho" on points spacing apart (m) from origin."""
    image = vtkImageData()
    image.SetDimensions(rho.shape[2], rho.shape[1], rho.shape[0])
    image.SetSpacing(spacing, spacing, spacing)
    image.SetOrigin(*origin)
    array = numpy_support.numpy_to_vtk(rho.ravel().astype(np.float32), deep=True)
    array.SetName("rho")
    image.GetPointData().AddArray(array)
    return image
