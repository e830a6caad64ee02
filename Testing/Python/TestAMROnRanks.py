"""pvbatch test: a vtkOverlappingAMR of cell data whose blocks are spread
over MPI ranks (ParaView's AMR Gaussian Pulse Source, which hands each rank
its blocks, through a Calculator) takes the levels route on N ranks as on
one and gives the 1-rank film, to the bit.

    pvbatch TestAMROnRanks.py <Schlieren.so> <work-dir> write
    mpiexec -n N pvbatch TestAMROnRanks.py <Schlieren.so> <work-dir> compare

`write` (one rank) saves the 1-rank film; `compare` renders on N ranks and
compares bit for bit. The film must carry AMRLevels (the levels route) and,
on N ranks, AMRGather (every rank's blocks sent, which must match the grids
each rank holds, counted here); the blocks must really be spread (several
ranks hold grids). A NaN density in some rank's blocks stops every rank with
the message. Fails by raising: a sys.exit() on one rank would leave the
others waiting.
"""

import os
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.vtkIOXML import vtkXMLUniformGridAMRWriter
from vtkmodules.vtkParallelCore import vtkMultiProcessController

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rank_checks import against_one_rank, stops_with_its_message  # noqa: E402

plugin, work, mode = sys.argv[1], sys.argv[2], sys.argv[3]
ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
rank = vtkMultiProcessController.GetGlobalController().GetLocalProcessId()
print("ranks: %d, mode: %s" % (ranks, mode))
LoadPlugin(plugin, remote=True, ns=globals())
RHO = '1.2 + 20*"Gaussian-Pulse"'
REFERENCE = os.path.join(work, "amr_reference.npy")
PULSE = os.path.join(work, "pulse.vth")
if mode == "write":
    os.makedirs(work, exist_ok=True)
    source = AMRGaussianPulseSource()
    source.UpdatePipeline()
    writer = vtkXMLUniformGridAMRWriter()
    writer.SetInputData(source.GetClientSideObject().GetOutputDataObject(0))
    writer.SetFileName(PULSE)
    writer.Write()
    Delete(source)


def pulse(function=RHO):
    """The pulse as a .vth file, whose reader hands each rank its blocks (the
    source itself gives every rank every block)."""
    reader = XMLUniformGridAMRReader(FileName=[PULSE])
    reader.DefaultNumberOfLevels = 2
    density = Calculator(Input=reader)
    density.AttributeType = "Cell Data"
    density.ResultArrayName = "rho"
    density.Function = function
    density.ReplaceInvalidResults = 0  # a NaN stays one
    return density


def grids_per_rank(source):
    """Every rank's count of grids (its part, fetched: a multiblock of them)."""
    counts = []
    for r in range(ranks):
        part = (servermanager.Fetch(source, r) if ranks > 1
                else source.GetClientSideObject().GetOutputDataObject(0))
        it = part.NewIterator()
        it.SkipEmptyNodesOn()
        it.InitTraversal()
        count = 0
        while not it.IsDoneWithTraversal():
            count += 1 if it.GetCurrentDataObject().GetNumberOfCells() > 0 else 0
            it.GoToNextItem()
        counts.append(count)
    return counts


def field(data, name):
    array = data.GetFieldData().GetArray(name)
    return numpy_support.vtk_to_numpy(array) if array is not None else None


source = pulse()
img = SchlierenImage(Input=source)
img.Density = ["CELLS", "rho"]
img.Mode = "Shadowgraph"
img.ScreenDistance = 10  # the pulse's domain is 2.5 m wide
img.ImageResolution = [48, 40]
img.UpdatePipeline()
held = grids_per_rank(source)
data = servermanager.Fetch(img, 0)
values = data.GetPointData().GetArray("Irradiance")
if values is None:
    raise RuntimeError("no Irradiance on rank 0")
film = numpy_support.vtk_to_numpy(values).astype(np.float64)
levels = field(data, "AMRLevels")
gather = field(data, "AMRGather")
others = [servermanager.Fetch(img, r).GetNumberOfPoints() for r in range(1, ranks)]
Delete(img)
problems = []
line = "pulse: grids per rank %s, mean %.6f min %.4f max %.4f" % (
    "/".join(str(h) for h in held), film.mean(), film.min(), film.max())
if levels is None or int(levels[0]) != 2:
    problems.append("the film has no AMRLevels of 2 (%s): not the levels route" % levels)
if mode == "compare":
    line += against_one_rank(film, np.load(REFERENCE), ranks, problems)
    if sum(1 for h in held if h > 0) < 2:
        problems.append("the blocks are not spread (grids per rank %s)" % held)
    if gather is None or gather.size != 2 * ranks:
        problems.append("AMRGather is %s for %d ranks" % (gather, ranks))
    else:
        sent = gather.reshape(-1, 2)
        line += "; blocks sent per rank %s, values %d" % (
            "/".join(str(int(s)) for s in sent[:, 0]), int(sent[:, 1].sum()))
        if [int(s) for s in sent[:, 0]] != held:
            problems.append("blocks sent per rank %s, grids held %s" % (sent[:, 0], held))
    if any(others):
        problems.append("a rank other than 0 has a film")
print(line)

if mode == "write":
    os.makedirs(work, exist_ok=True)
    np.save(REFERENCE, film)
else:
    # A NaN density near the pulse's peak (level 1 block 1 alone, on a rank
    # other than 0 when the blocks are spread): every
    # rank stops with the message, every film empty.
    print("(errors about a density that is not a number are expected next)")
    bad = SchlierenImage(Input=pulse(RHO + ' + 1e-9*sqrt(0.3 - "Gaussian-Pulse")'))
    bad.Density = ["CELLS", "rho"]
    bad.ImageResolution = [16, 16]
    stops_with_its_message(bad, rank, problems, ["rho", "level"])
if problems:
    raise RuntimeError("; ".join(problems))
print("the film on %d rank(s) is the 1-rank film" % ranks if mode == "compare"
      else "wrote the 1-rank film")
