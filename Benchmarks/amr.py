"""AMR input on the composite route (one lattice at one spacing, then the
cubic spline), measured: a Gaussian bump and a planar shock front (a tanh
step 3 finest cells thick, across x) on 2- and 3-level vtkOverlappingAMR
hierarchies (ratio 2; the finest level over the feature), each against the
same field on a uniform image at the finest spacing (the reference). Cell
data throughout; shadowgraph at 0.5 m, viewed along z, 256 x 256 pixels.

Beside each reference, the same image's cells as two blocks of a multiblock
(the composite route without levels) separate what the route costs from what
the levels cost. Per render: the samples (cells not blanked) and the lattice nodes the field
is fitted on (automatic: the median sample's spacing; or the finest
spacing), the RMS difference from the reference film (units of the
undisturbed irradiance), the largest difference within 3 finest cells of a
level boundary (seen along z) against the RMS elsewhere, the render's peak
resident memory above what the process held before it (the high-water mark
reset first), and its wall time against the reference's. Figures only:
nothing is asserted.

    pvpython --force-offscreen-rendering Benchmarks/amr.py <Schlieren.so>
"""

import ctypes
import gc
import os
import sys
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkDataSetAttributes, vtkImageData, vtkMultiBlockDataSet

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import amr_hierarchy  # noqa: E402

LoadPlugin(sys.argv[1], ns=globals())
SIDE = 0.1  # m
NC = 32  # coarse cells per side
H0 = SIDE / NC
RES = [256, 256]
SCREEN = 0.5  # m


def bump(x, y, z):
    r2 = (x - 0.5 * SIDE) ** 2 + (y - 0.5 * SIDE) ** 2 + (z - 0.5 * SIDE) ** 2
    return 1.2 + 0.6 * np.exp(-r2 / (2 * (0.12 * SIDE) ** 2))


def shock(hf):
    """A step of 0.1 kg/m^3 at x = SIDE / 2, 3 cells of hf thick (the step
    over its steepest slope)."""
    return lambda x, y, z: 1.2 + 0.05 * (1 + np.tanh(2 * (x - 0.5 * SIDE) / (3 * hf))) + 0 * y * z


# Per case: its levels' blocks above level 0, as (lo, cells) in each level's
# cells (level 0 is the whole cube).
WHOLE = [([0, 0, 0], [NC] * 3)]
CASES = {
    ("bump", 2): [WHOLE, [([16] * 3, [32] * 3)]],  # the middle half
    ("bump", 3): [WHOLE, [([8] * 3, [48] * 3)], [([32] * 3, [64] * 3)]],  # 3/4, then 1/2
    ("shock", 2): [WHOLE, [([24, 0, 0], [16, 64, 64])]],  # x within 4 coarse cells of the front
    ("shock", 3): [WHOLE, [([16, 0, 0], [32, 64, 64])], [([48, 0, 0], [32, 128, 128])]],
}


# Large blocks straight from the system and back to it when freed (no
# growing mmap threshold), so that each render's peak is its own, not hidden
# in memory an earlier render freed.
LIBC = ctypes.CDLL("libc.so.6")
LIBC.mallopt(-3, 128 * 1024)  # M_MMAP_THRESHOLD


def memory_kb(field):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    return 0


def render(data, spacing=0.0, repeats=2):
    """The film, its wall time (s, the best of `repeats`: the machine may be
    shared) and the render's peak memory above the resident size before it
    (MB, the first render's)."""
    p = PVTrivialProducer()
    p.GetClientSideObject().SetOutput(data)
    times, extra = [], None
    for _ in range(repeats):
        f = SchlierenImage(Input=p)
        f.Density = ["CELLS", "rho"]
        f.Mode = "Shadowgraph"
        f.ScreenDistance = SCREEN
        f.ImageResolution = RES
        f.ReconstructionSpacing = spacing
        gc.collect()
        LIBC.malloc_trim(0)
        with open("/proc/self/clear_refs", "w") as c:  # resets the high-water mark
            c.write("5")
        before = memory_kb("VmRSS")
        start = time.perf_counter()
        f.UpdatePipeline()
        times.append(time.perf_counter() - start)
        if extra is None:
            extra = (memory_kb("VmHWM") - before) / 1024.0
        out = servermanager.Fetch(f)
        film = numpy_support.vtk_to_numpy(out.GetPointData().GetArray("Irradiance"))
        film = film.astype(np.float64).reshape(RES[1], RES[0])
        Delete(f)
    Delete(p)
    return film, min(times), extra


def halves(image):
    """The image's cells as two vtkImageData blocks split at x = SIDE / 2."""
    mb = vtkMultiBlockDataSet()
    e = image.GetExtent()
    mid = (e[0] + e[1]) // 2
    for k, (i0, i1) in enumerate(((e[0], mid), (mid, e[1]))):
        part = vtkImageData()
        part.ShallowCopy(image)
        part.Crop([i0, i1, e[2], e[3], e[4], e[5]])
        mb.SetBlock(k, part)
    return mb


def samples_of(amr):
    """Cells not blanked, and the median one's side (the automatic spacing)."""
    counts, sides = 0, []
    for level in range(amr.GetNumberOfLevels()):
        h = [0.0] * 3
        amr.GetSpacing(level, h)
        for k in range(amr.GetNumberOfDataSets(level)):
            g = amr.GetDataSet(level, k)
            ghosts = g.GetCellData().GetArray(vtkDataSetAttributes.GhostArrayName())
            used = g.GetNumberOfCells()
            if ghosts is not None:
                used -= int(np.count_nonzero(numpy_support.vtk_to_numpy(ghosts)
                                             & vtkDataSetAttributes.REFINEDCELL))
            counts += used
            sides.append((h[0], used))
    sides.sort()
    seen = 0
    for side, n in sides:
        seen += n
        if seen > counts // 2:
            return counts, side
    return counts, sides[-1][0]


def lattice_nodes(spacing):
    # The filter's count (latticeCells, Grid.h): a ratio within 1e-5 of a
    # whole count is that count, else rounded up.
    ratio = SIDE / spacing
    whole = round(ratio)
    cells = max(3, int(whole if abs(ratio - whole) <= 1e-5 * whole else np.ceil(ratio)))
    return (cells + 1) ** 3


def boundary_band(levels, hf):
    """Pixels within 3 cells of hf of a refined box's face inside the cube, as
    seen along z (film u = x, v = y)."""
    u = (np.arange(RES[0]) + 0.5) / RES[0] * SIDE
    v = (np.arange(RES[1]) + 0.5) / RES[1] * SIDE
    band = np.zeros((RES[1], RES[0]), dtype=bool)
    for level, blocks in enumerate(levels[1:], start=1):
        h = H0 / 2 ** level
        for lo, cells in blocks:
            b0 = [lo[a] * h for a in range(2)]
            b1 = [(lo[a] + cells[a]) * h for a in range(2)]
            near_x = (v[:, None] > b0[1] - 3 * hf) & (v[:, None] < b1[1] + 3 * hf)
            near_y = (u[None, :] > b0[0] - 3 * hf) & (u[None, :] < b1[0] + 3 * hf)
            for face in (b0[0], b1[0]):
                if 1e-12 < face < SIDE - 1e-12:
                    band |= (np.abs(u[None, :] - face) < 3 * hf) & near_x
            for face in (b0[1], b1[1]):
                if 1e-12 < face < SIDE - 1e-12:
                    band |= (np.abs(v[:, None] - face) < 3 * hf) & near_y
    return band


print("%d^3 coarse cells over a %.1f m cube, ratio 2; shadowgraph at %.1f m, %d x %d film; "
      "reference: the same field on a uniform image at the finest spacing"
      % (NC, SIDE, SCREEN, RES[0], RES[1]))
render(amr_hierarchy.cell_image(8, H0, bump), repeats=1)  # the first render's one-time allocations
header = ("%-6s %-7s %-27s %9s %9s %10s %9s %8s %7s %6s"
          % ("field", "levels", "input (lattice)", "samples", "nodes", "RMS", "edge/RMS",
             "peak MB", "time s", "x ref"))
print(header)
print("-" * len(header))
row = "%-6s %-7d %-27s %9d %9d %10s %9s %8.0f %7.2f %6.2f"
for (name, count), levels in CASES.items():
    hf = H0 / 2 ** (count - 1)
    field = bump if name == "bump" else shock(hf)
    fine_cells = NC * 2 ** (count - 1)
    image = amr_hierarchy.cell_image(fine_cells, hf, field)
    reference, t_ref, mb_ref = render(image)
    band = boundary_band(levels, hf)

    def measured(film):
        error = np.abs(film - reference)
        elsewhere = float(np.sqrt(np.mean(error[~band] ** 2)))
        return "%.3e" % np.sqrt(np.mean(error ** 2)), "%.1f" % (error[band].max() / elsewhere)

    print(row % (name, count, "uniform image (ref)", fine_cells ** 3, fine_cells ** 3, "-", "-",
                 mb_ref, t_ref, 1.0)
          + "   contrast: largest |I - 1| %.3f" % np.abs(reference - 1).max())
    film, t, mb = render(halves(image), hf)
    print(row % ((name, count, "its cells, 2 blocks", fine_cells ** 3, lattice_nodes(hf))
                 + measured(film) + (mb, t, t / t_ref)))
    del image
    amr = amr_hierarchy.overlapping(levels, H0, field)
    samples, median_side = samples_of(amr)
    # The automatic lattice is the median sample's spacing; the finest
    # spacing too where that is another.
    spacings = [("automatic" if abs(median_side - hf) > 1e-12 else "automatic = finest", 0.0)]
    if abs(median_side - hf) > 1e-12:
        spacings.append(("finest", hf))
    for label, spacing in spacings:
        film, t, mb = render(amr, spacing)
        print(row % ((name, count, "AMR (%s)" % label, samples,
                      lattice_nodes(spacing if spacing > 0 else median_side))
                     + measured(film) + (mb, t, t / t_ref)))
    del amr
