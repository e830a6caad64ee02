"""vtkSchlierenImageFilter for VTK pipelines in Python (pvpython, or python3 with ParaView's VTK).

    from schlieren import vtkSchlierenImageFilter

The same filter as the ParaView plugin's Schlieren Image (paraview.simple.SchlierenImage), with
the VTK C++ method names: SetInputArrayToProcess for the density, SetViewAxisToPlusY(), ...
"""

from .SchlierenFilters import vtkSchlierenImageFilter  # noqa: F401

__all__ = ["vtkSchlierenImageFilter"]
