"""Three AMR levels over MPI ranks, each rank tracing its piece of level 0
and the levels over it, measured: level 0 of 512 x 32 x 32 cells (16 blocks),
level 1 in eight blocks along x, level 2 in four of them; a 512 x 128
shadowgraph along x (every ray crosses every cut).

    pvbatch Benchmarks/amr_ranks.py <Schlieren.so> write <dir>
    mpiexec -n N pvbatch Benchmarks/amr_ranks.py <Schlieren.so> run | baseline <dir>
    python3 Benchmarks/amr_ranks.py <Schlieren.so> measure <dir> [ranks ...]

`write` saves the hierarchy as a .vth; `run` prints the filter's wall time and
each rank's samples held per level (AMRPieceSamples) and memory figures
(PieceMemory); `baseline` loads the plugin and reads the input only. `measure`
runs both on each rank count (default 1 2 4), each rank under its own
/usr/bin/time, and prints each rank's peak memory and its rise over the
baseline's.
"""

import os
import sys
import time

plugin, mode, work = sys.argv[1], sys.argv[2], sys.argv[3]
FILE = os.path.join(work, "amr_ranks.vth")

if mode == "measure":
    from rank_runs import print_rises

    print_rises(os.path.abspath(__file__),
                [int(a) for a in sys.argv[4:] if a.isdigit()] or [1, 2, 4],
                lambda what: [plugin, what, work], ("wall", "held", "memory"))
    sys.exit(0)

import numpy as np  # noqa: E402

if mode == "write":
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from amr_hierarchy import overlapping
    from vtkmodules.vtkIOXML import vtkXMLUniformGridAMRWriter

    def rho(x, y, z):
        v = 1.2 + 0 * x
        for c in np.linspace(0.4, 4.7, 8):
            v += 0.3 * np.exp(-((x - c) ** 2 + (y - 0.16) ** 2 + (z - 0.16) ** 2) / (2 * 0.03 ** 2))
        return v

    level0 = [([32 * i, 0, 0], [32, 32, 32]) for i in range(16)]
    level1 = [([int(200 * c) - 40, 16, 16], [80, 32, 32]) for c in np.linspace(0.4, 4.7, 8)]
    level2 = [([2 * b[0][0] + 40, 48, 48], [80, 32, 32]) for b in level1[::2]]
    os.makedirs(work, exist_ok=True)
    writer = vtkXMLUniformGridAMRWriter()
    writer.SetInputData(overlapping([level0, level1, level2], 0.01, rho))
    writer.SetFileName(FILE)
    writer.Write()
    sys.exit(0)

from paraview.simple import *  # noqa: F401,F403,E402
from paraview import servermanager  # noqa: E402
from vtkmodules.util import numpy_support  # noqa: E402

LoadPlugin(plugin, remote=True, ns=globals())
reader = XMLUniformGridAMRReader(FileName=[FILE])
reader.DefaultNumberOfLevels = 3
reader.UpdatePipeline()
if mode == "run":
    img = SchlierenImage(Input=reader)
    img.Density = ["CELLS", "rho"]
    img.Mode = "Shadowgraph"
    img.ViewAxis = 0
    img.ScreenDistance = 4
    img.ImageResolution = [512, 128]
    start = time.time()
    img.UpdatePipeline()
    film = servermanager.Fetch(img, 0)
    print("wall %.1f s" % (time.time() - start))

    def field(name):
        a = film.GetFieldData().GetArray(name)
        return numpy_support.vtk_to_numpy(a) if a is not None else None

    held, whole, memory = field("AMRPieceSamples"), field("AMRLevelSamples"), field("PieceMemory")
    if held is not None:
        print("held per level per rank %s of %s" % (
            " ".join("/".join("%d" % v for v in np.atleast_1d(p)) for p in np.atleast_2d(held)),
            "/".join("%d" % v for v in np.ravel(whole))))
    if memory is not None:
        print("memory per rank (samples, build bytes): %s" % " ".join(
            "%d/%.3g" % (m[0], m[0] * m[2]) for m in np.reshape(memory, (-1, 3))))
