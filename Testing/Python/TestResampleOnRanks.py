"""pvbatch test on several MPI ranks: ParaView's Resample To Image (which on
several ranks serves a split of its own, not the pieces this filter asks for)
feeding Schlieren Image. Every rank must stop with an error that names the
cause and the remedy, with empty outputs: no crash, no rank left waiting
(ctest's timeout is the hang guard). Fails by raising.

    mpiexec -n 2 pvbatch TestResampleOnRanks.py <Schlieren.so>
"""

import sys

from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkParallelCore import vtkMultiProcessController

LoadPlugin(sys.argv[1], ns=globals())
rank = vtkMultiProcessController.GetGlobalController().GetLocalProcessId()

wavelet = Wavelet(WholeExtent=[-10, 10, -10, 10, -10, 10])
density = Calculator(Input=wavelet, ResultArrayName="rho", Function="1.2 + 0.001 * RTData")
resampled = ResampleToImage(Input=Tetrahedralize(Input=density), SamplingDimensions=[24, 24, 24])
img = SchlierenImage(Input=resampled)
img.Density = ["POINTS", "rho"]
img.ScreenDistance = 1.0
img.ImageResolution = [64, 64]

errors = []


@calldata_type(VTK_STRING)
def on_error(caller, event, message):
    errors.append(str(message))


img.GetClientSideObject().AddObserver("ErrorEvent", on_error)
img.UpdatePipeline()
film = img.GetClientSideObject().GetOutputDataObject(0)
empty = film.GetPointData().GetArray("Irradiance") is None
named = any("serves a split of its own" in e and "give the unstructured data" in e for e in errors)
print("rank %d: %d error(s), outputs empty: %s, cause and remedy named: %s"
      % (rank, len(errors), empty, named))
# Fails by raising: a sys.exit() on one rank would leave the others unfinished.
if not (empty and named):
    raise RuntimeError("rank %d: outputs not empty or the error does not name the cause" % rank)
