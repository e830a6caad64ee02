"""pvbatch test of distributed tracing: films rendered over N MPI ranks, each
tracing through its own piece of a partitioned volume, equal the 1-rank films.

    pvbatch TestSchlierenDistributed.py <Schlieren.so> <work-dir> write
    mpiexec -n N pvbatch TestSchlierenDistributed.py <Schlieren.so> <work-dir> compare

`write` (one rank) saves the volumes as partitioned .pvti files and the
reference films; `compare` renders the same cases on N ranks. The cases: a
strong lens on the corner where pieces meet (rays change owner several times; its
caustic takes the film from 0 to 6 times the background), on every preset,
adaptive and fixed steps, along and across the pieces' cuts, a window on the
lens (its launch follows the columns' bounds), the schlieren bench, the
sampled source traced and perturbed, the interferometer (optical paths carried
between ranks), cell data, masked samples (vtkValidPointMask; filled over
the whole volume as one rank fills it; hidden points in one piece alone send
every piece that way), a film of more vertex rays than one chunk (no rank
holds them all at once), and a volume too small for 4 pieces (a rank with an
empty piece). Volumes of 41 x 37 x 45 points do not divide evenly.
Rectilinear grids (.pvtr): evenly spaced ones, one with decreasing z, are
traced distributed as images are (each rank reads only its piece: 97 points
along z, longer than a piece and its ghosts); stretched ones (161 points
along z, longer than a piece and its 48 curvilinear ghost layers: z
increasing, z decreasing, x and z decreasing; and one 161 points long along
x, cut there, with z decreasing, so that i is reversed; point and cell data)
are read again as pieces with those ghosts and traced distributed too.
Curvilinear grids (.pvts, 33 x 29 x 161 points): one warped inside and on
its k faces, so that the pieces are not boxes and light enters through a
curved face from outside the grid, on every preset along and across the
pieces' cuts (each rank reads only its logical piece and 49 ghost layers);
the same with a masked ball, and with i running down x as well (its
middle cell left-handed: each rank's piece mirrored along i, the mask
filled in the input's order), also long along i and cut there; and one with a collapsed layer past rank 0's
ghosts, which stops every rank with the failing rank's message.
What is not distributed yet renders on rank 0 alone with a warning saying
why, and gives the 1-rank film: stretched grids too small to give every rank
a piece; structured grids too small (those of cell data are traced
distributed: TestCurvilinearOnRanks.py).
Tiny volumes (ParaView's Wavelet source, 4^3 to 12^3 points, too small to
cut: rank 0 traces them whole) on every preset must give the 1-rank film
exactly: rays whose last step ends a round-off past the box are no rank's to
take on. A volume with one negative density at its far corner (in no ghost
layer of rank 0's piece) is refused on every rank, and rank 0's error gives
the failing rank's own message.
Fails by raising: under pvbatch a sys.exit() on rank 0 would leave the other
ranks waiting and get them killed.
"""

import os
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkRectilinearGrid, vtkStructuredGrid
from vtkmodules.vtkIOParallelXML import (vtkXMLPImageDataWriter, vtkXMLPRectilinearGridWriter,
                                         vtkXMLPStructuredGridWriter)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rank_checks import against_one_rank, errors_of, piece_render, write_pieces  # noqa: E402

plugin, work, mode = sys.argv[1], sys.argv[2], sys.argv[3]
ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
print("ranks: %d, mode: %s" % (ranks, mode))
LoadPlugin(plugin, remote=True, ns=globals())

H = 1e-3  # 1 mm cells
BIG = os.path.join(work, "lens.pvti")
SMALL = os.path.join(work, "small.pvti")
BAD = os.path.join(work, "bad_corner.pvti")
MASKED = os.path.join(work, "masked.pvti")
BLANKED = os.path.join(work, "blanked.pvti")
RECT = os.path.join(work, "rect.pvtr")
RECT_DOWN = os.path.join(work, "rect_down.pvtr")
STRETCHED = os.path.join(work, "stretched.pvtr")
CURVED = os.path.join(work, "curved.pvts")
CURVED_MASKED = os.path.join(work, "curved_masked.pvts")
CURVED_LEFT_MASKED = os.path.join(work, "curved_left_masked.pvts")
# Long along i (cut there, so that each piece is mirrored), i down x, masked.
CURVED_LEFT_LONG_I = os.path.join(work, "curved_left_long_i.pvts")
FOLDED = os.path.join(work, "folded.pvts")
CURVED_DIMS = (33, 29, 161)
STRETCHED_DOWN = os.path.join(work, "stretched_down.pvtr")
STRETCHED_DOWN_XZ = os.path.join(work, "stretched_down_xz.pvtr")
# Long along x (cut there), stretched along x, z decreasing: i reversed.
STRETCHED_LONG_X = os.path.join(work, "stretched_long_x.pvtr")
LONG_X_DIMS = (161, 29, 33)
STRETCHED_SMALL = os.path.join(work, "stretched_small.pvtr")
CURVED_SMALL = os.path.join(work, "curved_small.pvts")
SMALL_LENS = (6 * H, 5 * H, 7 * H)
RECT_DIMS = (33, 29, 97)
STRETCHED_DIMS = (33, 29, 161)
RECT_LENS = (16 * H, 14 * H, 48 * H)  # on the 2- and 4-rank cuts along z
CURVED_LENS = (16 * H, 14 * H, 80 * H)  # on the 2- and 4-rank cuts along z
# The cells 24 along x and 16 to 24 along z are where 2, 3 and 4 pieces meet.
LENS = (24 * H, 18 * H, 20 * H)


def bump(x, y, z, centre, sigma, amplitude):
    r2 = (x - centre[0])**2 + (y - centre[1])**2 + (z - centre[2])**2
    g = amplitude * np.exp(-r2 / (2 * sigma**2))
    return np.where(g > 1e-14 * abs(amplitude), g, 0.0)  # quiet far out: bricks to skip


def add_valid_mask(data, inside):
    """vtkValidPointMask on `data`'s points: 0 where `inside` (outside the
    data, as Resample To Image marks it)."""
    valid = numpy_support.numpy_to_vtk((~inside).astype(np.uint8).ravel(), deep=True)
    valid.SetName("vtkValidPointMask")
    data.GetPointData().AddArray(valid)


def write_volume(path, dims, lens, cells, bad_corner=False, masked=False, blanked=False):
    x, y, z = (H * np.arange(d) for d in dims)
    zz, yy, xx = np.meshgrid(z, y, x, indexing="ij")
    rho = (1.2 + bump(xx, yy, zz, lens, 2.5e-3, 12.0) +
           bump(xx, yy, zz, (10 * H, 12 * H, 34 * H), 3e-3, -0.6))
    if bad_corner:
        rho[-1, -1, -1] = -1.0
    image = vtkImageData()
    image.SetDimensions(*dims)
    image.SetSpacing(H, H, H)
    if masked:
        # Outside the data, as Resample To Image marks it: a ball on the
        # cuts where 2, 3 and 4 pieces meet (its fill reaches over them) and
        # a corner; their densities NaN, never read.
        inside = ((xx - 21 * H)**2 + (yy - 18 * H)**2 + (zz - 22 * H)**2 < (6 * H)**2) | (
            (xx > 34 * H) & (yy > 30 * H))
        rho[inside] = np.nan
        add_valid_mask(image, inside)
    if blanked:
        # Hidden points (vtkGhostType HIDDENPOINT) in a corner that one
        # rank's piece holds: the other pieces hold none.
        hidden = (xx - 6 * H)**2 + (yy - 6 * H)**2 + (zz - 6 * H)**2 < (4 * H)**2
        ghosts = numpy_support.numpy_to_vtk((2 * hidden).astype(np.uint8).ravel(), deep=True)
        ghosts.SetName("vtkGhostType")
        image.GetPointData().AddArray(ghosts)
    array = numpy_support.numpy_to_vtk(rho.ravel(), deep=True)
    array.SetName("rho")
    image.GetPointData().AddArray(array)
    if cells:
        c = [H * (np.arange(d - 1) + 0.5) for d in dims]
        zc, yc, xc = np.meshgrid(c[2], c[1], c[0], indexing="ij")
        rc = 1.2 + bump(xc, yc, zc, lens, 2.5e-3, 12.0)
        carray = numpy_support.numpy_to_vtk(rc.ravel(), deep=True)
        carray.SetName("rho_c")
        image.GetCellData().AddArray(carray)
    write_pieces(vtkXMLPImageDataWriter(), image, path)


def write_rectilinear(path, z, dims=RECT_DIMS, lens=RECT_LENS, x=None, masked=False):
    """A rectilinear grid of `dims` points, z coordinates `z` (x too where
    given), as 4 pieces. `masked`: a ball across the 2- and 4-rank cuts
    outside the data."""
    x = H * np.arange(dims[0]) if x is None else x
    y = H * np.arange(dims[1])
    zz, yy, xx = np.meshgrid(z, y, x, indexing="ij")
    rho = 1.2 + bump(xx, yy, zz, lens, 2.5e-3, 12.0)
    grid = vtkRectilinearGrid()
    grid.SetDimensions(*dims)
    for axis, values in zip("XYZ", (x, y, z)):
        getattr(grid, "Set%sCoordinates" % axis)(numpy_support.numpy_to_vtk(values, deep=True))
    array = numpy_support.numpy_to_vtk(rho.ravel(), deep=True)
    array.SetName("rho")
    grid.GetPointData().AddArray(array)
    c = 0.5 * (rho[1:, 1:, 1:] + rho[:-1, :-1, :-1])
    carray = numpy_support.numpy_to_vtk(c.ravel(), deep=True)
    carray.SetName("rho_c")
    grid.GetCellData().AddArray(carray)
    if masked:
        add_valid_mask(grid, (xx - 12 * H)**2 + (yy - 14 * H)**2 + (zz - 50 * H)**2 < (5 * H)**2)
    write_pieces(vtkXMLPRectilinearGridWriter(), grid, path)


def write_curved(path, fold=False, dims=CURVED_DIMS, lens=CURVED_LENS, masked=False,
                 left=False, ball=(12 * H, 14 * H, 80 * H)):
    """A warped structured grid of CURVED_DIMS points as 4 pieces: its k
    layers (the pieces' cuts) bent along x and y, its k faces too, its
    points moved along x inside. `fold`: layer 140 collapsed onto 139 (in
    no ghost layer of rank 0's piece). `masked`: a ball across the 2- and
    4-rank cuts outside the data (centred at `ball`). `left`: i runs down x
    (the middle cell left-handed: traced with i reversed, the mask filled in
    the input's order first)."""
    nx, ny, nz = dims
    x, y, z = (H * np.arange(d) for d in dims)
    zz, yy, xx = np.meshgrid(z, y, x, indexing="ij")
    lx, ly, lz = x[-1], y[-1], z[-1]
    wz = zz + 1.5 * H * np.sin(2 * np.pi * xx / lx) * np.cos(np.pi * yy / ly)
    wx = xx + 1.0 * H * np.sin(np.pi * xx / lx) * np.sin(np.pi * zz / lz)
    if fold:
        wz[140] = wz[139]
    if left:
        wx, yy, wz = (np.ascontiguousarray(v[:, :, ::-1]) for v in (wx, yy, wz))
    points = vtkPoints()
    points.SetData(numpy_support.numpy_to_vtk(
        np.stack([wx.ravel(), yy.ravel(), wz.ravel()], axis=1).copy(), deep=True))
    rho = 1.2 + bump(wx, yy, wz, lens, 2.5e-3, 12.0)
    grid = vtkStructuredGrid()
    grid.SetDimensions(nx, ny, nz)
    grid.SetPoints(points)
    array = numpy_support.numpy_to_vtk(rho.ravel(), deep=True)
    array.SetName("rho")
    grid.GetPointData().AddArray(array)
    c = 0.5 * (rho[1:, 1:, 1:] + rho[:-1, :-1, :-1])
    carray = numpy_support.numpy_to_vtk(c.ravel(), deep=True)
    carray.SetName("rho_c")
    grid.GetCellData().AddArray(carray)
    if masked:
        add_valid_mask(grid, (wx - ball[0])**2 + (yy - ball[1])**2 + (wz - ball[2])**2 < (5 * H)**2)
    write_pieces(vtkXMLPStructuredGridWriter(), grid, path)


CASES = {
    # name: (volume, settings)
    "lens_z": (BIG, dict(ViewAxis="+Z", ScreenDistance=0.3)),
    "lens_x_fixed": (BIG, dict(ViewAxis="+X", ScreenDistance=0.3, Accuracy="Custom",
                               StepSize=0.5)),
    # 8-cell steps across the cuts: lookups 10 cells past a piece's box.
    "lens_x_long": (BIG, dict(ViewAxis="+X", ScreenDistance=0.3, Accuracy="Custom",
                              StepSize=0.5, LongestStep=8.0)),
    "schlieren": (BIG, dict(ViewAxis="+Z", Mode="Schlieren", KnifeEdgeAngle=30.0,
                            ScreenDistance=0.3)),
    "sampled": (BIG, dict(ViewAxis="-Z", Mode="Schlieren", SourceModel="Sampled",
                          Accuracy="Draft", ScreenDistance=0.3)),
    "perturbed": (BIG, dict(ViewAxis="+Z", Mode="Schlieren", SourceModel="Sampled",
                            SourceDirections="Perturbed", SourceShape="Circle",
                            ScreenDistance=0.3)),
    "interferometry": (BIG, dict(ViewAxis="+Z", Mode="Interferometry")),
    "cells": (BIG, dict(ViewAxis="+Y", Density=["CELLS", "rho_c"], ScreenDistance=0.3)),
    "empty_piece": (SMALL, dict(ViewAxis="+Z", ScreenDistance=0.3)),
    # A window on the lens launches light by the columns' bounds, gathered
    # from the pieces as one rank computes them.
    "zoom": (BIG, dict(ViewAxis="+Z", ScreenDistance=0.3, ImageWindow=[0.016, 0.010, 0.032, 0.026],
                       ImageResolution=[48, 48])),
    # More vertex rays than one chunk (CHUNK): traced chunk by chunk, so no
    # rank holds every vertex's exit state at once; and more strips of beams
    # than the halo, so that no rank holds the whole beam mesh.
    "chunks": (BIG, dict(ViewAxis="+Z", ScreenDistance=0.3, ImageResolution=[136, 136])),
    # The other presets across the cuts (their own steps, subdivision and
    # refinement), where the lens's caustic folds the beams.
    "lens_draft": (BIG, dict(ViewAxis="+Z", ScreenDistance=0.3, Accuracy="Draft")),
    "lens_reference": (BIG, dict(ViewAxis="+Z", ScreenDistance=0.3, Accuracy="Reference")),
    # Masked samples filled over the whole volume as on one rank.
    "masked_z": (MASKED, dict(ViewAxis="+Z", ScreenDistance=0.3)),
    "masked_x": (MASKED, dict(ViewAxis="-X", ScreenDistance=0.3, Accuracy="Draft")),
    "blanked": (BLANKED, dict(ViewAxis="+Z", ScreenDistance=0.3, Accuracy="Draft")),
}
CHUNK = 65536
# Rectilinear grids: evenly spaced (the uniform route, distributed), z
# decreasing (traced increasing, its pieces too; masked samples filled in the
# input's order).
RECT_CASES = {
    "rect_z": (RECT, dict(ViewAxis="+Z", ScreenDistance=0.3)),
    "rect_x_long": (RECT, dict(ViewAxis="+X", ScreenDistance=0.3, Accuracy="Custom",
                               StepSize=0.5, LongestStep=8.0)),
    "rect_cells": (RECT, dict(ViewAxis="+Y", Density=["CELLS", "rho_c"], ScreenDistance=0.3)),
    "rect_down_z": (RECT_DOWN, dict(ViewAxis="-Z", Mode="Schlieren", KnifeEdgeAngle=30.0,
                                    ScreenDistance=0.3)),
    "rect_down_x": (RECT_DOWN, dict(ViewAxis="+X", ScreenDistance=0.3)),
}
CASES.update(RECT_CASES)
# Stretched grids: each piece a block of the curvilinear medium one rank
# builds; z decreasing (the middle cell left-handed: i reversed, so the
# pieces are mirrored along x), x and z decreasing (right-handed, nothing
# reversed), point and cell data; z decreasing with masked samples (filled
# over the whole grid in the input's order).
STRETCHED_CASES = {
    "stretched": (STRETCHED, dict(ViewAxis="+Z", ScreenDistance=0.3, Accuracy="Draft")),
    "stretched_down": (STRETCHED_DOWN, dict(ViewAxis="+Z", ScreenDistance=0.3, Accuracy="Draft")),
    "stretched_cells": (STRETCHED, dict(ViewAxis="+Z", ScreenDistance=0.3, Accuracy="Draft",
                                        Density=["CELLS", "rho_c"])),
    "stretched_down_cells_x": (STRETCHED_DOWN, dict(ViewAxis="+X", ScreenDistance=0.3,
                                                    Density=["CELLS", "rho_c"])),
    "stretched_down_xz_cells": (STRETCHED_DOWN_XZ, dict(ViewAxis="-Z", Mode="Schlieren",
                                                        KnifeEdgeAngle=30.0, ScreenDistance=0.3,
                                                        Accuracy="Draft",
                                                        Density=["CELLS", "rho_c"])),
    # Cut along the reversed i: each rank's piece mirrored, its cuts too.
    "stretched_long_x": (STRETCHED_LONG_X, dict(ViewAxis="+X", ScreenDistance=0.3,
                                                Accuracy="Draft")),
    "stretched_long_x_cells": (STRETCHED_LONG_X, dict(ViewAxis="+Z", ScreenDistance=0.3,
                                                      Density=["CELLS", "rho_c"])),
}
CASES.update(STRETCHED_CASES)
# Curvilinear grids: light along z enters through the curved k = 0 face
# (from outside the grid) and crosses the bent cuts; along x, it crosses
# them sideways; every preset.
CURVED_CASES = {
    "curved_z": (CURVED, dict(ViewAxis="+Z", ScreenDistance=0.3)),
    "curved_z_draft": (CURVED, dict(ViewAxis="+Z", ScreenDistance=0.3, Accuracy="Draft")),
    "curved_z_reference": (CURVED, dict(ViewAxis="+Z", ScreenDistance=0.3,
                                        Accuracy="Reference")),
    "curved_x_custom": (CURVED, dict(ViewAxis="+X", ScreenDistance=0.3, Accuracy="Custom",
                                     StepSize=0.5, LongestStep=8.0)),
    "curved_schlieren": (CURVED, dict(ViewAxis="-Z", Mode="Schlieren", KnifeEdgeAngle=30.0,
                                      ScreenDistance=0.3)),
    # Masked samples filled over the whole grid as on one rank.
    "curved_masked": (CURVED_MASKED, dict(ViewAxis="+Z", ScreenDistance=0.3, Accuracy="Draft")),
    "curved_left_masked": (CURVED_LEFT_MASKED, dict(ViewAxis="+Z", ScreenDistance=0.3,
                                                    Accuracy="Draft")),
    "curved_left_long_i": (CURVED_LEFT_LONG_I, dict(ViewAxis="+X", ScreenDistance=0.3,
                                                    Accuracy="Draft")),
}
CASES.update(CURVED_CASES)
# Rendered on rank 0 alone, the warning naming why.
FALLBACKS = {
    "stretched_small": (STRETCHED_SMALL, dict(ViewAxis="+Z", ScreenDistance=0.3),
                        "too small to give every rank a piece"),
    "curved_small": (CURVED_SMALL, dict(ViewAxis="+Z", ScreenDistance=0.3),
                     "too small to give every rank a piece"),
}
CASES.update({name: case[:2] for name, case in FALLBACKS.items()})
# Whose volumes have masked samples.
MASKED_CASES = ["masked_z", "masked_x", "blanked", "rect_down_z", "rect_down_x",
                "stretched_down", "curved_masked", "curved_left_masked", "curved_left_long_i"]
# Whose pieces hold n whole (a curvilinear medium's build, a masked fill).
WHOLE_N = list(STRETCHED_CASES) + list(CURVED_CASES) + MASKED_CASES
TINY = (4, 5, 6, 8, 12)
for _n in TINY:
    for _preset in ("Draft", "Standard", "Reference", "Custom"):
        CASES["tiny_%d_%s" % (_n, _preset)] = (_n, dict(Accuracy=_preset, ImageResolution=[32, 32]))


def source(volume):
    """The partitioned file, or for a number n the Wavelet on n^3 points."""
    if isinstance(volume, int):
        wavelet = Wavelet(WholeExtent=[0, volume - 1] * 3)
        return Calculator(Input=wavelet, ResultArrayName="rho", Function="1.2+RTData*1e-3")
    if volume.endswith(".pvtr"):
        return XMLPartitionedRectilinearGridReader(FileName=[volume])
    if volume.endswith(".pvts"):
        return XMLPartitionedStructuredGridReader(FileName=[volume])
    return XMLPartitionedImageDataReader(FileName=[volume])


traced = [0]  # the last render's vertex rays (TracedRays)


def render(volume, settings):
    reader = source(volume)
    img = SchlierenImage(Input=reader)
    film, rows, held, warnings, traced[0] = piece_render(img, settings)
    Delete(img)
    for proxy in [reader] + ([reader.Input] if isinstance(volume, int) else []):
        Delete(proxy)
    return film, rows, held, warnings


if mode == "write":
    os.makedirs(work, exist_ok=True)
    write_volume(BIG, (41, 37, 45), LENS, True)
    write_volume(SMALL, (25, 10, 10), (12 * H, 5 * H, 5 * H), False)
    # Long enough that the far corner lies past rank 0's 24 ghost layers.
    write_volume(BAD, (41, 37, 73), LENS, False, bad_corner=True)
    write_volume(MASKED, (41, 37, 45), LENS, False, masked=True)
    write_volume(BLANKED, (41, 37, 45), LENS, False, blanked=True)
    z = H * np.arange(RECT_DIMS[2])
    write_rectilinear(RECT, z)
    write_rectilinear(RECT_DOWN, z[::-1].copy(), masked=True)
    k = np.arange(STRETCHED_DIMS[2])
    write_rectilinear(STRETCHED, H * (k + 0.004 * k ** 2), STRETCHED_DIMS)
    write_curved(CURVED)
    write_curved(CURVED_MASKED, masked=True)
    write_curved(CURVED_LEFT_MASKED, masked=True, left=True)
    write_curved(CURVED_LEFT_LONG_I, dims=LONG_X_DIMS, lens=(80 * H, 14 * H, 16 * H), masked=True,
                 left=True, ball=(80 * H, 14 * H, 12 * H))
    write_curved(FOLDED, fold=True)
    write_curved(CURVED_SMALL, dims=(12, 10, 14), lens=SMALL_LENS)
    write_rectilinear(STRETCHED_DOWN, H * (k + 0.004 * k ** 2)[::-1].copy(), STRETCHED_DIMS,
                      masked=True)
    write_rectilinear(STRETCHED_DOWN_XZ, H * (k + 0.004 * k ** 2)[::-1].copy(), STRETCHED_DIMS,
                      x=H * np.arange(STRETCHED_DIMS[0])[::-1].copy())
    write_rectilinear(STRETCHED_LONG_X, H * np.arange(LONG_X_DIMS[2])[::-1].copy(), LONG_X_DIMS,
                      (105 * H, 14 * H, 16 * H), x=H * (k + 0.004 * k ** 2))
    ks = np.arange(14)
    write_rectilinear(STRETCHED_SMALL, H * (ks + 0.02 * ks ** 2), (12, 10, 14), SMALL_LENS)


def refusal(volume):
    """The errors of a render of `volume` on rank 0, and its film's size."""
    reader = XMLPartitionedImageDataReader(FileName=[volume])
    img = SchlierenImage(Input=reader)
    img.Density = ["POINTS", "rho"]
    img.ImageResolution = [16, 16]
    errors = errors_of(img)
    points = servermanager.Fetch(img, 0).GetNumberOfPoints()
    Delete(img)
    Delete(reader)
    return " ".join(errors), points

problems = []
films = {}
for name, (volume, settings) in CASES.items():
    film, rows, held, warnings = render(volume, settings)
    films[name] = film
    line = "%-13s mean %.6f min %.4f max %.4f" % (name, film.mean(), film.min(), film.max())
    if mode != "write":
        ref = np.load(os.path.join(work, "distributed_reference.npz"))[name]
        # Bitwise: each piece's spline coefficients are the whole volume's
        # floats (the prefilter's direct form reaches 13 samples, inside the
        # ghost layers), so every step, refinement decision and pixel is too.
        line += against_one_rank(film, ref, ranks, problems, name)
        if name in FALLBACKS:
            said = " ".join(warnings)
            if "rank 0 alone" not in said or FALLBACKS[name][2] not in said:
                problems.append("%s: not rendered on rank 0 alone for want of %r (%r)" % (
                    name, FALLBACKS[name][2], said[:300]))
            print(line + "; on rank 0 alone: " + said.split("every rank: ")[-1].strip()[:120])
            continue
        if name in WHOLE_N and "rank 0 alone" in " ".join(warnings):
            problems.append("%s: rendered on rank 0 alone (%r)" % (name,
                                                                   " ".join(warnings)[:300]))
        if rows.shape[0] != ranks:
            problems.append("%s: PieceTrace has %d rows for %d ranks" % (name, rows.shape[0], ranks))
        else:
            line += "; rounds %d, handed over %d, bytes sent %d, cells per rank %s, beams %s" % (
                rows[:, 0].max(), rows[:, 1].sum(), rows[:, 3].sum(),
                "/".join(str(int(c)) for c in rows[:, 4]),
                "/".join(str(int(r)) for r in rows[:, 5]))
            # The light crosses the cuts along z (+Z, 2 ranks on) and along x (+X, 4).
            crossing = name in ("lens_z", "schlieren", "sampled", "interferometry", "lens_draft",
                                "lens_reference", "curved_z", "curved_z_draft",
                                "curved_z_reference", "curved_schlieren", "stretched_down",
                                "stretched_cells", "stretched_down_xz_cells",
                                "stretched_long_x", "masked_z") or (
                name == "lens_x_fixed" and ranks >= 4)
            if crossing and rows[:, 1].sum() == 0:
                problems.append("%s: no ray was handed over" % name)
            if rows[:, 6].max() > CHUNK or (name == "chunks" and traced[0] <= CHUNK):
                problems.append("%s: a rank held %d exit states at once (%d vertex rays)" % (
                    name, rows[:, 6].max(), traced[0]))
            # Local beams: a rank holds its own strips of the beam mesh and a
            # halo, not the whole mesh (its vertices are TracedRays here).
            if name == "chunks" and ranks > 1 and rows[:, 7].max() > 0.75 * traced[0]:
                problems.append("chunks: a rank held %d of the mesh's %d vertices" % (
                    rows[:, 7].max(), traced[0]))
            if name == "lens_z" and ranks >= 4 and rows[:, 0].max() < 3:
                problems.append("lens_z: no ray changed owner twice on %d ranks" % ranks)
            # Each rank deposits the beams of its own strips of the lattice:
            # every rank some, none all of them.
            if rows[:, 5].min() <= 0 or (ranks > 1 and (rows[:, 5] >= rows[:, 5].sum()).any()):
                problems.append("%s: beams deposited per rank %s" % (
                    name, "/".join(str(int(r)) for r in rows[:, 5])))
            if (name == "empty_piece" or isinstance(volume, int)) and ranks >= 4 and (
                    rows[:, 4] > 0).all():
                problems.append("empty_piece: every rank has cells on %d ranks" % ranks)
        # Each piece built slab by slab from its arrays, as one rank builds:
        # no n held whole, the float coefficients' 4.4 bytes a sample at the
        # peak (n read whole as doubles with the density was 20.4).
        if held.shape[0] != ranks:
            problems.append("%s: PieceMemory has %d rows for %d ranks" % (name, held.shape[0],
                                                                          ranks))
        else:
            mine = held[:, 0] > 0
            # A stretched or curvilinear grid's pieces hold n whole (the
            # curvilinear medium's build).
            whole_n = held[mine, 1] != (held[mine, 0] if name in WHOLE_N else 0)
            # A valid-sample mask is read as doubles too (8 bytes a sample).
            bytes_cap = (4.4 if name not in WHOLE_N else 150.0) + (
                8.0 if name in MASKED_CASES else 0.0)
            if not mine.any() or whole_n.any() or (held[mine, 2] > bytes_cap + 1e-9).any():
                problems.append("%s: pieces not built slab by slab (samples, held whole, bytes "
                                "a sample: %s)" % (name, held.tolist()))
            line += "; piece bytes a sample %s" % "/".join("%.1f" % b for b in held[mine, 2])
            # Each rank read only its piece and ghosts: 97 points along z
            # are more than any piece's 48 cells and 24 ghost layers (161
            # more than 80 cells and 48 for the stretched grids).
            dims = (LONG_X_DIMS if name.startswith("stretched_long_x") or
                    name == "curved_left_long_i" else
                    STRETCHED_DIMS if name in STRETCHED_CASES else
                    CURVED_DIMS if name in CURVED_CASES else RECT_DIMS)
            if "CELLS" in settings.get("Density", []):
                dims = tuple(d - 1 for d in dims)
            if (name in RECT_CASES or name in STRETCHED_CASES or name in CURVED_CASES) and (
                    held[:, 0] >= float(np.prod(dims))).any():
                problems.append("%s: a rank read the whole grid (samples per rank %s)" % (
                    name, "/".join(str(int(v)) for v in held[:, 0])))
            line += "; samples per rank %s" % "/".join(str(int(v)) for v in held[:, 0])
    print(line)

print("(errors about a negative density are expected next)")
message, points = refusal(BAD)
print("bad corner: %s" % message.strip()[:400])
if "in array 'rho' is -1" not in message or points != 0:
    problems.append("bad corner: no error naming the negative density, or a film of %d points"
                    % points)
if ranks >= 2 and ("could not render its piece: refractive index: density" not in message
                   or "see its error" in message):
    problems.append("bad corner: rank 0 does not give the failing rank's own message")

# A collapsed layer of a curvilinear grid, in one rank's piece only: every
# rank stops, with that rank's message (rank 0 with its own on one rank).
reader = XMLPartitionedStructuredGridReader(FileName=[FOLDED])
img = SchlierenImage(Input=reader)
img.Density = ["POINTS", "rho"]
img.ImageResolution = [16, 16]
said = " ".join(errors_of(img))
points = img.GetClientSideObject().GetOutputDataObject(0).GetNumberOfPoints()
Delete(img)
Delete(reader)
print("folded: %s" % said.strip()[:300])
if "0, 0, 139) is degenerate or left-handed" not in said or points != 0:
    problems.append("folded: no error naming the collapsed cell (0, 0, 139), or a film of %d points "
                    "(%r)" % (points, said[:300]))
if ranks >= 2 and "could not render its piece" not in said:
    problems.append("folded: rank 0 does not give the failing rank's message (%r)" % said[:300])

if mode == "write":
    np.savez(os.path.join(work, "distributed_reference.npz"), **films)
    print("wrote the references")
elif ranks < 2:
    problems.append("expected at least 2 ranks, got %d" % ranks)
if problems:
    raise RuntimeError("; ".join(problems))
if mode != "write":
    print("the %d-rank films equal the 1-rank films" % ranks)
