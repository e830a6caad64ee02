"""Reconstruction of unstructured input, measured: a Gaussian bump of density
sampled (a) on a uniform image, (b) on a jittered tetrahedral mesh with the
same number of points, (c) on the same mesh's hexahedra graded 20:1 toward a
wall, (p) on a polyhedral mesh (hexahedra split in 8 over the middle, the
cells beside them polyhedra, as snappyHexMesh refines); each rendered as a
shadowgraph at 0.5 m, against the same field on a 4x finer image (the
reference). (b), (c) and (p) go through the filter's own reconstruction
(moving least squares, then the spline) and, for comparison, through
Resample To Image (linear) at the same lattice. Prints RMS errors in units
of the undisturbed irradiance, and the largest within 2 cells of a
tetrahedral block boundary (or of the polyhedral mesh's refinement
boundary) against the RMS elsewhere. (e) a 2-level
vtkOverlappingAMR (ratio 2, the fine level over the middle half or quarter,
cell data) against the same reference, with the largest error within 3 fine
cells of the level boundary against the RMS elsewhere, on the automatic
lattice and on lattices at the fine and the coarse spacing. Figures only:
nothing is asserted.

    pvpython --force-offscreen-rendering Benchmarks/unstructured.py <Schlieren.so>
"""

import os
import sys
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkFiltersCore import vtkAppendFilter

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import amr_hierarchy  # noqa: E402
import refined_mesh  # noqa: E402

LoadPlugin(sys.argv[1], ns=globals())
N = 33          # points per axis of the coarse samples
SIDE = 0.1      # m
RES = [256, 256]


def density(x, y, z):
    r2 = ((x - 0.5 * SIDE) ** 2 + (y - 0.5 * SIDE) ** 2 + (z - 0.5 * SIDE) ** 2)
    return 1.2 + 0.6 * np.exp(-r2 / (2 * (0.12 * SIDE) ** 2))


def set_rho(ds):
    pts = (numpy_support.vtk_to_numpy(ds.GetPoints().GetData())
           if hasattr(ds, "GetPoints") and ds.GetPoints() else None)
    if pts is None:
        n = ds.GetNumberOfPoints()
        pts = np.array([ds.GetPoint(i) for i in range(n)])
    rho = numpy_support.numpy_to_vtk(density(pts[:, 0], pts[:, 1], pts[:, 2]), deep=True)
    rho.SetName("rho")
    ds.GetPointData().AddArray(rho)
    return ds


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


def tets(jitter, seed=3):
    tri = vtkDataSetTriangleFilter()
    tri.SetInputData(image(N))
    tri.Update()
    ug = tri.GetOutput()
    pts = numpy_support.vtk_to_numpy(ug.GetPoints().GetData())
    rng = np.random.default_rng(seed)
    h = SIDE / (N - 1)
    inner = np.all((pts > 1e-9) & (pts < SIDE - 1e-9), axis=1)
    pts[inner] += rng.uniform(-jitter * h, jitter * h, size=(inner.sum(), 3))
    ug.GetPoints().Modified()
    return set_rho(ug)


def graded(structured=False):
    """Hexahedra graded 20:1 toward the wall y = 0 (a geometric progression);
    `structured`: the rectilinear grid itself, point data on its points."""
    from vtkmodules.vtkCommonDataModel import vtkRectilinearGrid
    rg = vtkRectilinearGrid()
    rg.SetDimensions(N, N, N)
    ratio = 20.0 ** (1.0 / (N - 2))
    widths = ratio ** np.arange(N - 1)
    ys = np.concatenate([[0], np.cumsum(widths)]) / widths.sum() * SIDE
    even = np.linspace(0, SIDE, N)
    for setter, values in ((rg.SetXCoordinates, even), (rg.SetYCoordinates, ys),
                           (rg.SetZCoordinates, even)):
        setter(numpy_support.numpy_to_vtk(values, deep=True))
    if structured:
        z, y, x = np.meshgrid(even, ys, even, indexing="ij")
        rho = numpy_support.numpy_to_vtk(density(x, y, z).ravel(), deep=True)
        rho.SetName("rho")
        rg.GetPointData().AddArray(rho)
        return rg
    app = vtkAppendFilter()  # as an unstructured grid of hexahedra
    app.SetInputData(rg)
    app.Update()
    return set_rho(app.GetOutput())


def blocks():
    """The image's samples as 4 blocks (quadrants in x and y), the second
    overlapping the first by 2 cells whose copies it blanks (hidden cells and
    points), as an overset grid would."""
    from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet, vtkDataSetAttributes
    from vtkmodules.vtkCommonCore import vtkUnsignedCharArray
    h = SIDE / (N - 1)
    half = (N - 1) // 2
    mb = vtkMultiBlockDataSet()
    ranges = [((0, half), (0, half)), ((half - 2, N - 1), (0, half)),
              ((0, half), (half, N - 1)), ((half, N - 1), (half, N - 1))]
    for b, ((i0, i1), (j0, j1)) in enumerate(ranges):
        img = vtkImageData()
        img.SetExtent(i0, i1, j0, j1, 0, N - 1)
        img.SetSpacing(h, h, h)
        set_rho(img)
        if b == 1:  # blank the overlap's cells and its points left of the seam
            cells = vtkUnsignedCharArray()
            cells.SetName(vtkDataSetAttributes.GhostArrayName())
            cells.SetNumberOfTuples(img.GetNumberOfCells())
            for c in range(img.GetNumberOfCells()):  # cells run x fastest
                i = i0 + c % (i1 - i0)
                cells.SetValue(c, vtkDataSetAttributes.HIDDENCELL if i < half else 0)
            img.GetCellData().AddArray(cells)
        mb.SetBlock(b, img)
    return mb


def render(source, association="POINTS", **kw):
    f = SchlierenImage(Input=source)
    f.Density = [association, "rho"]
    f.Mode = "Shadowgraph"
    f.ScreenDistance = 0.5
    f.ImageResolution = RES
    for k, v in kw.items():
        setattr(f, k, v)
    start = time.time()
    f.UpdatePipeline()
    elapsed = time.time() - start
    d = servermanager.Fetch(f)
    a = numpy_support.vtk_to_numpy(d.GetPointData().GetArray("Irradiance")).reshape(RES[1], RES[0])
    Delete(f)
    return a, elapsed


def producer(ds):
    p = PVTrivialProducer()
    p.GetClientSideObject().SetOutput(ds)
    return p


reference, _ = render(producer(image(4 * (N - 1) + 1)))
rms = lambda a: float(np.sqrt(np.mean((a - reference) ** 2)))
uniform, t_u = render(producer(image(N)))
print("reference: %d^3 image; each case %d^3 samples or their mesh, %d x %d film, screen 0.5 m"
      % (4 * (N - 1) + 1, N, RES[0], RES[1]))
print("%-34s %12s %8s" % ("case", "RMS error", "time s"))
print("%-34s %12.3e %8.2f" % ("(a) uniform image", rms(uniform), t_u))
for name, mesh in (("(b) jittered tetrahedra", tets(0.25)), ("(c) hexahedra graded 20:1", graded())):
    src = producer(mesh)
    smooth, t_s = render(src)
    cubic, t_c = render(src, ReconstructionDegree=3)
    resampled = ResampleToImage(Input=src)
    resampled.SamplingDimensions = [N, N, N]
    linear, t_l = render(resampled)
    print("%-34s %12.3e %8.2f" % (name + ", reconstructed", rms(smooth), t_s))
    print("%-34s %12.3e %8.2f" % (name + ", degree 3", rms(cubic), t_c))
    print("%-34s %12.3e %8.2f" % (name + ", Resample To Image", rms(linear), t_l))
# (p) polyhedra: 24^3 hexahedra, the middle 12^3 split in 8. Against the
# uniform image of as many samples (the cube root of its point count,
# rounded), and the largest error within 2 coarse cells of the split region's
# outline (seen along z) against the RMS elsewhere.
poly, polyhedra = refined_mesh.split_hex(24, 6, 18, SIDE)
set_rho(poly)
same = int(round(poly.GetNumberOfPoints() ** (1.0 / 3.0)))
as_image, t_i = render(producer(image(same)))
print("(p) polyhedral mesh: %d points, %d cells, %d polyhedra; the uniform image of %d^3: "
      "RMS %.3e" % (poly.GetNumberOfPoints(), poly.GetNumberOfCells(), polyhedra, same,
                    rms(as_image)))
src = producer(poly)
w = (np.arange(RES[0]) + 0.5) / RES[0] * SIDE
inside = (w > 0.25 * SIDE - 2 * SIDE / 24) & (w < 0.75 * SIDE + 2 * SIDE / 24)
edge = (np.abs(w - 0.25 * SIDE) < 2 * SIDE / 24) | (np.abs(w - 0.75 * SIDE) < 2 * SIDE / 24)
outline = (edge[None, :] & inside[:, None]) | (edge[:, None] & inside[None, :])


def at_outline(film):
    """The RMS error within the band, outside it, and the band's largest
    error over the RMS outside."""
    err = np.abs(film - reference)
    rest = np.sqrt(np.mean(err[~outline] ** 2))
    return np.sqrt(np.mean(err[outline] ** 2)), rest, err[outline].max() / rest


print("    the image itself at the outline: RMS %.2e there, %.2e elsewhere, largest %.2f x"
      % at_outline(as_image))
resampled = ResampleToImage(Input=src)
resampled.SamplingDimensions = [same, same, same]
for label, film, t in (("reconstructed",) + render(src),
                       ("degree 3",) + render(src, ReconstructionDegree=3),
                       ("Resample To Image",) + render(resampled)):
    print("%-34s %12.3e %8.2f  (%.2f x the image's; at the outline: RMS %.2e there, %.2e "
          "elsewhere, largest %.2f x)" % (("(p) polyhedra, " + label, rms(film), t,
                                           rms(film) / rms(as_image)) + at_outline(film)))

# (c) on lattices coarser and finer than the automatic one (the median
# sample's spacing, about SIDE / 48 here).
graded_src = producer(graded())
for degree in (2, 3):
    for cells in (24, 32, 48, 64):
        film, t = render(graded_src, ReconstructionDegree=degree,
                         ReconstructionSpacing=SIDE / cells)
        print("(c) degree %d, lattice spacing SIDE / %d: RMS %.3e (%.2f x the image's), %.2f s"
              % (degree, cells, rms(film), rms(film) / rms(uniform), t))

# (c)'s samples as they are, a stretched rectilinear grid (the structured
# route, no reconstruction): what the graded samples themselves allow.
structured, t_r = render(producer(graded(structured=True)))
print("%-34s %12.3e %8.2f" % ("(c) as a rectilinear grid", rms(structured), t_r))

# (d) 4 blocks, one overlapping with blanking: the same samples as (a).
four, t_b = render(producer(blocks()))
print("%-34s %12.3e %8.2f" % ("(d) 4 blocks, overlap blanked", rms(four), t_b))
# Lines at the seams: the largest difference, within 2 cells of the seams
# x = y = SIDE / 2, from the same samples as one unstructured leaf, against
# that leaf's RMS error everywhere.
app = vtkAppendFilter()
app.SetInputData(image(N))
app.Update()
one, _ = render(producer(app.GetOutput()))
u = (np.arange(RES[0]) + 0.5) / RES[0] * SIDE
near = np.abs(u - 0.5 * SIDE) < 2 * SIDE / (N - 1)
seam = near[None, :] | near[:, None]
print("(d) one leaf of the same samples: RMS %.3e; the blocks differ from it by at most %.3e "
      "within 2 cells of the seams (%.2f of that RMS)"
      % (rms(one), np.abs(four - one)[seam].max(), np.abs(four - one)[seam].max() / rms(one)))


def amr(fine_lo, fine_cells):
    """N - 1 coarse cells per side over the cube, the fine level (twice the
    resolution) over the box given in fine cells, blanked as VTK blanks AMR."""
    nc = N - 1
    return amr_hierarchy.overlapping([[([0, 0, 0], [nc] * 3)], [(fine_lo, fine_cells)]],
                                     SIDE / nc, density)


# (e) AMR. The same field on a uniform image at the fine spacing first.
hf = SIDE / (2 * (N - 1))
fine_uniform, t_fu = render(producer(image(2 * (N - 1) + 1)))
print("(e) uniform image at the AMR's fine spacing (%d^3): RMS %.3e, %.2f s"
      % (2 * (N - 1) + 1, rms(fine_uniform), t_fu))
for name, lo, cells in (("middle half", [(N - 1) // 2] * 3, [N - 1] * 3),
                        ("middle quarter", [3 * (N - 1) // 4] * 3, [(N - 1) // 2] * 3)):
    b0, b1 = lo[0] * hf, (lo[0] + cells[0]) * hf
    across = (u > b0 - 3 * hf) & (u < b1 + 3 * hf)
    edge = (np.abs(u - b0) < 3 * hf) | (np.abs(u - b1) < 3 * hf)
    band = (edge[None, :] & across[:, None]) | (edge[:, None] & across[None, :])
    coarse = (N - 1) ** 3 - (cells[0] // 2) ** 3
    print("(e) fine level over the %s: %d coarse + %d fine samples" % (name, coarse, cells[0] ** 3))
    for label, spacing in (("automatic", 0.0), ("fine", hf), ("coarse", 2 * hf)):
        film, t = render(producer(amr(lo, cells)), "CELLS", ReconstructionSpacing=spacing)
        err = np.abs(film - reference)
        elsewhere = float(np.sqrt(np.mean(err[~band] ** 2)))
        print("    lattice %-9s RMS %.3e (%.1f x the fine image's), at the level boundary %.3e "
              "= %.1f x the RMS elsewhere, %.2f s"
              % (label, rms(film), rms(film) / rms(fine_uniform), err[band].max(),
                 err[band].max() / elsewhere, t))
    err = np.abs(fine_uniform - reference)
    print("    the fine image in the same band: %.1f x its RMS elsewhere"
          % (err[band].max() / np.sqrt(np.mean(err[~band] ** 2))))
