"""rhoCentralFoam's forwardStep (Data/openfoam, its step a solid body) split
over MPI ranks by RedistributeDataSet and rendered as a 1920 x 640
shadowgraph at 0.5 m, measured.

    mpiexec -n N pvbatch Benchmarks/forward_step_ranks.py <Schlieren.so> run | baseline
    python3 Benchmarks/forward_step_ranks.py <Schlieren.so> measure [ranks ...]

`run` prints the filter's wall time and the route (ScatteredFitRoute);
`baseline` loads the plugin and splits the input only. `measure` runs both
on each rank count (default 1 2 4; Open MPI's --oversubscribe), each rank
under its own /usr/bin/time, and prints each rank's peak resident memory and
CPU time and their rise over the baseline's.
"""

import os
import sys
import time

plugin, mode = sys.argv[1], sys.argv[2]

if mode == "measure":
    from rank_runs import print_rises

    print_rises(os.path.abspath(__file__),
                [int(a) for a in sys.argv[3:] if a.isdigit()] or [1, 2, 4],
                lambda what: [plugin, what], ("wall",))
    sys.exit(0)

from paraview.simple import *  # noqa: F401,F403,E402
from paraview import servermanager  # noqa: E402

LoadPlugin(plugin, remote=True, ns=globals())
here = os.path.dirname(os.path.abspath(__file__))
reader = OpenFOAMReader(FileName=os.path.join(here, "..", "Data", "openfoam", "forwardStep",
                                              "forwardStep.foam"))
reader.MeshRegions = ["internalMesh"]
reader.CellArrays = ["rho"]
split = RedistributeDataSet(Input=MergeBlocks(Input=reader))
split.UpdatePipeline(4)
if mode == "run":
    img = SchlierenImage(Input=split)
    img.Density = ["CELLS", "rho"]
    img.ScreenDistance = 0.5
    img.ImageResolution = [1920, 640]
    start = time.time()
    UpdatePipeline(time=4, proxy=img)
    film = servermanager.Fetch(img, 0)
    route = film.GetFieldData().GetAbstractArray("ScatteredFitRoute")
    print("wall %.1f s, route %s" % (time.time() - start, route.GetValue(0) if route else "-"))
