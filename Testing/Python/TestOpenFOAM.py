"""pvpython test of the Schlieren plugin on real solver output read as a user
reads it: rhoCentralFoam's forwardStep and wedge15Ma5 tutorials (Data/openfoam,
solved by the scripts there), straight from ParaView's OpenFOAM reader, with
nothing set but the density array.

    pvpython --force-offscreen-rendering TestOpenFOAM.py <Schlieren.so> <Data/openfoam>

Checks: the step and the wedge cast their shadows (the share of the light a
shadowgraph loses to them is their outline's share of the view, within 1 %
of the view; every pixel well inside the step is dark); the knife-edge
schlieren shows the bow shock ahead of the step and a background of
1 - Cutoff upstream of it; normalised p and T read with air's gas constant
are warned of, the step's outline notwithstanding; the reader's boundary patches (surfaces) change
nothing, to the bit; the polyhedral mesh of the same flow (polyDualMesh)
renders with the same shadow, and the reader's default decomposition of its
polyhedra gives the same film to the bit; a reader output with only patches is refused
with a named error and empty outputs. Prints what it measured; times are
printed, never asserted. Exits non-zero on failure.
"""

import os
import sys
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.util import numpy_support

failures = []


def check(ok, what):
    print(("ok     " if ok else "FAILED ") + what)
    if not ok:
        failures.append(what)


plugin, data = sys.argv[1], sys.argv[2]
LoadPlugin(plugin, ns=globals())


def reader(case, **kw):
    r = OpenFOAMReader(FileName=os.path.join(data, case, case + ".foam"), **kw)
    r.UpdatePipelineInformation()
    return r, max(r.TimestepValues)


def film(source, t, **settings):
    f = SchlierenImage(Input=source)
    f.Density = ["CELLS", "rho"]
    for k, v in settings.items():
        setattr(f, k, v)
    start = time.time()
    f.UpdatePipeline(t)
    # Views draw the extent the pipeline announces: it must be the film's.
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP
    announced = f.GetClientSideObject().GetOutputInformation(0).Get(SDDP.WHOLE_EXTENT())
    d = servermanager.Fetch(f)
    elapsed = time.time() - start
    out = {"elapsed": elapsed}
    irr = d.GetPointData().GetArray("Irradiance") if d else None
    if irr is not None:
        nx, ny, _ = d.GetDimensions()
        out["irradiance"] = numpy_support.vtk_to_numpy(irr).reshape(ny, nx)
        budget = d.GetFieldData().GetArray("PowerBudget")
        out["budget"] = [budget.GetValue(k) for k in range(budget.GetNumberOfValues())]
        out["origin"], out["spacing"] = d.GetOrigin(), d.GetSpacing()
        out["extents agree"] = tuple(announced) == tuple(d.GetExtent())
        nodes = d.GetFieldData().GetArray("ReconstructionSamples")  # the lattice's nodes
        out["nodes"] = nodes.GetValue(0) if nodes else None
    Delete(f)
    return out


def warnings_of(source, t, **settings):
    """The filter's warnings for one render with `settings`."""
    from vtkmodules.util.misc import calldata_type
    from vtkmodules.util.vtkConstants import VTK_STRING
    f = SchlierenImage(Input=source)
    for k, v in settings.items():
        setattr(f, k, v)
    said = []

    @calldata_type(VTK_STRING)
    def on_warning(caller, event, message):
        said.append(message)

    f.GetClientSideObject().AddObserver("WarningEvent", on_warning)
    f.UpdatePipeline(t)
    Delete(f)
    return said


def pixel(out, x, y):
    """Column and row of the pixel at (x, y), dataset units."""
    o, s = out["origin"], out["spacing"]
    return int(round((x - o[0]) / s[0])), int(round((y - o[1]) / s[1]))


def blocked_share(out):
    source, _, _, blocked = out["budget"][:4]
    return blocked / source


# forwardStep: Mach 3 onto a step 0.2 high from x = 0.6 on, in a 3 x 1 channel.
step, t = reader("forwardStep")
shadow = film(step, t, Mode="Shadowgraph", ScreenDistance=0.5, ImageResolution=[600, 200])
print("forwardStep shadowgraph: %.2f s" % shadow["elapsed"])
check(shadow["extents agree"], "the film's announced extent is its data's (views draw it)")
share = blocked_share(shadow)
check(abs(share - 2.4 * 0.2 / 3.0) < 0.01,
      "the step blocks %.4f of the light (its outline: %.4f)" % (share, 2.4 * 0.2 / 3.0))
i0, j0 = pixel(shadow, 0.7, 0.02)
i1, j1 = pixel(shadow, 2.9, 0.17)
inside = shadow["irradiance"][j0:j1, i0:i1]
check(inside.size > 1000 and inside.max() == 0.0,
      "the %d pixels well inside the step are dark (largest %.3g)" % (inside.size, inside.max()))

schlieren = film(step, t, Mode="Schlieren", ImageResolution=[600, 200])
img = schlieren["irradiance"]
print("forwardStep schlieren: %.2f s, irradiance %.3f .. %.3f" % (schlieren["elapsed"], img.min(),
                                                                img.max()))
i0, j0 = pixel(schlieren, 0.05, 0.6)
i1, j1 = pixel(schlieren, 0.25, 0.9)
upstream = img[j0:j1, i0:i1]
check(abs(np.median(upstream) - 0.5) < 0.02,
      "upstream of the bow shock the film is 1 - Cutoff (median %.4f)" % np.median(upstream))
# Every default (Density found by name): square pixels on the 3:1 channel and
# a film that shows the flow (measured 57.0 levels of Grey8, 256 distinct, from
# the cell rho that Automatic takes).
f = SchlierenImage(Input=step)
f.UpdatePipeline(t)
d = servermanager.Fetch(f)
grey = numpy_support.vtk_to_numpy(d.GetPointData().GetArray("Grey8")).astype(float)
check(d.GetDimensions()[:2] == (512, 171) and grey.std() > 40 and len(np.unique(grey)) > 200,
      "every default: %s pixels, Grey8 spread %.1f levels, %d distinct"
      % (d.GetDimensions()[:2], grey.std(), len(np.unique(grey))))
Delete(f)

# The tutorial's normalised units (p of order 1 Pa, T of order 1 K) through
# Ideal Gas with air's GasConstant give a density about 400 times too small:
# the flow all but vanishes, and the step's dark outline must not hide that.
said = warnings_of(step, t, DensitySource="Ideal Gas", ImageResolution=[300, 100])
check(any("barely varies" in w and "normalised units" in w for w in said),
      "normalised p and T with air's GasConstant: warned that the index barely varies, the "
      "step's outline notwithstanding (%d warning(s))" % len(said))
said = warnings_of(step, t, Density=["CELLS", "rho"], ImageResolution=[300, 100])
check(not any("almost nothing" in w for w in said), "rho: no low-contrast warning")

# The bow shock crosses the row y = 0.3 ahead of the step's face (x = 0.6).
_, j = pixel(schlieren, 0, 0.3)
i0, _ = pixel(schlieren, 0.3, 0)
i1, _ = pixel(schlieren, 0.6, 0)
row = img[j, i0:i1]
check(np.abs(row - 0.5).max() > 0.3,
      "the bow shock shows ahead of the step (largest |I - 0.5| on y = 0.3: %.3f)"
      % np.abs(row - 0.5).max())

# The lattice fits the mesh (1/60 m, the step's walls on its nodes), whose
# wall nodes are half solid: the shadow is the step's 480 x 40 pixels.
def dark(out):
    return int((out["irradiance"] < 0.5).sum())


check(dark(shadow) == 480 * 40,
      "the step's shadow is its outline's 19200 pixels (%d)" % dark(shadow))

# The reader with its boundary patches: surfaces bend no light.
with_patches, _ = reader("forwardStep")
with_patches.MeshRegions = ["internalMesh", "patch/obstacle", "patch/inlet", "patch/outlet"]
again = film(with_patches, t, Mode="Schlieren", ImageResolution=[600, 200])
check("irradiance" in again and np.array_equal(again["irradiance"], img),
      "boundary patches change nothing (same film, to the bit)")

# Patches alone: no volume to trace through.
patches, _ = reader("forwardStep")
patches.MeshRegions = ["patch/obstacle"]
refused = film(patches, t)
check("irradiance" not in refused, "a reader output of patches alone is refused, outputs empty")

# The same flow on polyhedra (the dual mesh), as the reader gives them undecomposed.
poly, tp = reader("forwardStepPoly", Decomposepolyhedra=0)
poly_shadow = film(poly, tp, Mode="Shadowgraph", ScreenDistance=0.5, ImageResolution=[600, 200])
share = blocked_share(poly_shadow)
print("forwardStepPoly shadowgraph: %.2f s" % poly_shadow["elapsed"])
check(abs(share - 2.4 * 0.2 / 3.0) < 0.01,
      "on polyhedra the step blocks %.4f of the light (its outline: %.4f)"
      % (share, 2.4 * 0.2 / 3.0))

check(dark(poly_shadow) == 480 * 40,
      "on polyhedra the step's shadow is its outline's 19200 pixels (%d)" % dark(poly_shadow))

# The reader's default cuts each polyhedron into pyramids and tetrahedra
# around its centre, all carrying its value: they are one sample again, at
# the polyhedron's centroid, so the film is the whole polyhedra's to the bit.
pieces, _ = reader("forwardStepPoly")
pieces_shadow = film(pieces, tp, Mode="Shadowgraph", ScreenDistance=0.5, ImageResolution=[600, 200])
print("forwardStepPoly, polyhedra decomposed: %.2f s, %d cells for %d polyhedra"
      % (pieces_shadow["elapsed"], servermanager.Fetch(pieces).GetBlock(0).GetNumberOfCells(),
         servermanager.Fetch(poly).GetBlock(0).GetNumberOfCells()))
# The automatic lattice follows the samples' count: the pieces do not refine it.
check(pieces_shadow["nodes"] == poly_shadow["nodes"],
      "decomposed polyhedra fit on the whole polyhedra's lattice (%s nodes, whole %s)"
      % (pieces_shadow["nodes"], poly_shadow["nodes"]))
check("irradiance" in pieces_shadow
      and np.array_equal(pieces_shadow["irradiance"], poly_shadow["irradiance"]),
      "decomposed polyhedra give the whole polyhedra's film, to the bit (largest difference %.3g, %d pixels)" % (np.abs(pieces_shadow["irradiance"] - poly_shadow["irradiance"]).max(), int((pieces_shadow["irradiance"] != poly_shadow["irradiance"]).sum())))

# wedge15Ma5: Mach 5 onto a 15 degree ramp from x = 0 to the outlet at 0.3048.
wedge, tw = reader("wedge15Ma5")
wedge_shadow = film(wedge, tw, Mode="Shadowgraph", ScreenDistance=0.5, ImageResolution=[600, 200])
ramp = 0.5 * 0.3048 * 0.3048 * np.tan(np.radians(15))
view = (0.3048 + 0.15242) * 0.1524
share = blocked_share(wedge_shadow)
check(abs(share - ramp / view) < 0.01,
      "the wedge blocks %.4f of the light (its outline: %.4f)" % (share, ramp / view))

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
