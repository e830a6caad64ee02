"""pvbatch test: unstructured and composite inputs whose cells are split over
MPI ranks (RedistributeDataSet, a one-piece file, a decomposed OpenFOAM
case) give the film one rank holding the whole input gives, to the bit.

    pvbatch TestScatteredOnRanks.py <Schlieren.so> <work-dir> write
    mpiexec -n N pvbatch TestScatteredOnRanks.py <Schlieren.so> <work-dir> compare

`write` (one rank) saves the inputs that are files and the 1-rank films;
`compare` renders them on N ranks, each holding only its own cells, and
compares bit for bit. Rank 0 holds the film and, in its field data
"ScatteredGather", every rank's samples sent: the cells must really be
split; in "PieceTrace", every rank's owned cells of the reconstructed
lattice: the trace must run in pieces on several ranks; in "ScatteredFit",
every rank's samples held and lattice nodes fitted: the fit must run in
pieces, no rank holding every sample or fitting every node. A NaN density in some rank's cells stops every rank with the
message. Fails by raising: a sys.exit() on one rank would leave the others
waiting.
"""

import os
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.vtkParallelCore import vtkMultiProcessController

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import solver_samples as samples  # noqa: E402
from rank_checks import against_one_rank, messages_of, stops_with_its_message  # noqa: E402

plugin, work, mode = sys.argv[1], sys.argv[2], sys.argv[3]
ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
rank = vtkMultiProcessController.GetGlobalController().GetLocalProcessId()
print("ranks: %d, mode: %s" % (ranks, mode))
LoadPlugin(plugin, remote=True, ns=globals())

SINGLE = os.path.join(work, "tetra_wavelet.vtu")
GRADED = os.path.join(work, "graded_channel.vtu")
FOAM = os.path.join(work, "stepFoamDecomposed")
RHO = "1.2+RTData*1e-3"


def wavelet(function=RHO, cells=False):
    """The Wavelet on 17^3 points, its density as asked, as tetrahedra."""
    source = Wavelet(WholeExtent=[0, 16] * 3)
    density = Calculator(Input=source, ResultArrayName="rho", Function=function)
    density.ReplaceInvalidResults = 0  # a NaN stays one
    if cells:
        density = PointDatatoCellData(Input=density)
    return Tetrahedralize(Input=density)


def graded():
    return RedistributeDataSet(Input=XMLUnstructuredGridReader(FileName=[GRADED]))


def tetrahedra():
    """The tetrahedra as one file: the same cells on any number of ranks
    (Tetrahedralize cuts each rank's piece of the Wavelet by its own
    parity)."""
    return XMLUnstructuredGridReader(FileName=[SINGLE])


def redistributed(cells=False):
    split = RedistributeDataSet(Input=tetrahedra())
    return PointDatatoCellData(Input=split) if cells else split


def two_blocks():
    """A multiblock of two unstructured blocks (the tetrahedra either side of
    x = 8.5, sharing their faces there), each split over the ranks."""
    blocks = []
    for invert in (1, 0):
        half = Clip(Input=tetrahedra(), ClipType="Plane", Crinkleclip=1, Invert=invert)
        half.ClipType.Origin = [8.5, 0, 0]
        half.ClipType.Normal = [1, 0, 0]
        blocks.append(RedistributeDataSet(Input=half))
    return GroupDatasets(Input=blocks)


def with_a_body():
    """The tetrahedra less a ball in the middle (a solid body), split: each
    rank fits and traces its piece, its rays stopped in its part of the body."""
    hollow = Clip(Input=tetrahedra(), ClipType="Sphere", Crinkleclip=1, Invert=0)
    hollow.ClipType.Center = [8, 8, 8]
    hollow.ClipType.Radius = 4
    return RedistributeDataSet(Input=hollow)


def forward_step():
    """rhoCentralFoam's forwardStep (Data/openfoam), its step a solid body,
    read by ParaView's OpenFOAM reader and split by RedistributeDataSet."""
    here = os.path.dirname(os.path.abspath(__file__))
    case = os.path.join(here, "..", "..", "Data", "openfoam", "forwardStep", "forwardStep.foam")
    reader = OpenFOAMReader(FileName=os.path.normpath(case))
    reader.MeshRegions = ["internalMesh"]
    reader.CellArrays = ["rho"]
    reader.UpdatePipelineInformation()
    return RedistributeDataSet(Input=MergeBlocks(Input=reader))


def openfoam():
    reader = OpenFOAMReader(FileName=os.path.join(FOAM, "stepFoamDecomposed.foam"),
                            CaseType="Decomposed Case")
    reader.MeshRegions = ["internalMesh"]
    reader.CellArrays = ["rho"]
    reader.UpdatePipeline(0.5)
    return reader


# name: (source, density array, whether several ranks must send samples,
# whether the lattice is traced in pieces)
CASES = {
    "tetra_points": (lambda: redistributed(), ["POINTS", "rho"], True, True),
    "tetra_cells": (lambda: redistributed(cells=True), ["CELLS", "rho"], True, True),
    "two_blocks": (two_blocks, ["POINTS", "rho"], True, True),
    "empty_ranks": (tetrahedra, ["POINTS", "rho"], False, True),
    "body": (with_a_body, ["POINTS", "rho"], True, True),
    "forward_step": (forward_step, ["CELLS", "rho"], True, True),
    "openfoam": (openfoam, ["CELLS", "rho"], True, True),
    # A lattice fine enough that each rank's piece and ghosts are less than
    # the whole: no rank holds every sample or fits every node.
    "fine_cells": (lambda: redistributed(cells=True), ["CELLS", "rho"], True, True),
    # A graded mesh: its nested levels fitted and traced in pieces.
    "graded": (graded, ["CELLS", "rho"], True, True),
    # The cubic fit (ReconstructionDegree 3), its wider reach routed alike.
    "cubic": (lambda: redistributed(cells=True), ["CELLS", "rho"], True, True),
    # Levels asked for on a mesh that is not graded: level 0 alone.
    "levels_asked": (lambda: redistributed(cells=True), ["CELLS", "rho"], True, True),
}
# The cases on nested levels, and how many levels each must have.
LEVELS = {"graded": 2, "levels_asked": 1}


def render(name):
    make, density = CASES[name][:2]
    source = make()
    img = SchlierenImage(Input=source)
    img.Density = density
    img.ImageResolution = [40, 32]
    if name == "fine_cells":
        img.ReconstructionSpacing = 0.15
    if name == "body":
        img.ReconstructionSpacing = 0.25
    if name == "levels_asked":
        img.ReconstructionLevels = 2
    if name == "cubic":
        img.ReconstructionDegree = 3
        img.ReconstructionSpacing = 0.15
    if name == "graded":
        img.ScreenDistance = 0.05
    if name == "forward_step":
        # The shadowgraph: the step's black shadow, the beams refined about it.
        img.ScreenDistance = 0.5
        img.ImageResolution = [96, 32]
        UpdatePipeline(time=4, proxy=img)
    elif name == "openfoam":
        img.ScreenDistance = 0.5
        UpdatePipeline(time=0.5, proxy=img)
    else:
        img.UpdatePipeline()
    data = servermanager.Fetch(img, 0)
    values = data.GetPointData().GetArray("Irradiance")
    if values is None:
        raise RuntimeError("%s: no Irradiance on rank 0" % name)
    gathered = data.GetFieldData().GetArray("ScatteredGather")
    sent = (numpy_support.vtk_to_numpy(gathered).reshape(-1, 3) if gathered is not None
            else np.zeros((0, 3)))
    traced = data.GetFieldData().GetArray("PieceTrace")
    owned = (numpy_support.vtk_to_numpy(traced).reshape(-1, traced.GetNumberOfComponents())[:, 4]
             if traced is not None else np.zeros(0))
    fitted = data.GetFieldData().GetArray("ScatteredFit")
    way = data.GetFieldData().GetAbstractArray("ScatteredFitRoute")
    route = way.GetValue(0) if way is not None and way.GetNumberOfValues() else ""
    held = (numpy_support.vtk_to_numpy(fitted).reshape(-1, 4) if fitted is not None
            else np.zeros((0, 4)))
    marker = data.GetFieldData().GetArray("ReconstructionLevels")
    levels = int(marker.GetValue(0)) if marker is not None else 0
    others = [servermanager.Fetch(img, r).GetNumberOfPoints() for r in range(1, ranks)]
    Delete(img)
    return (numpy_support.vtk_to_numpy(values).astype(np.float64), sent, owned, others, held,
            route, levels)


if mode == "write":
    os.makedirs(work, exist_ok=True)
    tets = wavelet()
    SaveData(SINGLE, proxy=tets, DataMode="Binary")
    samples.write_openfoam(FOAM, (24, 12, 1), [("0.5", 0.6)], processors=2)
    samples.write_graded_channel(GRADED)

problems = []
films = {}
for name in CASES:
    film, sent, owned, others, held, route, levels = render(name)
    films[name] = film
    line = "%-13s mean %.6f min %.4f max %.4f" % (name, film.mean(), film.min(), film.max())
    if levels != LEVELS.get(name, 1):
        problems.append("%s: ReconstructionLevels %d, expected %d"
                        % (name, levels, LEVELS.get(name, 1)))
    if mode == "compare":
        ref = np.load(os.path.join(work, "scattered_reference.npz"))[name]
        line += against_one_rank(film, ref, ranks, problems, name)
        if sent.shape[0] != ranks:
            problems.append("%s: ScatteredGather has %d rows for %d ranks"
                            % (name, sent.shape[0], ranks))
        else:
            line += "; samples sent per rank %s, bytes %d" % (
                "/".join(str(int(s)) for s in sent[:, 0]), int(sent[:, 1].sum()))
            senders = int(np.count_nonzero(sent[:, 0] > 0))
            if CASES[name][2] and senders < 2:
                problems.append("%s: the cells are not split (%d rank(s) sent samples)"
                                % (name, senders))
            if name == "empty_ranks" and senders != 1:
                problems.append("empty_ranks: %d ranks hold cells, expected rank 0 alone" % senders)
        # The lattice is fitted and traced in pieces: each rank owns some of
        # its cells (PieceTrace's OwnedCells) and fits its piece's nodes from
        # the samples that reach them (ScatteredFit), no rank holding every
        # sample or fitting every node (solid bodies included: each rank's
        # rays stop in its part of them).
        tracers = int(np.count_nonzero(owned > 0))
        lattice_sent = float(sent[0, 2]) if len(sent) else 0.0
        line += "; lattice cells owned per rank %s, n sent %d bytes" % (
            "/".join(str(int(c)) for c in owned) or "-", int(lattice_sent))
        if held.shape[0] == ranks:
            line += "; samples held per rank %s of %d, nodes fitted %s of %d" % (
                "/".join(str(int(h)) for h in held[:, 0]), held[0, 2],
                "/".join(str(int(h)) for h in held[:, 1]), held[0, 3])
        if CASES[name][3] and (len(owned) != ranks or tracers < 2):
            problems.append("%s: the lattice is not traced in pieces (PieceTrace %s)"
                            % (name, owned.tolist()))
        whole = name in ("fine_cells", "body", "forward_step", "graded", "cubic") and (
            np.any(held[:, 0] >= held[:, 2]) or np.any(held[:, 1] >= held[:, 3]))
        if CASES[name][3] and route != "pieces":
            problems.append("%s: ScatteredFitRoute is %r, not the pieces route" % (name, route))
        if CASES[name][3] and (held.shape[0] != ranks or whole
                               or np.count_nonzero(held[:, 1]) < 2 or lattice_sent):
            problems.append("%s: the lattice is not fitted in pieces (ScatteredFit %s, lattice "
                            "bytes sent %g)" % (name, held.tolist(), lattice_sent))
        if any(others):
            problems.append("%s: a rank other than 0 has a film" % name)
    print(line)

# The tetrahedra's point data are the Wavelet's own samples: against the
# film of the Wavelet as an image (those samples on their grid) the fit errs
# by 0.0174 RMS (with each point's cells shared by solid angle; 0.0271 with
# equal shares, whose reaches held too few samples for the quadratics).
if mode == "write":
    grid = SchlierenImage(Input=Calculator(Input=Wavelet(WholeExtent=[0, 16] * 3),
                                           ResultArrayName="rho", Function=RHO))
    grid.Density = ["POINTS", "rho"]
    grid.ImageResolution = [40, 32]
    grid.UpdatePipeline()
    exact = numpy_support.vtk_to_numpy(
        servermanager.Fetch(grid).GetPointData().GetArray("Irradiance")).astype(np.float64)
    Delete(grid)
    rms = np.sqrt(np.mean((films["tetra_points"] - exact) ** 2))
    print("tetra_points against the Wavelet's image film: RMS %.4f" % rms)
    if not rms < 0.02:
        problems.append("tetra_points: RMS %.4f against the image film (at most 0.02)" % rms)

# The decomposed case's point data (the reader's cell-to-point average) lies
# on the mesh's two planes: the supports widen across them (the data's
# thickness agreed by the ranks) and hold the quadratics, so no rank warns of
# a linear fit. A Wavelet 4 cells across, as tetrahedra, is too small for the
# quadratics at most nodes: rank 0 warns, with the same count on one rank and
# on N.
def linear_fit_warnings(source, time=None, association="POINTS"):
    img = SchlierenImage(Input=source)
    img.Density = [association, "rho"]
    img.ImageResolution = [40, 32]
    said = [w[w.index("holds only"):w.index(" %)")] for w in
            messages_of(img, "WarningEvent", time=time)
            if "holds only linear or constant terms" in w]
    Delete(img)
    return said


two_planes = linear_fit_warnings(openfoam(), time=0.5)
small = RedistributeDataSet(Input=Tetrahedralize(Input=Calculator(
    Input=Wavelet(WholeExtent=[0, 4] * 3), ResultArrayName="rho", Function=RHO)))
linear = linear_fit_warnings(small)
# The graded channel (4 cells along z) on its nested levels: no warning on
# one rank, and none on N, where each rank counts the level cells it owns
# (that those counts add up to the whole's: GradedLevels.OwnedCounts...).
graded_said = linear_fit_warnings(graded(), association="CELLS")
if rank == 0:
    print("the graded channel's levels: %s" % (graded_said or "no warning"))
    print("point data of the one-cell-thick case: %s" % (two_planes or "no warning"))
    if two_planes:
        problems.append("the one-cell-thick case's point data: %s" % two_planes)
    said = os.path.join(work, "linear_fit_warning.txt")
    print("point data of a Wavelet 4 cells across: %s" % (linear or "no warning"))
    if mode == "write":
        if not linear:
            problems.append("a Wavelet 4 cells across: no warning of the linear fit")
        with open(said, "w") as f:
            f.write((linear[0] if linear else "") + "\n" + (graded_said[0] if graded_said else ""))
    else:
        with open(said) as f:
            one, graded_one = f.read().split("\n")
        if linear != [one]:
            problems.append("a Wavelet 4 cells across: %s, on 1 rank: %s"
                            % (linear or "no warning of the linear fit", one))
        if graded_said != ([graded_one] if graded_one else []):
            problems.append("the graded channel's levels: %s, on 1 rank: %s"
                            % (graded_said or "no warning", graded_one or "no warning"))

if mode == "write":
    np.savez(os.path.join(work, "scattered_reference.npz"), **films)
else:
    # A NaN density at the points x > 13 (on whichever ranks hold them):
    # every rank stops with the message, every film empty.
    print("(errors about a density that is not a number are expected next)")
    bad = RedistributeDataSet(Input=wavelet(RHO + "+1e-9*sqrt(13-coordsX)"))
    img = SchlierenImage(Input=bad)
    img.Density = ["POINTS", "rho"]
    img.ImageResolution = [16, 16]
    stops_with_its_message(img, rank, problems, ["rho"])
if problems:
    raise RuntimeError("; ".join(problems))
print("every film on %d rank(s) is the 1-rank film" % ranks if mode == "compare"
      else "wrote the 1-rank films")
