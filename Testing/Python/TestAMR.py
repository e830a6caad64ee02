"""pvpython test of vtkOverlappingAMR input. Cell data take the levels route
(each level's spline, blended across the level boundaries: the film's field
data AMRLevels holds the level count), the coarse cells a finer level covers
replaced by the mean of the finer cells over them. With ReconstructionSpacing
set (and for a vtkNonOverlappingAMR) the composite route: every level's grids
are leaves of one scene, the coarse cells that a finer level covers are
blanked (vtkGhostType hidden cells, as VTK's AMR sources and readers set
them: REFINEDCELL) and take no part.

    pvpython --force-offscreen-rendering TestAMR.py <Schlieren.so>

Checks: ParaView's AMR Gaussian Pulse Source, through a Calculator, renders
within 1.2 x the error of its formula on a uniform image at the fine spacing
and closer to it than level 0's cells alone, with nothing at the faces far
from the pulse (a level's lines end mirrored at the faces), and its covered coarse cells are the blanked ones (vtkGhostType REFINEDCELL);
on a 2-level hierarchy (ratio 2) the finest data wins where levels overlap
(covered coarse cells given a wrong density change no bit of the film, and do
once unblanked on the composite route, not on the levels route, which goes by
the boxes; the levels as plain image leaves of a multiblock, which do
not hide refined cells themselves, give the same film to the bit); the
hierarchy's film is within its measured error of the analytic field's, and
its error at the level boundary within a bound; no gap is taken for a solid
body; a vtkNonOverlappingAMR of the same cells (built, and read from a .vth)
gives the same film; a level of no blocks or of blocks without grids, or no grid at all,
is refused by name, never a crash. Exits non-zero on failure.
"""

import os
import sys
import tempfile

import numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "Benchmarks"))
import amr_hierarchy  # noqa: E402
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager
from vtkmodules.vtkCommonCore import VTK_STRING
from vtkmodules.util.misc import calldata_type
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import (vtkAMRBox, vtkAMRUtilities, vtkDataSetAttributes,
                                           vtkImageData, vtkMultiBlockDataSet,
                                           vtkNonOverlappingAMR, vtkOverlappingAMR,
                                           vtkUniformGrid)

failures = []


def check(ok, what):
    print(("ok     " if ok else "FAILED ") + what)
    if not ok:
        failures.append(what)


LoadPlugin(sys.argv[1], ns=globals())
SIDE = 0.1  # m
NC = 32  # coarse cells per side
RES = [96, 96]
HF = SIDE / (2 * NC)  # the fine level's spacing
FINE_LO, FINE_CELLS = [NC // 2] * 3, [NC] * 3  # the middle half, in fine cells


def density(x, y, z):
    r2 = (x - 0.5 * SIDE) ** 2 + (y - 0.5 * SIDE) ** 2 + (z - 0.5 * SIDE) ** 2
    return 1.2 + 0.6 * np.exp(-r2 / (2 * (0.12 * SIDE) ** 2))


def grid(lo, cells, h, rho):
    g = vtkUniformGrid()
    g.SetDimensions(cells[0] + 1, cells[1] + 1, cells[2] + 1)
    g.SetOrigin(lo[0] * h, lo[1] * h, lo[2] * h)
    g.SetSpacing(h, h, h)
    c = [(lo[a] + np.arange(cells[a]) + 0.5) * h for a in range(3)]
    z, y, x = np.meshgrid(c[2], c[1], c[0], indexing="ij")
    a = numpy_support.numpy_to_vtk(rho(x, y, z).ravel(), deep=True)
    a.SetName("rho")
    g.GetCellData().AddArray(a)
    return g


def hierarchy(coarse_rho=density, fine=True, blank=True, level_count=2):
    """NC^3 coarse cells over the cube, and (fine) the middle half at twice
    the resolution; coarse_rho gives the coarse level's values."""
    h = SIDE / NC
    amr = vtkOverlappingAMR()
    amr.Initialize(level_count, [1] * level_count)
    amr.SetOrigin([0, 0, 0])
    for level in range(level_count):
        amr.SetSpacing(level, [h / 2 ** level] * 3)
        amr.SetRefinementRatio(level, 2)
    amr.SetAMRBox(0, 0, vtkAMRBox([0, 0, 0], [NC - 1] * 3))
    amr.SetDataSet(0, 0, grid([0, 0, 0], [NC] * 3, h, coarse_rho))
    if level_count > 1:
        hi = [FINE_LO[a] + FINE_CELLS[a] - 1 for a in range(3)]
        amr.SetAMRBox(1, 0, vtkAMRBox(FINE_LO, hi))
        if fine:
            amr.SetDataSet(1, 0, grid(FINE_LO, FINE_CELLS, HF, density))
    if blank:
        vtkAMRUtilities.BlankCells(amr)
    return amr


def image(n):
    img = vtkImageData()
    img.SetDimensions(n, n, n)
    h = SIDE / (n - 1)
    img.SetSpacing(h, h, h)
    xs = np.arange(n) * h
    z, y, x = np.meshgrid(xs, xs, xs, indexing="ij")
    rho = numpy_support.numpy_to_vtk(density(x, y, z).ravel(), deep=True)
    rho.SetName("rho")
    img.GetPointData().AddArray(rho)
    return img


def producer(data):
    p = PVTrivialProducer()
    p.GetClientSideObject().SetOutput(data)
    return p


def film(source, association="CELLS", array="rho", budget=None, screen=0.5, errors=None,
         spacing=0.0, levels=None):
    """spacing > 0: the composite route's lattice at that spacing; levels: a list
    given the film's AMRLevels (0 when it has none)."""
    f = SchlierenImage(Input=source)
    f.ReconstructionSpacing = spacing
    if errors is not None:
        @calldata_type(VTK_STRING)
        def on_error(caller, event, message):
            errors.append(message.strip().split("\n")[-1])

        f.GetClientSideObject().AddObserver("ErrorEvent", on_error)
    f.Density = [association, array]
    f.Mode = "Shadowgraph"
    f.ScreenDistance = screen
    f.ImageResolution = RES
    f.UpdatePipeline()
    out = servermanager.Fetch(f)
    irradiance = out.GetPointData().GetArray("Irradiance") if out else None
    if irradiance is not None and budget is not None:
        b = out.GetFieldData().GetArray("PowerBudget")
        budget.extend(b.GetValue(k) for k in range(b.GetNumberOfValues()))
    if out is not None and levels is not None:
        marker = out.GetFieldData().GetArray("AMRLevels")
        levels.append(marker.GetValue(0) if marker is not None else 0)
    Delete(f)
    if irradiance is None:
        return None
    return numpy_support.vtk_to_numpy(irradiance).astype(np.float64).reshape(RES[1], RES[0])


# ParaView's AMR source: its covered coarse cells are hidden cells.
pulse = AMRGaussianPulseSource()
density_of_pulse = Calculator(Input=pulse)
density_of_pulse.AttributeType = "Cell Data"
density_of_pulse.ResultArrayName = "rho"
density_of_pulse.Function = '1.2 + 0.5*"Gaussian-Pulse"'
density_of_pulse.UpdatePipeline()
data = density_of_pulse.GetClientSideObject().GetOutputDataObject(0)
check(data.IsA("vtkOverlappingAMR") and data.GetNumberOfLevels() == 2,
      "the pulse source gives a 2-level vtkOverlappingAMR (%s)" % data.GetClassName())
coarse = data.GetDataSet(0, 0)
ghosts = numpy_support.vtk_to_numpy(coarse.GetCellData().GetArray("vtkGhostType"))
hidden = int(np.count_nonzero(ghosts & vtkDataSetAttributes.REFINEDCELL))
fine_cells = sum(data.GetDataSet(1, k).GetNumberOfCells() for k in range(data.GetNumberOfDataSets(1)))
check(hidden * 8 == fine_cells,
      "its refined coarse cells are those the fine level covers (%d coarse, %d fine)"
      % (hidden, fine_cells))
pulse_levels = []
pulse_film = film(density_of_pulse, screen=10, levels=pulse_levels)  # its domain is 2.5 m wide
check(pulse_levels == [2], "the pulse takes the levels route (AMRLevels %s)" % pulse_levels)
# Against the source's own formula (amplitude exp(-sum (x - x0)^2 / w^2),
# evaluated at cell centres; checked at the peak cell) on an image 4x
# finer than the fine level over the same bounds, against the same formula on
# an image at the fine level's spacing. The pulse is 1 coarse cell wide: both
# are far from it, the question is whether the hierarchy does worse.
b = [0.0] * 6
data.GetBounds(b)


def pulse_image(n, cells=False):
    """The source's formula on n^3 points over its bounds, or at the centres
    of n^3 cells (cell data) with cells."""
    img = vtkImageData()
    m = n + 1 if cells else n
    img.SetDimensions(m, m, m)
    img.SetOrigin(b[0], b[2], b[4])
    h = [(b[2 * a + 1] - b[2 * a]) / (n if cells else n - 1) for a in range(3)]
    img.SetSpacing(*h)
    axes = [b[2 * a] + (np.arange(n) + (0.5 if cells else 0.0)) * h[a] for a in range(3)]
    pz, py, px = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
    values = 1.2 + 0.5 * 0.5 * np.exp(-(px ** 2 + py ** 2 + pz ** 2) / 0.5 ** 2)
    rho = numpy_support.numpy_to_vtk(values.ravel(), deep=True)
    rho.SetName("rho")
    (img.GetCellData() if cells else img.GetPointData()).AddArray(rho)
    return img


peak = numpy_support.vtk_to_numpy(data.GetDataSet(1, 1).GetCellData().GetArray("rho")).max()
check(abs(peak - (1.2 + 0.25 * np.exp(-3 * 0.125 ** 2 / 0.25))) < 1e-12,
      "the source's formula gives its peak cell (%.6f)" % peak)
analytic_film = film(producer(pulse_image(41)), "POINTS", screen=10)
pulse_uniform = film(producer(pulse_image(11)), "POINTS", screen=10)  # the fine level's spacing
ok = pulse_film is not None and analytic_film is not None
correlation = np.corrcoef(pulse_film.ravel(), analytic_film.ravel())[0, 1] if ok else 0
rms_pulse = float(np.sqrt(np.mean((pulse_film - analytic_film) ** 2))) if ok else np.inf
rms_uniform_pulse = float(np.sqrt(np.mean((pulse_uniform - analytic_film) ** 2)))
print("pulse uniform at the fine spacing: RMS %.3e, correlation %.3f" % (rms_uniform_pulse,
      np.corrcoef(pulse_uniform.ravel(), analytic_film.ravel())[0, 1]))
print("pulse: contrast %.3e, analytic contrast %.3e, RMS difference %.3e, correlation %.3f"
      % (pulse_film.std() if ok else 0, analytic_film.std() if ok else 0, rms_pulse, correlation))
pulse_coarse = film(producer(pulse_image(5, cells=True)), screen=10)  # level 0's cells alone
rms_coarse_pulse = float(np.sqrt(np.mean((pulse_coarse - analytic_film) ** 2)))
# The half coarse cell at the faces far from the pulse (x, y < -1.75 m): the
# field is flat there (the pulse's tail is below 1e-6 of its peak).
u = b[0] + (np.arange(RES[0]) + 0.5) / RES[0] * (b[1] - b[0])
far = (u[None, :] < b[0] + 0.25) | (u[:, None] < b[2] + 0.25)
far_error = float(np.abs(pulse_film - analytic_film)[far].max()) if ok else np.inf
print("pulse: level 0's cells alone RMS %.3e; largest difference at the far faces %.3e (%.3f of "
      "the analytic contrast)" % (rms_coarse_pulse, far_error,
                                  far_error / np.abs(analytic_film - 1).max()))
# Measured: RMS 1.18e-3 against the uniform image's 1.01e-3 (1.17 x) and level
# 0's cells' 1.31e-3: the source's fine blocks are 4 fine cells thick, and
# the fine weight reaches 1 over their last 2. With the weight rising over
# 4.5 cells from the data's edge (1.25e-3, 1.24 x) level 0 carried most of
# the pulse. At the far faces 4.6e-5 (0.003 of the contrast); lines closed
# as cubics at the faces put 6.9e-3 (0.46) there, bands on a flat field.
check(ok and pulse_film.std() > 2e-4 and rms_pulse < 1.2 * rms_uniform_pulse,
      "the pulse renders, within 1.2 x the error of the same field on a uniform image at the fine "
      "spacing (%.2f x; correlation %.3f)" % (rms_pulse / rms_uniform_pulse, correlation))
check(rms_pulse < rms_coarse_pulse,
      "the pulse's film closer to the analytic field than level 0's cells alone (%.3e, %.3e)"
      % (rms_pulse, rms_coarse_pulse))
check(far_error < 0.05 * np.abs(analytic_film - 1).max(),
      "nothing at the faces far from the pulse (%.3e)" % far_error)

# The finest data wins: covered coarse cells with a wrong density change nothing.
budget, right_levels, composite_levels = [], [], []
right = film(producer(hierarchy()), budget=budget, levels=right_levels)
# The composite route, at the lattice it takes by default (the median
# sample's spacing: the fine level's here).
composite = film(producer(hierarchy()), spacing=HF, levels=composite_levels)
check(right_levels == [2] and composite_levels == [0],
      "cell data take the levels route, ReconstructionSpacing the composite route (AMRLevels %s, %s)"
      % (right_levels, composite_levels))
wrong = film(producer(hierarchy(coarse_rho=lambda x, y, z: density(x, y, z) + 0.5)))
wrong_inside = lambda x, y, z: np.where(  # noqa: E731
    np.all([(c > FINE_LO[0] * HF) & (c < (FINE_LO[0] + FINE_CELLS[0]) * HF) for c in (x, y, z)],
           axis=0), 3.0, density(x, y, z))
covered_wrong = film(producer(hierarchy(coarse_rho=wrong_inside)))
check(right is not None and np.array_equal(right, covered_wrong),
      "covered coarse cells given a wrong density change no bit of the film")
check(np.array_equal(film(producer(hierarchy(coarse_rho=wrong_inside)), spacing=HF), composite),
      "on the composite route too")
unblanked = film(producer(hierarchy(coarse_rho=wrong_inside, blank=False)))
check(unblanked is not None and np.array_equal(unblanked, right),
      "unblanked, the same wrong cells change no bit on the levels route (it goes by the boxes)")
unblanked = film(producer(hierarchy(coarse_rho=wrong_inside, blank=False)), spacing=HF)
check(unblanked is not None and np.abs(unblanked - composite).max() > 0.1,
      "unblanked, they show on the composite route (largest change %.3f)"
      % (np.abs(unblanked - composite).max() if unblanked is not None else 0))

def image_leaves(amr):
    """The hierarchy's grids as vtkImageData leaves of a multiblock, ghost arrays kept."""
    mb = vtkMultiBlockDataSet()
    for level in range(amr.GetNumberOfLevels()):
        for k in range(amr.GetNumberOfDataSets(level)):
            leaf = vtkImageData()
            leaf.DeepCopy(amr.GetDataSet(level, k))
            mb.SetBlock(mb.GetNumberOfBlocks(), leaf)
    return mb


as_images = film(producer(image_leaves(hierarchy(coarse_rho=wrong_inside))), spacing=HF)
check(as_images is not None and np.array_equal(as_images, composite),
      "the levels as image leaves of a multiblock, refined cells marked, give the composite "
      "route's film")
check(wrong is not None and np.abs(wrong - right).max() > 1e-3,
      "a change outside the fine level shows (largest change %.4f)"
      % (np.abs(wrong - right).max() if wrong is not None else 0))
check(len(budget) == 6 and budget[3] == 0.0,
      "no gap at the level boundary is taken for a solid body (blocked %s)"
      % (budget[3] if budget else None))

# Against the analytic field (a 3x finer point image than the fine level):
# each film's RMS error, and its largest within 3 fine cells of the level
# boundary (the fine box's outline on the film) against the RMS elsewhere;
# beside the same field's cells on a uniform image at the finest spacing (the
# levels route's own reference: cell-centre samples, as the hierarchy's).
truth = film(producer(image(6 * NC + 1)), "POINTS")
uniform = film(producer(image(2 * NC + 1)), "POINTS")


def band_of(boxes):
    """Pixels within 3 finest cells of a box's face; boxes: (lo, hi) in metres."""
    u = (np.arange(RES[0]) + 0.5) / RES[0] * SIDE
    band = np.zeros((RES[1], RES[0]), dtype=bool)
    for b0, b1, hf in boxes:
        across = (u > b0 - 3 * hf) & (u < b1 + 3 * hf)
        edge = (np.abs(u - b0) < 3 * hf) | (np.abs(u - b1) < 3 * hf)
        band |= (edge[None, :] & across[:, None]) | (edge[:, None] & across[None, :])
    return band


def errors_of(f, band):
    error = np.abs(f - truth)
    rms_all = float(np.sqrt(np.mean(error ** 2)))
    return rms_all, float(error[band].max()), float(np.sqrt(np.mean(error[~band] ** 2)))


band = band_of([(FINE_LO[0] * HF, (FINE_LO[0] + FINE_CELLS[0]) * HF, HF)])
rms_uniform = float(np.sqrt(np.mean((uniform - truth) ** 2)))
rms_cells = errors_of(film(producer(amr_hierarchy.cell_image(2 * NC, HF, density))), band)[0]
rms, edge, rms_elsewhere = errors_of(right, band)
rms_c, edge_c, rms_elsewhere_c = errors_of(composite, band)
print("2 levels: uniform cells at the fine spacing RMS %.3e (points %.3e); levels route RMS "
      "%.3e (%.2f x), boundary %.3e, %.2f x the RMS elsewhere; composite route RMS %.3e (%.2f x), "
      "boundary %.2f x" % (rms_cells, rms_uniform, rms, rms / rms_cells, edge,
                           edge / rms_elsewhere, rms_c, rms_c / rms_cells,
                           edge_c / rms_elsewhere_c))
# Measured: the uniform cells 4.76e-6; the levels route 6.49e-6 (1.37 x),
# the boundary 2.63e-5, 4.2 x the RMS elsewhere (8.38e-6, 1.76 x and 5.61e-5,
# 8.6 x with the weight rising over 4.5 cells from the data's edge instead
# of from half a cell past it); the composite route 9.85e-5 (20.7 x) and
# 11.4 x (one lattice, fitted across a jump in the samples' spacing, draws a
# line).
check(rms < 1.5 * rms_cells, "the levels route within 1.5 x the uniform cells' RMS (%.2f x)"
      % (rms / rms_cells))
check(edge < 6 * rms_elsewhere and edge < 4e-5,
      "its level boundary within 6 x the RMS elsewhere (%.2f) and within 4e-5 (%.3e)"
      % (edge / rms_elsewhere, edge))
check(rms < 1.5e-4, "the hierarchy's film within 1.5e-4 RMS of the analytic field's (%.3e)" % rms)
check(edge < 16 * rms_elsewhere,
      "at the level boundary within 16 x the RMS elsewhere (%.2f)" % (edge / rms_elsewhere))
check(rms_c < 1.5e-4 and edge_c < 16 * rms_elsewhere_c,
      "the composite route's film within 1.5e-4 RMS (%.3e), its boundary within 16 x (%.2f)"
      % (rms_c, edge_c / rms_elsewhere_c))

# 3 levels (Benchmarks/amr_hierarchy.py, the bump of Benchmarks/amr.py):
# level 1 over the middle three quarters, level 2 over the middle half.
three = amr_hierarchy.overlapping(
    [[([0] * 3, [NC] * 3)], [([NC // 4] * 3, [3 * NC // 2] * 3)], [([NC] * 3, [2 * NC] * 3)]],
    SIDE / NC, density)
three_levels = []
three_film = film(producer(three), levels=three_levels)
h1, h2 = SIDE / (2 * NC), SIDE / (4 * NC)
band3 = band_of([(0.125 * SIDE, 0.875 * SIDE, h2), (0.25 * SIDE, 0.75 * SIDE, h2)])
rms3_cells = errors_of(film(producer(amr_hierarchy.cell_image(4 * NC, h2, density))), band3)[0]
rms3, edge3, rms3_elsewhere = errors_of(three_film, band3)
rms3_c = errors_of(film(producer(three), spacing=h2), band3)[0]
print("3 levels: uniform cells at the finest spacing RMS %.3e; levels route RMS %.3e (%.2f x), "
      "boundary %.2f x the RMS elsewhere; composite route RMS %.3e (%.2f x)"
      % (rms3_cells, rms3, rms3 / rms3_cells, edge3 / rms3_elsewhere, rms3_c, rms3_c / rms3_cells))
# Measured: the uniform cells 5.21e-6; the levels route 5.02e-6 (0.96 x), the
# boundaries 1.88 x the RMS elsewhere (5.37e-6, 1.03 x and 3.45 x with the
# weight rising over 4.5 cells from the data's edge); the composite route
# 5.37e-5 (10.3 x).
check(three_levels == [3], "3 levels take the levels route (AMRLevels %s)" % three_levels)
check(rms3 < 1.2 * rms3_cells and edge3 < 3 * rms3_elsewhere,
      "3 levels within 1.2 x the uniform cells' RMS (%.2f x), the boundaries within 3 x the "
      "RMS elsewhere (%.2f)" % (rms3 / rms3_cells, edge3 / rms3_elsewhere))

# A vtkNonOverlappingAMR of the same cells: the coarse level as 6 slabs
# around the fine box, which the fine level fills. The same samples as the
# blanked hierarchy, so within its tolerance of the analytic field; and the
# same again through ParaView's own files (.vth, XMLUniformGridAMRReader).
def non_overlapping():
    amr = vtkNonOverlappingAMR()
    lo, hi = NC // 4, 3 * NC // 4  # the fine box in coarse cells
    slabs = [([0, 0, 0], [lo, NC, NC]), ([hi, 0, 0], [NC - hi, NC, NC]),
             ([lo, 0, 0], [hi - lo, lo, NC]), ([lo, hi, 0], [hi - lo, NC - hi, NC]),
             ([lo, lo, 0], [hi - lo, hi - lo, lo]), ([lo, lo, hi], [hi - lo, hi - lo, NC - hi])]
    amr.Initialize(2, [len(slabs), 1])
    for k, (corner, cells) in enumerate(slabs):
        amr.SetDataSet(0, k, grid(corner, cells, SIDE / NC, density))
    amr.SetDataSet(1, 0, grid(FINE_LO, FINE_CELLS, HF, density))
    return amr


tiled = film(producer(non_overlapping()))
rms_tiled = float(np.sqrt(np.mean((tiled - truth) ** 2))) if tiled is not None else np.inf
print("vtkNonOverlappingAMR: RMS %.3e against the analytic field (the blanked hierarchy's %.3e), "
      "largest difference from the blanked hierarchy's composite film %.2e"
      % (rms_tiled, rms_c, np.abs(tiled - composite).max() if tiled is not None else np.inf))
check(rms_tiled < 1.5e-4, "a vtkNonOverlappingAMR of the same cells renders within 1.5e-4 RMS of "
      "the analytic field's (%.3e)" % rms_tiled)
check(tiled is not None and np.abs(tiled - composite).max() < 1e-4,
      "it gives the blanked hierarchy's film on the composite route (largest difference %.2e)"
      % (np.abs(tiled - composite).max() if tiled is not None else np.inf))
vth = os.path.join(tempfile.mkdtemp(), "tiled.vth")
XMLUniformGridAMRWriter(FileName=vth, Input=producer(non_overlapping())).UpdatePipeline()
tiled_reader = XMLUniformGridAMRReader(FileName=[vth])
errors = []
check(film(tiled_reader, errors=errors) is None
      and any("DefaultNumberOfLevels" in e for e in errors),
      "read at its default (1 level: the fine level's grids not read, a hole) it is refused, "
      "naming DefaultNumberOfLevels")
tiled_reader.DefaultNumberOfLevels = 2
tiled_reader.UpdatePipeline()
read_back = tiled_reader.GetClientSideObject().GetOutputDataObject(0)
from_file = film(tiled_reader)
check(read_back.IsA("vtkNonOverlappingAMR") and from_file is not None
      and np.array_equal(from_file, tiled),
      "the same through a .vth file and XMLUniformGridAMRReader (%s), to the bit"
      % read_back.GetClassName())

# Bad input: a level without its grids (whose coarse cells under it would be
# left out, a hole), a level of no blocks, no grid at all: refused by name.
def refused(amr, fragment, what):
    errors = []
    out = film(producer(amr), errors=errors)
    check(out is None and any(fragment in e for e in errors),
          "%s is refused, naming '%s' (%s)" % (what, fragment, errors[-1] if errors else None))


refused(hierarchy(fine=False), "level 1 of 2: none of its 1 blocks holds a grid",
        "a level whose grid is missing")
no_blocks = vtkOverlappingAMR()
no_blocks.Initialize(2, [1, 0])
no_blocks.SetOrigin([0, 0, 0])
no_blocks.SetSpacing(0, [SIDE / NC] * 3)
no_blocks.SetSpacing(1, [HF] * 3)
no_blocks.SetAMRBox(0, 0, vtkAMRBox([0, 0, 0], [NC - 1] * 3))
no_blocks.SetDataSet(0, 0, grid([0, 0, 0], [NC] * 3, SIDE / NC, density))
refused(no_blocks, "level 1 of 2 holds no blocks", "a level of no blocks")
empty = vtkOverlappingAMR()
empty.Initialize(2, [1, 0])
empty.SetOrigin([0, 0, 0])
empty.SetSpacing(0, [SIDE / NC] * 3)
empty.SetSpacing(1, [HF] * 3)
refused(empty, "level 0 of 2: none of its 1 blocks holds a grid", "a hierarchy holding no grid")

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
