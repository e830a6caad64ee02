"""Print what ParaView's and VTK's OpenFOAM readers make of a case.

Usage: pvpython Data/openfoam/inspect_openfoam.py Data/openfoam/forwardStep/forwardStep.foam

First through paraview.simple (OpenFOAMReader, ParaView's defaults), then through
vtkOpenFOAMReader with VTK's own defaults, which differ (see Data/README.md). For each block
it prints the cell count, the cell types and the cell and point arrays with their ranges.
"""

import sys
from collections import Counter

from vtkmodules.vtkCommonDataModel import vtkCellTypes, vtkCompositeDataSet
from vtkmodules.vtkIOGeometry import vtkOpenFOAMReader


def cell_types(ds):
    counts = Counter(ds.GetCellType(i) for i in range(ds.GetNumberOfCells()))
    return ", ".join(
        f"{vtkCellTypes.GetClassNameFromTypeId(t)} {n}" for t, n in sorted(counts.items())
    )


def arrays(attrs):
    out = []
    for i in range(attrs.GetNumberOfArrays()):
        a = attrs.GetArray(i)
        c = a.GetNumberOfComponents()
        rng = a.GetRange(-1 if c > 1 else 0)
        kind = f"{c} comp, |.| " if c > 1 else ""
        out.append(f"{a.GetName()} [{kind}{rng[0]:.6g} .. {rng[1]:.6g}]")
    return "; ".join(out) or "-"


def walk(obj, name="", depth=0):
    pad = "  " * depth
    if obj.IsA("vtkMultiBlockDataSet"):
        print(f"{pad}{name or 'root'}: multiblock, {obj.GetNumberOfBlocks()} blocks")
        for i in range(obj.GetNumberOfBlocks()):
            child = obj.GetBlock(i)
            meta = obj.GetMetaData(i)
            cname = meta.Get(vtkCompositeDataSet.NAME()) if meta.Has(vtkCompositeDataSet.NAME()) else str(i)
            if child is not None:
                walk(child, cname, depth + 1)
        return
    print(f"{pad}{name}: {obj.GetClassName()}, {obj.GetNumberOfCells()} cells, "
          f"{obj.GetNumberOfPoints()} points, bounds {tuple(round(b, 6) for b in obj.GetBounds())}")
    print(f"{pad}  cell types: {cell_types(obj)}")
    print(f"{pad}  cell data: {arrays(obj.GetCellData())}")
    print(f"{pad}  point data: {arrays(obj.GetPointData())}")


def with_paraview(path):
    from paraview import simple

    reader = simple.OpenFOAMReader(FileName=path)
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues) if reader.TimestepValues else []
    print("== paraview.simple.OpenFOAMReader")
    print("times:", times)
    print("MeshRegions available:", list(reader.MeshRegions.Available))
    for prop in ("MeshRegions", "CellArrays", "Createcelltopointfiltereddata",
                 "Decomposepolyhedra", "SkipZeroTime", "CacheMesh", "ReadZones"):
        print(f"{prop} = {list(reader.GetProperty(prop))}")
    reader.UpdatePipeline(times[-1] if times else 0.0)
    walk(simple.servermanager.Fetch(reader))
    # Every patch as well, to show where the reader puts them.
    reader.MeshRegions = ["internalMesh"] + [r for r in reader.MeshRegions.Available
                                             if r.startswith("patch/")]
    reader.UpdatePipeline(times[-1] if times else 0.0)
    print("-- with MeshRegions = internalMesh + every patch/*")
    walk(simple.servermanager.Fetch(reader))


def with_vtk(path):
    reader = vtkOpenFOAMReader()
    reader.SetFileName(path)
    reader.UpdateInformation()
    print("== vtkOpenFOAMReader (VTK defaults)")
    print("CreateCellToPoint =", reader.GetCreateCellToPoint(),
          " DecomposePolyhedra =", reader.GetDecomposePolyhedra(),
          " SkipZeroTime =", reader.GetSkipZeroTime(),
          " ReadZones =", reader.GetReadZones())
    patches = [(reader.GetPatchArrayName(i), reader.GetPatchArrayStatus(reader.GetPatchArrayName(i)))
               for i in range(reader.GetNumberOfPatchArrays())]
    print("patch arrays (name, enabled):", patches)
    cells = [reader.GetCellArrayName(i) for i in range(reader.GetNumberOfCellArrays())]
    print("cell arrays:", cells)
    times = reader.GetTimeValues()
    last = times.GetValue(times.GetNumberOfTuples() - 1) if times else 0.0
    reader.UpdateTimeStep(last)
    print("time:", last)
    walk(reader.GetOutput())


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: pvpython inspect_openfoam.py CASE/CASE.foam")
    with_paraview(sys.argv[1])
    with_vtk(sys.argv[1])
