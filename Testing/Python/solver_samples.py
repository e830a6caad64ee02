"""Tiny solver outputs written from numpy, in each solver's own file format, for
TestSolverReaders.py and the input pages of the user guide: an OpenFOAM case
(whole and decomposed), a Fluent ASCII case and data file, PLOT3D grid and
solution files, a Tecplot ASCII file as SU2 writes it and an AMReX plotfile.

Every sample is the same flow: a density step along x, smooth over a few
cells (rho = RHO0 + DRHO * s((x - x_step) / WIDTH), s a logistic from 0 to 1),
in a box LX x LY x LZ viewed along z, so that its schlieren edge lies at
x = x_step on the film.
"""

import os

import numpy as np

LX, LY, LZ = 1.0, 0.5, 0.1
RHO0, DRHO, WIDTH = 1.2, 0.6, 0.03
R_AIR = 287.05


def density(x, x_step):
    return RHO0 + DRHO / (1.0 + np.exp(-(x - x_step) / WIDTH))


def lattice(n, lo=(0.0, 0.0, 0.0), hi=(LX, LY, LZ)):
    """Nodes of an n[0] x n[1] x n[2]-cell box, x fastest: (N, 3)."""
    axes = [np.linspace(lo[a], hi[a], n[a] + 1) for a in range(3)]
    z, y, x = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()])


def hex_faces(n):
    """Faces of an n-cell box as OpenFOAM orders them: internal faces by owner
    (upper triangular), then the boundary's. Each face is (nodes, owner,
    neighbour or -1); nodes run so that the normal points out of the owner."""
    nx, ny, nz = n

    def node(i, j, k):
        return i + (nx + 1) * (j + (ny + 1) * k)

    def cell(i, j, k):
        return i + nx * (j + ny * k)

    def face(i, j, k, axis):
        """The face normal to +axis on the low side of node (i, j, k)."""
        if axis == 0:
            return [node(i, j, k), node(i, j + 1, k), node(i, j + 1, k + 1), node(i, j, k + 1)]
        if axis == 1:
            return [node(i, j, k), node(i, j, k + 1), node(i + 1, j, k + 1), node(i + 1, j, k)]
        return [node(i, j, k), node(i + 1, j, k), node(i + 1, j + 1, k), node(i, j + 1, k)]

    internal, boundary = [], []
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                c = cell(i, j, k)
                if i + 1 < nx:
                    internal.append((face(i + 1, j, k, 0), c, cell(i + 1, j, k)))
                if j + 1 < ny:
                    internal.append((face(i, j + 1, k, 1), c, cell(i, j + 1, k)))
                if k + 1 < nz:
                    internal.append((face(i, j, k + 1, 2), c, cell(i, j, k + 1)))
    for k in range(nz):
        for j in range(ny):
            boundary.append((face(0, j, k, 0)[::-1], cell(0, j, k), -1))
            boundary.append((face(nx, j, k, 0), cell(nx - 1, j, k), -1))
    for k in range(nz):
        for i in range(nx):
            boundary.append((face(i, 0, k, 1)[::-1], cell(i, 0, k), -1))
            boundary.append((face(i, ny, k, 1), cell(i, ny - 1, k), -1))
    for j in range(ny):
        for i in range(nx):
            boundary.append((face(i, j, 0, 2)[::-1], cell(i, j, 0), -1))
            boundary.append((face(i, j, nz, 2), cell(i, j, nz - 1), -1))
    return internal, boundary


def cell_centres(n, lo=(0.0, 0.0, 0.0), hi=(LX, LY, LZ)):
    axes = [lo[a] + (np.arange(n[a]) + 0.5) * (hi[a] - lo[a]) / n[a] for a in range(3)]
    z, y, x = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
    return x.ravel(), y.ravel(), z.ravel()


# OpenFOAM ---------------------------------------------------------------------

FOAM_HEADER = """FoamFile
{
    version     2.0;
    format      ascii;
    class       %s;
    location    "%s";
    object      %s;
}
"""


def _foam_file(path, cls, location, body):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(FOAM_HEADER % (cls, location, os.path.basename(path)) + body)


def _foam_list(values, fmt):
    return "%d\n(\n%s\n)\n" % (len(values), "\n".join(fmt(v) for v in values))


def _write_poly_mesh(root, points, faces, patches, n_cells):
    """patches: [(name, type, n_faces, extra dictionary lines)] in face order."""
    mesh = os.path.join(root, "constant", "polyMesh")
    _foam_file(os.path.join(mesh, "points"), "vectorField", "constant/polyMesh",
               _foam_list(points, lambda p: "(%.9g %.9g %.9g)" % tuple(p)))
    _foam_file(os.path.join(mesh, "faces"), "faceList", "constant/polyMesh",
               _foam_list([f[0] for f in faces], lambda f: "4(%d %d %d %d)" % tuple(f)))
    n_internal = sum(1 for f in faces if f[2] >= 0)
    _foam_file(os.path.join(mesh, "owner"), "labelList", "constant/polyMesh",
               _foam_list([f[1] for f in faces], str))
    _foam_file(os.path.join(mesh, "neighbour"), "labelList", "constant/polyMesh",
               _foam_list([f[2] for f in faces if f[2] >= 0], str))
    start, entries = n_internal, []
    for name, kind, count, extra in patches:
        entries.append("    %s\n    {\n        type %s;\n%s        nFaces %d;\n"
                       "        startFace %d;\n    }\n" % (name, kind, extra, count, start))
        start += count
    _foam_file(os.path.join(mesh, "boundary"), "polyBoundaryMesh", "constant/polyMesh",
               "%d\n(\n%s)\n" % (len(patches), "".join(entries)))


def _write_foam_fields(root, time, fields, patches):
    """fields: {name: (dimensions, cell values, {patch: values or None})}."""
    for name, (dims, values, patch_values) in fields.items():
        body = "dimensions %s;\ninternalField nonuniform List<scalar>\n%s;\nboundaryField\n{\n" % (
            dims, _foam_list(values, lambda v: "%.9g" % v))
        for patch, kind, _, _ in patches:
            given = patch_values.get(patch)
            if given is None:
                body += "    %s { type zeroGradient; }\n" % patch
            else:
                body += "    %s\n    {\n        type %s;\n        value nonuniform List<scalar>\n" \
                        "%s;\n    }\n" % (patch, kind, _foam_list(given, lambda v: "%.9g" % v))
        _foam_file(os.path.join(root, time, name), "volScalarField", time, body + "}\n")


def _write_control_dict(root):
    _foam_file(os.path.join(root, "system", "controlDict"), "dictionary", "system",
               "application rhoCentralFoam;\nstartFrom startTime;\nstartTime 0;\n"
               "stopAt endTime;\nendTime 1;\ndeltaT 0.01;\nwriteControl timeStep;\n"
               "writeInterval 50;\n")


def foam_fields(x, x_step, normalised):
    """rho, p and T of the step, in SI units or rhoCentralFoam's normalised ones
    (p = 1 and T = 1 upstream, R = 1/1.4: rho = 1.4 upstream)."""
    rho = density(x, x_step)
    if normalised:
        rho = rho * 1.4 / RHO0
        p = np.ones_like(rho)
        return rho, p, p / (rho / 1.4)
    p = np.full_like(rho, 101325.0)
    return rho, p, p / (rho * R_AIR)


def write_openfoam(root, n, steps, normalised=True, processors=1):
    """An OpenFOAM case: one time directory per (time, x_step) in steps, the
    mesh whole (processors 1) or decomposed along x into processor0..N-1."""
    os.makedirs(root, exist_ok=True)
    open(os.path.join(root, os.path.basename(root) + ".foam"), "w").close()
    _write_control_dict(root)
    nx, ny, nz = n
    if processors > 1:
        # decomposePar leaves the whole mesh in the case, where the reader looks first.
        internal, boundary = hex_faces(n)
        _write_poly_mesh(root, lattice(n), internal + boundary,
                         [("walls", "wall", len(boundary), "")], nx * ny * nz)
    cuts = np.linspace(0, nx, processors + 1).round().astype(int)
    for proc in range(processors):
        i0, i1 = cuts[proc], cuts[proc + 1]
        sub = (i1 - i0, ny, nz)
        lo = (LX * i0 / nx, 0.0, 0.0)
        hi = (LX * i1 / nx, LY, LZ)
        internal, boundary = hex_faces(sub)
        # Boundary faces of the sub-box come in pairs (low, high) along x first:
        # the low x side touches the previous processor, the high the next.
        low_x = [f for idx, f in enumerate(boundary[:2 * ny * nz]) if idx % 2 == 0]
        high_x = [f for idx, f in enumerate(boundary[:2 * ny * nz]) if idx % 2 == 1]
        others = boundary[2 * ny * nz:]
        walls = others + (low_x if proc == 0 else []) + (high_x if proc == processors - 1 else [])
        patches = [("walls", "wall", len(walls), "")]
        faces = internal + walls
        neighbours = []
        if proc > 0:
            neighbours.append((proc - 1, low_x, -1))
        if proc < processors - 1:
            neighbours.append((proc + 1, high_x, +1))
        for other, side, _ in neighbours:
            patches.append(("procBoundary%dto%d" % (proc, other), "processor", len(side),
                            "        inGroups List<word> 1(processor);\n"
                            "        matchTolerance 0.0001;\n"
                            "        myProcNo %d;\n        neighbProcNo %d;\n" % (proc, other)))
            faces += side
        case = root if processors == 1 else os.path.join(root, "processor%d" % proc)
        if processors > 1:
            _write_control_dict(case)
        _write_poly_mesh(case, lattice(sub, lo, hi), faces, patches, sub[0] * sub[1] * sub[2])
        x, _, _ = cell_centres(sub, lo, hi)
        dx = LX / nx
        for time, x_step in steps:
            values = foam_fields(x, x_step, normalised)
            fields = {}
            for name, dims, k in (("rho", "[1 -3 0 0 0 0 0]", 0), ("p", "[1 -1 -2 0 0 0 0]", 1),
                                  ("T", "[0 0 0 1 0 0 0]", 2)):
                per_patch = {}
                for other, side, sign in neighbours:
                    # The neighbour's cells across the face: one cell further along x.
                    xs = np.array([x[f[1]] for f in side]) + sign * dx
                    per_patch["procBoundary%dto%d" % (proc, other)] = foam_fields(
                        xs, x_step, normalised)[k]
                fields[name] = (dims, values[k], per_patch)
            _write_foam_fields(case, time, fields, patches)


# Fluent -----------------------------------------------------------------------

def write_fluent(path, n, x_step, species=None):
    """A Fluent ASCII case (.cas) and data (.dat) file: hexahedra in one fluid
    zone, cell data DENSITY, PRESSURE, TEMPERATURE (SI) and, with species
    {name: mass fractions}, the species' Y arrays."""
    internal, boundary = hex_faces(n)
    points = lattice(n)
    n_cells = n[0] * n[1] * n[2]
    faces = internal + boundary
    with open(path + ".cas", "w") as f:
        f.write('(0 "tiny step, written from numpy")\n(2 3)\n')
        if species:
            f.write("(37 (\n(species (names (%s)))\n))\n" % " ".join(species))
        f.write("(10 (0 1 %x 0 3))\n" % len(points))
        f.write("(10 (1 1 %x 1 3)(\n%s\n))\n" % (
            len(points), "\n".join("%.9g %.9g %.9g" % tuple(p) for p in points)))
        f.write("(12 (0 1 %x 0))\n(12 (2 1 %x 1 4))\n" % (n_cells, n_cells))
        f.write("(13 (0 1 %x 0))\n" % len(faces))

        # 1-based hexadecimal nodes and cells, c1 = 0 on walls; the reader orders
        # each hexahedron's nodes from its faces.
        def lines(chunk):
            return "\n".join("%x %x %x %x %x %x" % (tuple(v + 1 for v in nodes) + tuple(
                [(c + 1), (nb + 1)])) for nodes, c, nb in chunk)

        f.write("(13 (3 1 %x 2 4)(\n%s\n))\n" % (len(internal), lines(internal)))
        f.write("(13 (4 %x %x 3 4)(\n%s\n))\n" % (len(internal) + 1, len(faces),
                                                   lines(boundary)))
        f.write("(39 (2 fluid fluid)())\n(39 (3 interior default-interior)())\n"
                "(39 (4 wall walls)())\n")
    x, _, _ = cell_centres(n)
    rho = density(x, x_step)
    p = np.full_like(rho, 101325.0)
    sections = [(101, rho), (1, p), (3, p / (rho * R_AIR))]
    for k, (name, y) in enumerate((species or {}).items()):
        sections.append((200 + k, np.broadcast_to(y, rho.shape)))
    with open(path + ".dat", "w") as f:
        for sub, values in sections:
            f.write("(300 (%d 2 1 0 0 1 %d)(\n%s\n))\n" % (
                sub, n_cells, "\n".join("%.9g" % v for v in values)))


# PLOT3D -----------------------------------------------------------------------

def write_plot3d(stem, blocks, x_step, gamma=1.4, blanked_density=None, write_iblank=True,
                 ascii=False):
    """Multi-grid 3D PLOT3D files, whole-file binary (little endian, no Fortran
    records) or ASCII: stem.xyz (x, y, z, then IBlank) and stem.q (the Q
    variables, normalised: rho / rho_inf with rho_inf = RHO0, the fluid at rest).
    blocks: [(n nodes per axis, lo, hi, iblank function of x, y or None)];
    blanked_density: the normalised density at blanked nodes (else the step's);
    write_iblank False: IBlank 1 everywhere (the same densities)."""
    mode = "w" if ascii else "wb"

    def put(f, values, kind):
        values = np.asarray(values, dtype="<i4" if kind == "i" else "<f4").ravel()
        if ascii:
            f.write(" ".join(("%d" if kind == "i" else "%.9g") % v for v in values) + "\n")
        else:
            values.tofile(f)

    with open(stem + ".xyz", mode) as g, open(stem + ".q", mode) as q:
        for f in (g, q):
            put(f, [len(blocks)], "i")
            put(f, [b[0] for b in blocks], "i")
        for shape, lo, hi, blank in blocks:
            axes = [np.linspace(lo[a], hi[a], shape[a]) for a in range(3)]
            z, y, x = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
            for c in (x, y, z):
                put(g, c, "f")
            ib = np.ones(x.shape, dtype="<i4") if blank is None else blank(x, y).astype("<i4")
            put(g, ib if write_iblank else np.ones_like(ib), "i")
            put(q, [0.5, 0.0, 1e6, 0.0], "f")  # Mach, alpha, Re, time
            rho = density(x, x_step) / RHO0
            if blanked_density is not None:
                rho[ib == 0] = blanked_density
            energy = 1.0 / (gamma * (gamma - 1.0)) * np.ones_like(rho)  # p = 1/gamma
            for c in (rho, 0 * rho, 0 * rho, 0 * rho, energy):
                put(q, c, "f")


# Tecplot ASCII (SU2's TECPLOT_ASCII output) -------------------------------------

def write_tecplot(path, n, x_step):
    """A Tecplot ASCII file as SU2 writes its volume solution: x, y, z and
    Density, Pressure, Temperature at the nodes, FEBRICK elements."""
    points = lattice(n)
    nx, ny, nz = n
    rho = density(points[:, 0], x_step)
    with open(path, "w") as f:
        f.write('TITLE = "Visualization of the volumetric solution"\n')
        f.write('VARIABLES = "x","y","z","Density","Pressure","Temperature","Mach"\n')
        f.write("ZONE NODES= %d, ELEMENTS= %d, DATAPACKING=POINT, ZONETYPE=FEBRICK\n" % (
            len(points), nx * ny * nz))
        for pt, r in zip(points, rho):
            f.write("%.9g %.9g %.9g %.9g %.9g %.9g 0\n" % (pt[0], pt[1], pt[2], r, 101325.0,
                                                            101325.0 / (r * R_AIR)))
        for k in range(nz):
            for j in range(ny):
                for i in range(nx):
                    corners = ((i, j, k), (i + 1, j, k), (i + 1, j + 1, k), (i, j + 1, k),
                               (i, j, k + 1), (i + 1, j, k + 1), (i + 1, j + 1, k + 1),
                               (i, j + 1, k + 1))
                    c = [a + (nx + 1) * (b + (ny + 1) * e) for a, b, e in corners]
                    f.write(" ".join(str(v + 1) for v in c) + "\n")


# AMReX plotfile -----------------------------------------------------------------

def write_amrex(root, coarse, fine_box, x_step, covered_density=None):
    """An AMReX plotfile (HyperCLaw-V1.1, double FABs): a coarse level of
    coarse cells over the box and one level of ratio 2 over fine_box (lo, hi
    cell indices of the fine level, inclusive); cell data density, pressure,
    temperature (SI). covered_density: the coarse cells under the fine level
    hold that density instead of the step's."""
    names = ["density", "pressure", "temperature"]
    hi = (LX, LY, LX * coarse[2] / coarse[0])
    dx0 = [hi[a] / coarse[a] for a in range(3)]
    levels = [((0, 0, 0), tuple(c - 1 for c in coarse), dx0),
              (tuple(fine_box[0]), tuple(fine_box[1]), [d / 2 for d in dx0])]

    def box(lo, up):
        return "((%d,%d,%d) (%d,%d,%d) (0,0,0))" % (tuple(lo) + tuple(up))

    header = ["HyperCLaw-V1.1", str(len(names))] + names + [
        "3", "0", "1", "0 0 0", "%.17g %.17g %.17g" % hi, "2",
        box((0, 0, 0), levels[0][1]) + " " + box((0, 0, 0), [2 * c - 1 for c in coarse]),
        "0 0"] + ["%.17g %.17g %.17g" % tuple(lv[2]) for lv in levels] + ["0", "0"]
    for level, (lo, up, dx) in enumerate(levels):
        folder = os.path.join(root, "Level_%d" % level)
        os.makedirs(folder, exist_ok=True)
        header += ["%d 1 0" % level, "0"] + [
            "%.17g %.17g" % (lo[a] * dx[a], (up[a] + 1) * dx[a]) for a in range(3)] + [
            "Level_%d/Cell" % level]
        shape = [up[a] - lo[a] + 1 for a in range(3)]
        axes = [(lo[a] + np.arange(shape[a]) + 0.5) * dx[a] for a in range(3)]
        z, y, x = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
        rho = density(x, x_step)
        if level == 0 and covered_density is not None:
            under = np.ones_like(rho, dtype=bool)
            for a, c in enumerate((x, y, z)):
                under &= (c > fine_box[0][a] * dx[a] / 2) & (c < (fine_box[1][a] + 1) * dx[a] / 2)
            rho[under] = covered_density
        p = np.full_like(rho, 101325.0)
        fields = [rho, p, p / (rho * R_AIR)]
        fab = ("FAB ((8, (64 11 52 0 1 12 0 1023)),(8, (8 7 6 5 4 3 2 1)))%s %d\n" % (
            box(lo, up), len(names))).encode()
        with open(os.path.join(folder, "Cell_D_00000"), "wb") as f:
            f.write(fab)
            for v in fields:
                f.write(v.astype("<f8").tobytes())
        mins = "".join("%.17g,\n" % v.min() for v in fields)
        maxs = "".join("%.17g,\n" % v.max() for v in fields)
        with open(os.path.join(folder, "Cell_H"), "w") as f:
            # VisMF version 1: the FAB's place, then its minima and maxima.
            f.write("1\n0\n%d\n0\n(1 0\n%s\n)\n1\nFabOnDisk: Cell_D_00000 0\n\n"
                    "1,%d\n%s\n1,%d\n%s" % (len(names), box(lo, up), len(names), mins,
                                             len(names), maxs))
    with open(os.path.join(root, "Header"), "w") as f:
        f.write("\n".join(header) + "\n")


# A planar mesh as a slab (the route docs/guide/input-fluent-su2.md gives) ----------

def extrude(flat, depth):
    """A planar vtkUnstructuredGrid (triangles, quadrilaterals in z = 0) as a slab
    of wedges and hexahedra from z = 0 to depth, its point data on both faces."""
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import VTK_HEXAHEDRON, VTK_WEDGE, vtkUnstructuredGrid

    n = flat.GetNumberOfPoints()
    xyz = vtk_to_numpy(flat.GetPoints().GetData())
    points = vtkPoints()
    points.SetData(numpy_to_vtk(np.vstack([xyz, xyz + [0, 0, depth]]), deep=True))
    slab = vtkUnstructuredGrid()
    slab.SetPoints(points)
    for c in range(flat.GetNumberOfCells()):
        cell = flat.GetCell(c)
        ids = [cell.GetPointId(k) for k in range(cell.GetNumberOfPoints())]
        kind = {3: VTK_WEDGE, 4: VTK_HEXAHEDRON}[len(ids)]
        slab.InsertNextCell(kind, 2 * len(ids), ids + [i + n for i in ids])
    for k in range(flat.GetPointData().GetNumberOfArrays()):
        a = flat.GetPointData().GetArray(k)
        b = numpy_to_vtk(np.concatenate([vtk_to_numpy(a)] * 2), deep=True)
        b.SetName(a.GetName())
        slab.GetPointData().AddArray(b)
    slab.GetCellData().ShallowCopy(flat.GetCellData())
    return slab


def write_tecplot_planar(path, n, x_step):
    """SU2's Tecplot ASCII output of a 2D case: x, y, Density, FEQUADRILATERAL."""
    nx, ny = n
    points = lattice((nx, ny, 0), hi=(LX, LY, 0.0))
    with open(path, "w") as f:
        f.write('VARIABLES = "x","y","Density"\n')
        f.write("ZONE NODES= %d, ELEMENTS= %d, DATAPACKING=POINT, ZONETYPE=FEQUADRILATERAL\n"
                % (len(points), nx * ny))
        for p in points:
            f.write("%.9g %.9g %.9g\n" % (p[0], p[1], density(p[0], x_step)))
        for j in range(ny):
            for i in range(nx):
                a = i + (nx + 1) * j
                f.write("%d %d %d %d\n" % (a + 1, a + 2, a + nx + 3, a + nx + 2))


def write_graded_channel(path, cells_x=200):
    """A graded mesh of hexahedra along a wall (y = 0), as a .vtu: cells
    0.5 mm across, `cells_x` along x and 4 along z, 12 layers along y growing
    1.4 times from 0.05 mm; cell data `rho` of a thin layer at the wall and a
    bump on it (at 60 % of the length). At 200 cells its levels' level 0 is
    long enough along x for each of 2 to 4 ranks to fit a part of it."""
    from vtkmodules.vtkCommonDataModel import vtkRectilinearGrid
    from vtkmodules.vtkFiltersCore import vtkAppendFilter
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
    from vtkmodules.util import numpy_support
    h = 5e-4
    layers = np.concatenate([[0], np.cumsum(0.1 * h * 1.4 ** np.arange(12))])
    axes = [np.arange(cells_x + 1) * h, layers, np.arange(5) * h]
    grid = vtkRectilinearGrid()
    grid.SetDimensions(*[len(a) for a in axes])
    for setter, a in zip((grid.SetXCoordinates, grid.SetYCoordinates, grid.SetZCoordinates), axes):
        setter(numpy_support.numpy_to_vtk(a, deep=True))
    hexes = vtkAppendFilter()
    hexes.SetInputData(grid)
    hexes.Update()
    mesh = hexes.GetOutput()
    z, y, x = np.meshgrid(*[0.5 * (a[1:] + a[:-1]) for a in axes[::-1]], indexing="ij")
    bump = np.exp(-((x - 0.6 * cells_x * h) ** 2 + y ** 2) / 2e-6)
    rho = 1.2 - 0.05 * np.exp(-y / 4e-4) + 0.02 * bump
    values = numpy_support.numpy_to_vtk(rho.ravel(), deep=True)
    values.SetName("rho")
    mesh.GetCellData().AddArray(values)
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetFileName(path)
    writer.SetInputData(mesh)
    writer.SetDataModeToBinary()
    writer.Write()
