"""pvbatch test of the Schlieren plugin: the image from N MPI ranks equals the
image from one.

    pvbatch TestSchlierenParallel.py <Schlieren.so> <work-dir> write
    mpiexec -n 2 pvbatch TestSchlierenParallel.py <Schlieren.so> <work-dir> compare

`write` (one rank) saves the volume and the reference image into work-dir;
`compare` renders the same volume read in parallel and compares. The ranks
trace their pieces together and rank 0 holds the film (the other ranks'
outputs are empty); with uniform beams and fixed steps (Custom) the images
must agree to round-off.
Fails by raising: under pvbatch a sys.exit() on rank 0 would leave the other
ranks waiting and get them killed.
"""

import os
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

from density_image import density_image

plugin, work, mode = sys.argv[1], sys.argv[2], sys.argv[3]
volume = os.path.join(work, "parallel_volume.vti")
reference = os.path.join(work, "parallel_reference.npy")
ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
print("ranks: %d, mode: %s" % (ranks, mode))

# Loaded where the filters run: on every rank of the pvbatch "server".
LoadPlugin(plugin, remote=True, ns=globals())

if mode == "write":
    # Two bumps, a dense and a light one, off the axes so that a wrong
    # assembly of pieces would show.
    n, half = 48, 20e-3
    h = 2 * half / (n - 1)
    x = -half + h * np.arange(n)
    zz, yy, xx = np.meshgrid(x, x, x, indexing="ij")
    rho = (1.2 + 1.5 * np.exp(-((xx + 6e-3)**2 + (yy - 3e-3)**2 + zz**2) / (2 * 3e-3**2))
           - 0.8 * np.exp(-((xx - 7e-3)**2 + (yy + 4e-3)**2 + (zz - 2e-3)**2) / (2 * 4e-3**2)))
    image = density_image(rho, h, (-half, -half, -half))
    os.makedirs(work, exist_ok=True)
    writer = vtkXMLImageDataWriter()
    writer.SetFileName(volume)
    writer.SetInputData(image)
    # Inline binary, not appended: Debian 12's expat (reparse deferral) breaks
    # VTK 9.2's reading of appended data in some files.
    writer.SetDataModeToBinary()
    writer.Write()
    del writer  # closes the file before the reader opens it

reader = XMLImageDataReader(FileName=[volume])
reader.PointArrayStatus = ["rho"]
img = SchlierenImage(Input=reader)
img.Density = ["POINTS", "rho"]
img.ViewAxis = "+Z"
img.ImageResolution = [96, 64]
img.ScreenDistance = 1.0
# Uniform beams and fixed steps: the presets' adaptive refinement may flip a
# beam's decision on round-off between 1 and N ranks (TestSchlierenDistributed.py).
img.Accuracy = "Custom"
img.UpdatePipeline()

# Rank 0 holds the image.
data = servermanager.Fetch(img, 0)
values = data.GetPointData().GetArray("Irradiance")
if values is None:
    raise RuntimeError("no Irradiance on rank 0")
e = numpy_support.vtk_to_numpy(values).astype(np.float64)
print("image %s, mean %.6f, min %.4f, max %.4f" % (data.GetDimensions(), e.mean(), e.min(), e.max()))

if mode == "write":
    np.save(reference, e)
    print("wrote %s" % reference)
else:
    problems = []
    if ranks < 2:
        problems.append("expected at least 2 ranks, got %d" % ranks)
    for rank in range(1, ranks):
        if servermanager.Fetch(img, rank).GetNumberOfPoints() != 0:
            problems.append("rank %d is not empty" % rank)
    ref = np.load(reference)
    if ref.shape != e.shape:
        problems.append("%s pixels, the reference has %s" % (e.shape, ref.shape))
    else:
        difference = float(np.max(np.abs(e - ref)))
        print("largest difference from the 1-rank image: %.3g (%d of %d pixels over 1e-6, RMS %.2g)"
              % (difference, int(np.count_nonzero(np.abs(e - ref) > 1e-6)), e.size,
                 float(np.sqrt(np.mean((e - ref) ** 2)))))
        if difference > 1e-6:
            problems.append("the %d-rank image differs from the 1-rank image" % ranks)
    if problems:
        raise RuntimeError("; ".join(problems))
    print("the %d-rank image equals the 1-rank image" % ranks)
