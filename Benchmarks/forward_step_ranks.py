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
    from rank_runs import launch_ranks

    def launch(ranks, what):
        return launch_ranks(ranks, os.path.abspath(__file__), [plugin, what])

    for ranks in [int(a) for a in sys.argv[3:] if a.isdigit()] or [1, 2, 4]:
        base, _ = launch(ranks, "baseline")
        peak, out = launch(ranks, "run")
        print("%d rank(s):" % ranks)
        for line in out.splitlines():
            if line.startswith("wall"):
                print("  " + line)
        for r in sorted(peak):
            b = base.get(r, (0, 0))
            print("  rank %d: peak %.0f MB, rise %+.0f MB; CPU %.1f s, %+.1f s over the baseline's"
                  % (r, peak[r][0], peak[r][0] - b[0], peak[r][1], peak[r][1] - b[1]))
        sys.stdout.flush()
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
