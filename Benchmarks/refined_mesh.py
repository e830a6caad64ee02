"""A polyhedral mesh as snappyHexMesh's refinement leaves one, for the
benchmarks (unstructured.py) and the tests (TestPolyhedralRefinement.py)."""

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkIdList, vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_HEXAHEDRON, VTK_POLYHEDRON, vtkUnstructuredGrid


def split_hex(nc, lo, hi, side):
    """nc^3 hexahedra over the cube, those with indices in [lo, hi) along
    every axis split in 8; the cells beside them (a face or an edge on them)
    are polyhedra whose faces follow their neighbours' (4 quads on a split
    neighbour's face, an edge's midpoint in the faces along it), as
    snappyHexMesh's refinement leaves them; over a cube of `side` from the
    origin. Returns the mesh (no data) and its polyhedra's count."""
    h = side / (2 * nc)
    ids, coords, cells = {}, [], []

    def pid(p):
        if p not in ids:
            ids[p] = len(coords)
            coords.append([c * h for c in p])
        return ids[p]

    def split(c):
        return all(lo <= c[a] < hi for a in range(3))

    def corner_of_split(p):
        return all(2 * lo <= p[a] <= 2 * hi for a in range(3))

    hexa = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
    ring = [(0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (1, 2), (0, 2), (0, 1)]  # a face's, in half cells
    polyhedra = 0
    for c in ((i, j, k) for k in range(nc) for j in range(nc) for i in range(nc)):
        if split(c):
            for s in hexa:
                cells.append((VTK_HEXAHEDRON, [pid(tuple(2 * c[a] + s[a] + q[a] for a in range(3)))
                                               for q in hexa]))
            continue
        faces, plain = [], True
        for d in range(3):
            u, v = (d + 1) % 3, (d + 2) % 3
            for top in (0, 1):
                def at(a, b):
                    p = [0, 0, 0]
                    p[d], p[u], p[v] = 2 * (c[d] + top), 2 * c[u] + a, 2 * c[v] + b
                    return tuple(p)
                across = list(c)
                across[d] += 1 if top else -1
                if 0 <= across[d] < nc and split(across):
                    polygons = [[at(a, b), at(a + 1, b), at(a + 1, b + 1), at(a, b + 1)]
                                for b in (0, 1) for a in (0, 1)]
                    plain = False
                else:
                    polygon = [at(a, b) for a, b in ring
                               if (a != 1 and b != 1) or corner_of_split(at(a, b))]
                    plain = plain and len(polygon) == 4
                    polygons = [polygon]
                # Counter-clockwise about +d in (u, v): outward on the top face.
                faces += [f if top else f[::-1] for f in polygons]
        if plain:
            cells.append((VTK_HEXAHEDRON, [pid(tuple(2 * (c[a] + q[a]) for a in range(3)))
                                           for q in hexa]))
        else:
            polyhedra += 1
            stream = [len(faces)]
            for f in faces:
                stream += [len(f)] + [pid(p) for p in f]
            cells.append((VTK_POLYHEDRON, stream))
    ug = vtkUnstructuredGrid()
    points = vtkPoints()
    points.SetData(numpy_support.numpy_to_vtk(np.array(coords, dtype=float), deep=True))
    ug.SetPoints(points)
    ug.Allocate(len(cells))
    for kind, stream in cells:
        ids_ = vtkIdList()
        for i in stream:
            ids_.InsertNextId(i)
        ug.InsertNextCell(kind, ids_)
    return ug, polyhedra
