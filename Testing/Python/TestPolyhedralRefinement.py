"""pvpython test of a polyhedral mesh refined as snappyHexMesh refines
(Benchmarks/refined_mesh.py: 24^3 hexahedra over a 0.1 m cube, the middle
12^3 split in 8, the cells beside them polyhedra whose faces follow their
neighbours'), point data of a Gaussian bump of density. The shadowgraph at
0.5 m through the cubic fit (ReconstructionDegree 3), against the same
field's image at 4 times the resolution, must err at most twice as much as
the uniform image of as many samples, and must draw no line where the two
lattices of samples meet: within 2 coarse cells of the split region's
outline (seen along the light) its RMS error at most 1.5 times its RMS
elsewhere (the quadratic fit, printed for comparison, draws one).
Exits non-zero on failure.
"""

import os
import sys

import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "Benchmarks"))
import refined_mesh  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from density_image import density_image  # noqa: E402
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import VTK_POLYHEDRON

LoadPlugin(sys.argv[1], ns=globals())
SIDE = 0.1
RES = [128, 128]


def density(p):
    r2 = ((p - 0.5 * SIDE) ** 2).sum(axis=1)
    return 1.2 + 0.6 * np.exp(-r2 / (2 * (0.12 * SIDE) ** 2))


def producer(ds):
    p = PVTrivialProducer()
    p.GetClientSideObject().SetOutput(ds)
    return p


def image(n):
    h = SIDE / (n - 1)
    z, y, x = np.meshgrid(*(np.arange(n) * h,) * 3, indexing="ij")
    rho = density(np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)).reshape(n, n, n)
    return producer(density_image(rho, h))


def film(source, **kw):
    f = SchlierenImage(Input=source)
    f.Density = ["POINTS", "rho"]
    f.Mode = "Shadowgraph"
    f.ScreenDistance = 0.5
    f.ImageResolution = RES
    for k, v in kw.items():
        setattr(f, k, v)
    f.UpdatePipeline()
    d = servermanager.Fetch(f)
    Delete(f)
    return numpy_support.vtk_to_numpy(d.GetPointData().GetArray("Irradiance")).reshape(RES[1],
                                                                                        RES[0])


mesh, polyhedra = refined_mesh.split_hex(24, 6, 18, SIDE)
kinds = [mesh.GetCellType(c) for c in range(mesh.GetNumberOfCells())]
problems = []
if polyhedra != 1008 or kinds.count(VTK_POLYHEDRON) != polyhedra:
    problems.append("the mesh has %d polyhedra (%d by type), not the 1008 beside the split "
                    "region" % (polyhedra, kinds.count(VTK_POLYHEDRON)))
points = numpy_support.vtk_to_numpy(mesh.GetPoints().GetData())
rho = numpy_support.numpy_to_vtk(density(points), deep=True)
rho.SetName("rho")
mesh.GetPointData().AddArray(rho)
source = producer(mesh)
same = int(round(len(points) ** (1.0 / 3.0)))
reference = film(image(129))
w = (np.arange(RES[0]) + 0.5) / RES[0] * SIDE
coarse = SIDE / 24
inside = (w > 0.25 * SIDE - 2 * coarse) & (w < 0.75 * SIDE + 2 * coarse)
edge = (np.abs(w - 0.25 * SIDE) < 2 * coarse) | (np.abs(w - 0.75 * SIDE) < 2 * coarse)
outline = (edge[None, :] & inside[:, None]) | (edge[:, None] & inside[None, :])


def errors(a):
    e = a - reference
    return (np.sqrt(np.mean(e ** 2)), np.sqrt(np.mean(e[outline] ** 2)),
            np.sqrt(np.mean(e[~outline] ** 2)))


as_image = errors(film(image(same)))
print("%d points, %d cells, %d polyhedra; the %d^3 image: RMS %.3e" % (
    len(points), mesh.GetNumberOfCells(), polyhedra, same, as_image[0]))
for degree in (2, 3):
    rms, there, elsewhere = errors(film(source, ReconstructionDegree=degree))
    print("degree %d: RMS %.3e (%.2f x the image's); within 2 coarse cells of the outline %.3e, "
          "elsewhere %.3e (%.2f x)" % (degree, rms, rms / as_image[0], there, elsewhere,
                                       there / elsewhere))
    if degree == 3:
        if not rms <= 2.0 * as_image[0]:
            problems.append("degree 3: RMS %.3e, more than twice the image's %.3e"
                            % (rms, as_image[0]))
        if not there <= 1.5 * elsewhere:
            problems.append("degree 3 draws the refinement's outline: RMS %.3e there against "
                            "%.3e elsewhere" % (there, elsewhere))
if problems:
    print("FAILED: " + "; ".join(problems))
    sys.exit(1)
print("the polyhedral mesh renders as its samples' image does, with no line at its refinement")
