"""An unstructured mesh decomposed over MPI ranks, measured: the Wavelet's
points as tetrahedra (point `rho`), split by RedistributeDataSet and
rendered as a 128 x 128 shadowgraph (film=<side>: side x side, or
film=<w>x<h>; degree=<2|3>: ReconstructionDegree); with `graded`, a graded
channel of hexahedra instead (cell
`rho`, reconstructed on nested levels: solver_samples.write_graded_channel,
<n> cells of 0.5 mm along x; give it a film of about one pixel a cell).

    pvbatch Benchmarks/scattered_ranks.py <Schlieren.so> <dir> write <n> [graded]   # n^3 points
    mpiexec -n N pvbatch Benchmarks/scattered_ranks.py <Schlieren.so> <dir> run [baseline | film=<side>] [degree=<d>] [graded]
    python3 Benchmarks/scattered_ranks.py <Schlieren.so> <dir> measure [ranks ...] [film=<side>] [degree=<d>] [graded]

`run` prints the filter's wall time (the split input updated first) and,
from the film's field data, each rank's samples and bytes sent to rank 0
(ScatteredGather: the gather, and the lattice's n that rank 0 sends out),
its owned lattice cells, rays handed over and bytes of the trace
(PieceTrace) and its piece's samples and the values of n it held whole
(PieceMemory). `baseline` loads the plugin and splits the input only.
`measure` runs both on each rank count (default 1 2 4; Open MPI's
--oversubscribe), each rank under its own /usr/bin/time, and prints each
rank's peak resident memory and CPU time (user and system), and their rise
over the baseline's (on a shared machine the CPU time, not the wall time,
says what a rank did).
"""

import os
import sys

plugin, work, mode = sys.argv[1], sys.argv[2], sys.argv[3]

if mode == "measure":
    from rank_runs import print_rises

    graded = ["graded"] if "graded" in sys.argv[4:] else []
    options = [a for a in sys.argv[4:] if a.startswith(("film=", "degree="))] + graded
    print_rises(os.path.abspath(__file__),
                [int(a) for a in sys.argv[4:] if a.isdigit()] or [1, 2, 4],
                lambda what: [plugin, work, "run"] + (["baseline"] + graded
                                                     if what == "baseline" else options),
                ("wall", "  "))
    sys.exit(0)

import numpy as np  # noqa: E402
from paraview.simple import *  # noqa: F401,F403,E402
from paraview import servermanager  # noqa: E402
from vtkmodules.util import numpy_support  # noqa: E402
from rank_runs import StageClock  # noqa: E402

GRADED = "graded" in sys.argv[4:]
mesh = os.path.join(work, "graded_channel.vtu" if GRADED else "wavelet_tetrahedra.vtu")
LoadPlugin(plugin, remote=True, ns=globals())

if mode == "write":
    n = int(sys.argv[4])
    os.makedirs(work, exist_ok=True)
    if GRADED:
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                                        "Testing", "Python"))
        import solver_samples  # noqa: E402
        solver_samples.write_graded_channel(mesh, n)
        print("wrote %s" % mesh)
        sys.exit(0)
    source = Wavelet(WholeExtent=[0, n - 1] * 3)
    rho = Calculator(Input=source, ResultArrayName="rho", Function="1.2+RTData*1e-3")
    SaveData(mesh, proxy=Tetrahedralize(Input=rho), DataMode="Binary")
    print("wrote %s" % mesh)
    sys.exit(0)

split = RedistributeDataSet(Input=XMLUnstructuredGridReader(FileName=[mesh]))
split.UpdatePipeline()


def rows(fields, name, width):
    a = fields.GetArray(name)
    return numpy_support.vtk_to_numpy(a).reshape(-1, width) if a is not None else None


def render():
    img = SchlierenImage(Input=split)
    img.Density = ["CELLS" if GRADED else "POINTS", "rho"]
    film = ([a[5:] for a in sys.argv[4:] if a.startswith("film=")] or ["128"])[0]
    img.ImageResolution = [int(v) for v in film.split("x")] if "x" in film else [int(film)] * 2
    for a in sys.argv[4:]:
        if a.startswith("degree="):
            img.ReconstructionDegree = int(a[7:])
    clock = StageClock(img.GetClientSideObject())
    clock.start()
    img.UpdatePipeline()
    print("wall %.2f s (the filter)" % clock.stop())
    print("  rank 0's stages: " + clock.report())
    data = servermanager.Fetch(img, 0)
    fields = data.GetFieldData()
    gathered = fields.GetArray("ScatteredGather")  # none on one rank
    gather = (rows(fields, "ScatteredGather", gathered.GetNumberOfComponents()) if gathered
              else np.zeros((0, 2)))
    traced = fields.GetArray("PieceTrace")
    trace = rows(fields, "PieceTrace", traced.GetNumberOfComponents()) if traced else None
    memory = rows(fields, "PieceMemory", 3)
    for r in range(gather.shape[0]):
        line = "  rank %d: sent %d samples, %.1f MB" % (r, gather[r, 0], gather[r, 1] / 1e6)
        if gather.shape[1] > 2:
            line += ", lattice n %.1f MB" % (gather[r, 2] / 1e6)
        if trace is not None:
            line += "; owns %d lattice cells, handed off %d rays, trace %.1f MB sent" % (
                trace[r, 4], trace[r, 1], trace[r, 3] / 1e6)
        if memory is not None:
            line += "; piece %d samples, %d held whole" % (memory[r, 0], memory[r, 1])
        print(line)
    fit = rows(fields, "ScatteredFit", 4)
    if fit is not None:
        levels = fields.GetArray("ReconstructionLevels")
        print("  %d level(s); samples held per rank %s of %d, cells or nodes fitted %s of %d" % (
            levels.GetValue(0) if levels else 0, "/".join("%d" % h for h in fit[:, 0]),
            fit[0, 2], "/".join("%d" % h for h in fit[:, 1]), fit[0, 3]))
    print("  film mean %.6f" % float(np.mean(numpy_support.vtk_to_numpy(
        data.GetPointData().GetArray("Irradiance")))))


# The baseline ends as the run does (an early exit would end the other ranks
# before their /usr/bin/time reports).
if [a for a in sys.argv[4:] if a != "graded"] == ["baseline"]:
    print("baseline")
else:
    render()
