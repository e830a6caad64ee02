"""pvbatch test: a vtkOverlappingAMR of cell data whose blocks are spread
over MPI ranks takes the levels route on N ranks, each rank tracing its piece
of level 0's cells (and its ghosts) through the levels it meets, and gives
the 1-rank film, to the bit. Two inputs: ParaView's AMR Gaussian Pulse
Source (through a Calculator), small enough that every piece's ghosts reach
across its domain, and a hierarchy of 256 level-0 cells along x with three
levels, viewed along x so that the light crosses every cut, which the pieces
really cut: no rank holds every level's samples.

    pvbatch TestAMROnRanks.py <Schlieren.so> <work-dir> write
    mpiexec -n N pvbatch TestAMROnRanks.py <Schlieren.so> <work-dir> compare

`write` (one rank) saves the 1-rank films; `compare` renders on N ranks and
compares bit for bit. The films must carry AMRLevels (the levels route) and,
on N ranks, AMRSent (every rank's blocks sent, which must match the grids
each rank holds, counted here) and AMRPieceSamples (each rank's samples per
level, against AMRLevelSamples, the whole's); the blocks must really be
spread (several ranks hold grids). Each rank's memory (PieceMemory) on the
long hierarchy is printed, not checked. A NaN density in some rank's blocks
stops every rank with the message. Fails by raising: a sys.exit() on one
rank would leave the others waiting.
"""

import os
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import (vtkAMRBox, vtkAMRUtilities, vtkOverlappingAMR,
                                           vtkUniformGrid)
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
LONG_REFERENCE = os.path.join(work, "amr_long_reference.npy")
PULSE = os.path.join(work, "pulse.vth")
LONG = os.path.join(work, "long.vth")
# Level 0 in 8 blocks of 32 x 16 x 16 cells of 1 cm; level 1 (ratio 2) in
# four blocks along x, level 2 inside the first; per level, (lo, cells).
LONG_LEVELS = [[([32 * i, 0, 0], [32, 16, 16]) for i in range(8)],
               [([40, 8, 8], [80, 16, 16]), ([200, 6, 6], [60, 20, 20]),
                ([300, 8, 8], [80, 16, 16]), ([420, 4, 8], [80, 24, 16])],
               [([100, 20, 20], [80, 24, 24])]]


def long_rho(x, y, z):
    """Bumps along x, each under a level-1 block."""
    rho = 1.2 + 0 * x
    for c in (0.4, 1.15, 1.7, 2.3):
        rho += 0.3 * np.exp(-((x - c) ** 2 + (y - 0.08) ** 2 + (z - 0.08) ** 2) / (2 * 0.02 ** 2))
    return rho


def long_hierarchy(h0=0.01, ratio=2):
    """LONG_LEVELS with rho at the cell centres, blanked as VTK blanks AMR."""
    amr = vtkOverlappingAMR()
    amr.Initialize(len(LONG_LEVELS), [len(blocks) for blocks in LONG_LEVELS])
    amr.SetOrigin([0, 0, 0])
    for level, blocks in enumerate(LONG_LEVELS):
        h = h0 / ratio ** level
        amr.SetSpacing(level, [h] * 3)
        amr.SetRefinementRatio(level, ratio)
        for k, (lo, cells) in enumerate(blocks):
            amr.SetAMRBox(level, k, vtkAMRBox(lo, [lo[a] + cells[a] - 1 for a in range(3)]))
            grid = vtkUniformGrid()
            grid.SetDimensions(*[c + 1 for c in cells])
            grid.SetOrigin(*[i * h for i in lo])
            grid.SetSpacing(h, h, h)
            c = [(lo[a] + np.arange(cells[a]) + 0.5) * h for a in range(3)]
            z, y, x = np.meshgrid(c[2], c[1], c[0], indexing="ij")
            values = numpy_support.numpy_to_vtk(np.ravel(long_rho(x, y, z)), deep=True)
            values.SetName("rho")
            grid.GetCellData().AddArray(values)
            amr.SetDataSet(level, k, grid)
    vtkAMRUtilities.BlankCells(amr)
    return amr


if mode == "write":
    os.makedirs(work, exist_ok=True)
    source = AMRGaussianPulseSource()
    source.UpdatePipeline()
    writer = vtkXMLUniformGridAMRWriter()
    writer.SetInputData(source.GetClientSideObject().GetOutputDataObject(0))
    writer.SetFileName(PULSE)
    writer.Write()
    Delete(source)
    writer = vtkXMLUniformGridAMRWriter()
    writer.SetInputData(long_hierarchy())
    writer.SetFileName(LONG)
    writer.Write()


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


def render(source, **settings):
    """Rank 0's film (Irradiance), its field data and the other ranks' film sizes."""
    img = SchlierenImage(Input=source)
    img.Density = ["CELLS", "rho"]
    img.Mode = "Shadowgraph"
    for key, value in settings.items():
        setattr(img, key, value)
    img.UpdatePipeline()
    data = servermanager.Fetch(img, 0)
    values = data.GetPointData().GetArray("Irradiance")
    if values is None:
        raise RuntimeError("no Irradiance on rank 0")
    film = numpy_support.vtk_to_numpy(values).astype(np.float64)
    others = [servermanager.Fetch(img, r).GetNumberOfPoints() for r in range(1, ranks)]
    Delete(img)
    return film, data, others


def check_route(name, film, data, held, others, problems):
    """The levels route on every rank, its blocks sent as the grids are held."""
    levels = field(data, "AMRLevels")
    sent = field(data, "AMRSent")
    line = "%s: grids per rank %s, mean %.6f min %.4f max %.4f" % (
        name, "/".join(str(h) for h in held), film.mean(), film.min(), film.max())
    expected = 3 if name == "long" else 2
    if levels is None or int(levels[0]) != expected:
        problems.append("%s: the film has no AMRLevels of %d (%s): not the levels route"
                        % (name, expected, levels))
    if mode != "compare":
        return line
    if sum(1 for h in held if h > 0) < 2:
        problems.append("%s: the blocks are not spread (grids per rank %s)" % (name, held))
    if sent is None or sent.size != 2 * ranks:
        problems.append("%s: AMRSent is %s for %d ranks" % (name, sent, ranks))
    else:
        sent = sent.reshape(-1, 2)
        line += "; blocks sent per rank %s, values %d" % (
            "/".join(str(int(s)) for s in sent[:, 0]), int(sent[:, 1].sum()))
        if [int(s) for s in sent[:, 0]] != held:
            problems.append("%s: blocks sent per rank %s, grids held %s"
                            % (name, sent[:, 0], held))
    if any(others):
        problems.append("%s: a rank other than 0 has a film" % name)
    return line


problems = []
source = pulse()
film, data, others = render(source, ScreenDistance=10,  # the pulse's domain is 2.5 m wide
                            ImageResolution=[48, 40])
held = grids_per_rank(source)
line = check_route("pulse", film, data, held, others, problems)
if mode == "compare":
    line += against_one_rank(film, np.load(REFERENCE), ranks, problems, "pulse")
print(line)
pulse_film = film

# The long hierarchy along its cuts: every ray crosses every piece.
reader = XMLUniformGridAMRReader(FileName=[LONG])
reader.DefaultNumberOfLevels = 3
film, data, others = render(reader, ViewAxis=0, ScreenDistance=2, ImageResolution=[40, 40])
held = grids_per_rank(reader)
line = check_route("long", film, data, held, others, problems)
if mode == "compare":
    line += against_one_rank(film, np.load(LONG_REFERENCE), ranks, problems, "long")
    pieces, whole = field(data, "AMRPieceSamples"), field(data, "AMRLevelSamples")
    if pieces is None or whole is None or pieces.size != 3 * ranks:
        problems.append("long: AMRPieceSamples %s, AMRLevelSamples %s for %d ranks"
                        % (pieces, whole, ranks))
    else:
        pieces, whole = pieces.reshape(ranks, 3), whole.reshape(-1)
        line += "; samples per level held per rank %s of %s" % (
            " ".join("/".join(str(int(v)) for v in p) for p in pieces),
            "/".join(str(int(v)) for v in whole))
        for r, p in enumerate(pieces):
            if all(p[l] >= whole[l] for l in range(3)):
                problems.append("long: rank %d held every level's samples (%s)" % (r, p))
    memory = field(data, "PieceMemory")
    if memory is not None:
        memory = memory.reshape(ranks, -1)
        line += "; per rank samples %s, build bytes %s" % (
            "/".join("%d" % m[0] for m in memory),
            "/".join("%.3g" % (m[0] * m[2]) for m in memory))
print(line)
if mode == "write":
    os.makedirs(work, exist_ok=True)
    np.save(REFERENCE, pulse_film)
    np.save(LONG_REFERENCE, film)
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
