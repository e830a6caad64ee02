"""pvpython test of solver output through the readers of Debian's ParaView 5.11,
as the input pages of the user guide tell users to open it: tiny samples of
a density step along x (solver_samples.py) written in each solver's format,
read by ParaView's reader and rendered by a knife-edge schlieren across x.

    pvpython --force-offscreen-rendering TestSolverReaders.py <Schlieren.so> <work dir>

Checks, for each reader: the step's edge lands in the film column of the
step's x (within 2 pixels) and the film is not uniform; the Automatic density
takes the reader's density array by name. OpenFOAM: the reader hides time 0
unless SkipZeroTime is off, each time step's edge is where that step has it,
rhoCentralFoam's normalised units need GasConstant 1/1.4 on the ideal-gas
route (the default 287.05 flattens the film), a decomposed case's cell data
gives the whole case's film to the bit. Fluent: species named in the case
file are mass fractions by those names. SU2: the Tecplot ASCII volume, and a
multiblock with its boundary surfaces renders as the volume alone; a planar
2D mesh is refused and renders once extruded to a slab (samples.extrude). PLOT3D:
two overlapping blocks blanked by IBlank: a wrong density at the blanked nodes
changes no bit, and does with IBlank 1 everywhere; ASCII files as binary ones. CGNS: the reader's arrays
are off until selected; the Fluent sample through ParaView's CGNS writer
gives the Fluent film to the bit. AMReX: a wrong density under the fine level
changes no bit; Level 0 reads the coarse level alone; the hierarchy written to
.vthb reads its coarse level alone by default (refused: the fine level's
boxes hold no grids), and gives the same film with
both levels. Times are printed, never asserted. Exits non-zero on failure.
"""

import os
import shutil
import sys
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter
from vtkmodules.vtkIOXML import vtkXMLMultiBlockDataWriter

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import solver_samples as samples  # noqa: E402

failures = []


def check(ok, what):
    print(("ok     " if ok else "FAILED ") + what)
    if not ok:
        failures.append(what)


LoadPlugin(sys.argv[1], ns=globals())
work = sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)

WIDTH, HEIGHT = 200, 100  # the film: 0.005 m pixels over the 1 x 0.5 m box
N = (40, 20, 1)  # cells: 0.025 m, one cell thick as a 2D case is


def film(source, t=None, **settings):
    """The irradiance of a knife-edge schlieren across x ((HEIGHT, WIDTH)), or
    None where the filter refuses the input."""
    f = SchlierenImage(Input=source)
    f.Mode = "Schlieren"
    f.KnifeEdgeAngle = 90
    f.ImageResolution = [WIDTH, HEIGHT]
    for k, v in settings.items():
        setattr(f, k, v)
    start = time.time()
    f.UpdatePipeline(t) if t is not None else f.UpdatePipeline()
    out = servermanager.Fetch(f)
    elapsed = time.time() - start
    Delete(f)
    a = out.GetPointData().GetArray("Irradiance") if out else None
    if a is None:
        return None
    film.last_time = elapsed
    return vtk_to_numpy(a).reshape(HEIGHT, WIDTH).astype(np.float64)


def edge_column(img):
    """The column where the film departs most from its background."""
    profile = np.abs(img - np.median(img)).mean(axis=0)
    return int(np.argmax(profile)), float(profile.max())


def check_edge(img, x_step, what):
    if img is None:
        check(False, "%s renders" % what)
        return
    column, contrast = edge_column(img)
    expected = x_step / samples.LX * WIDTH - 0.5
    check(abs(column - expected) <= 2 and contrast > 0.05,
          "%s: the edge in column %d (the step's: %.1f), contrast %.3f, %.2f s"
          % (what, column, expected, contrast, film.last_time))


def same(a, b):
    return a is not None and b is not None and np.array_equal(a, b)


# OpenFOAM: rhoCentralFoam's normalised units, three times, whole and decomposed.
STEPS = [("0", 0.4), ("0.25", 0.5), ("0.5", 0.6)]
whole_dir = os.path.join(work, "stepFoam")
split_dir = os.path.join(work, "stepFoamDecomposed")
samples.write_openfoam(whole_dir, N, STEPS)
samples.write_openfoam(split_dir, N, STEPS, processors=2)
foam = OpenFOAMReader(FileName=os.path.join(whole_dir, "stepFoam.foam"))
foam.UpdatePipelineInformation()
check(list(foam.TimestepValues) == [0.25, 0.5],
      "OpenFOAM: time 0 is hidden by default (times %s)" % list(foam.TimestepValues))
foam_all = OpenFOAMReader(FileName=os.path.join(whole_dir, "stepFoam.foam"))
foam_all.SkipZeroTime = 0
foam_all.UpdatePipelineInformation()
check(list(foam_all.TimestepValues) == [0.25, 0.5],
      "OpenFOAM: SkipZeroTime 0 alone changes no time list")
ReloadFiles(foam_all)
check(list(foam_all.TimestepValues) == [0, 0.25, 0.5],
      "OpenFOAM: SkipZeroTime 0 and a reload show it (times %s)" % list(foam_all.TimestepValues))
for (name, x_step), t in zip(STEPS, (0.0, 0.25, 0.5)):
    check_edge(film(foam_all, t, Density=["CELLS", "rho"]), x_step,
               "OpenFOAM time %s, cell rho" % name)
auto = film(foam, 0.5)
points = film(foam, 0.5, Density=["POINTS", "rho"])
cells = film(foam, 0.5, Density=["CELLS", "rho"])
check(same(auto, cells) and not same(auto, points),
      "OpenFOAM: Automatic takes the cell rho (the solver's own), not the reader's point rho")
check_edge(points, 0.6, "OpenFOAM point rho")
ideal = film(foam, 0.5, DensitySource="Ideal Gas", GasConstant=1 / 1.4,
             Pressure=["CELLS", "p"], Temperature=["CELLS", "T"])
check(ideal is not None and np.abs(ideal - cells).max() < 1e-4,
      "OpenFOAM: Ideal Gas with GasConstant 1/1.4 gives the cell rho film (largest difference %.2g)"
      % (np.abs(ideal - cells).max() if ideal is not None else np.inf))
flat = film(foam, 0.5, DensitySource="Ideal Gas")
check(flat is not None and edge_column(flat)[1] < 0.05 * edge_column(auto)[1],
      "OpenFOAM: the default GasConstant 287.05 on normalised p, T flattens the film "
      "(contrast %.2g against %.3f)" % (edge_column(flat)[1] if flat is not None else np.nan,
                                        edge_column(auto)[1]))
split = OpenFOAMReader(FileName=os.path.join(split_dir, "stepFoamDecomposed.foam"),
                       CaseType="Decomposed Case")
split.UpdatePipelineInformation()
split_cells = film(split, 0.5, Density=["CELLS", "rho"])
check(same(split_cells, cells), "OpenFOAM: the decomposed case's cell rho gives the whole "
      "case's film to the bit")
split_points = film(split, 0.5, Density=["POINTS", "rho"])
if split_points is not None:
    print("       decomposed point rho: largest difference to the whole case %.4f"
          % np.abs(split_points - points).max())

# Fluent: an ASCII case and data file, with two species named in the case.
cas = os.path.join(work, "step")
samples.write_fluent(cas, N, 0.6, species={"o2": 0.233, "n2": 0.767})
fluent = FluentCaseReader(FileName=cas + ".cas")
fluent.UpdatePipelineInformation()
fluent_auto = film(fluent)
check_edge(fluent_auto, 0.6, "Fluent DENSITY")
check(same(fluent_auto, film(fluent, Density=["CELLS", "DENSITY"])),
      "Fluent: Automatic takes the cell array DENSITY")
check_edge(film(fluent, MassFractions=["o2", "n2"]), 0.6, "Fluent with the case's species o2, n2")
check_edge(film(fluent, DensitySource="Ideal Gas"), 0.6, "Fluent ideal gas PRESSURE, TEMPERATURE")

# SU2: its Tecplot ASCII volume output, and its multiblock with boundary markers.
samples.write_tecplot(os.path.join(work, "flow.dat"), N, 0.6)
tecplot = TecplotReader(FileNames=[os.path.join(work, "flow.dat")])
tecplot.UpdatePipelineInformation()
su2 = film(tecplot)
check_edge(su2, 0.6, "SU2 Tecplot ASCII, Density at the points")
check(same(su2, film(tecplot, Density=["POINTS", "Density"])),
      "SU2: Automatic takes the point array Density")
volume = servermanager.Fetch(tecplot)
volume = volume.GetBlock(0) if volume.IsA("vtkMultiBlockDataSet") else volume
surface = vtkGeometryFilter()
surface.SetInputData(volume)
surface.Update()
zone = vtkMultiBlockDataSet()
zone.SetBlock(0, volume)
zone.SetBlock(1, surface.GetOutput())
writer = vtkXMLMultiBlockDataWriter()
writer.SetFileName(os.path.join(work, "flow.vtm"))
writer.SetInputData(zone)
writer.Write()
vtm = XMLMultiBlockDataReader(FileName=[os.path.join(work, "flow.vtm")])
check(same(film(vtm), su2), "SU2: the .vtm with its boundary surfaces gives the volume's film")

# SU2 in 2D: quadrilaterals in a plane bend no light; the slab of them does.
samples.write_tecplot_planar(os.path.join(work, "flow2d.dat"), N[:2], 0.6)
planar = MergeBlocks(Input=TecplotReader(FileNames=[os.path.join(work, "flow2d.dat")]))
check(film(planar) is None, "SU2 2D: a planar mesh is refused (no volumetric cells)")
slab = PVTrivialProducer()
slab.GetClientSideObject().SetOutput(samples.extrude(servermanager.Fetch(planar), samples.LZ))
slab_film = film(slab)
check_edge(slab_film, 0.6, "SU2 2D extruded to a slab 0.1 m deep")
# The step lies along x: the film is the same in every row. (Where the fit
# of the two planes of points dropped the constant for z^2, the rows
# differed by up to 0.3.)
rows = (su2[10:-10].max(axis=0) - su2[10:-10].min(axis=0)).max()
check(rows < 1e-3, "SU2: the film's rows agree (largest spread %.2g)" % rows)
check(slab_film is not None and np.abs(slab_film - su2).max() < 1e-3,
      "SU2 2D: the slab's film is the 3D output's (largest difference %.2g)"
      % (np.abs(slab_film - su2).max() if slab_film is not None else np.inf))

# PLOT3D: two blocks overlapping over 0.45 .. 0.55, each blanked past x = 0.5.
blocks = [((23, 21, 2), (0.0, 0.0, 0.0), (0.55, 0.5, 0.1), lambda x, y: x < 0.51),
          ((23, 21, 2), (0.45, 0.0, 0.0), (1.0, 0.5, 0.1), lambda x, y: x > 0.49)]
K_AIR = 2.27e-4  # dry air at 532 nm, m^3/kg: times rho_inf for PLOT3D's rho / rho_inf
samples.write_plot3d(os.path.join(work, "clean"), blocks, 0.6)
samples.write_plot3d(os.path.join(work, "wrong"), blocks, 0.6, blanked_density=3.0)


def plot3d(stem):
    return PLOT3DReader(FileName=os.path.join(work, stem + ".xyz"),
                        QFileName=[os.path.join(work, stem + ".q")])


gd = {"GladstoneDaleCoefficient": K_AIR * samples.RHO0}
clean = film(plot3d("clean"), **gd)
check_edge(clean, 0.6, "PLOT3D, 2 blocks with IBlank, Density")
wrong = plot3d("wrong")
check(same(film(wrong, **gd), clean), "PLOT3D: a wrong density at blanked nodes changes no bit")
samples.write_plot3d(os.path.join(work, "unblanked"), blocks, 0.6, blanked_density=3.0,
                     write_iblank=False)
changed = film(plot3d("unblanked"), **gd)
check(changed is not None and not same(changed, clean),
      "PLOT3D: with IBlank 1 everywhere the wrong density shows (largest change %.3f)"
      % (np.abs(changed - clean).max() if changed is not None else np.nan))
samples.write_plot3d(os.path.join(work, "ascii"), blocks, 0.6, ascii=True)
ascii = PLOT3DReader(FileName=os.path.join(work, "ascii.xyz"),
                     QFileName=[os.path.join(work, "ascii.q")], AutoDetectFormat=0, BinaryFile=0,
                     MultiGrid=1, IBlanking=1)
check(same(film(ascii, **gd), clean), "PLOT3D: the ASCII files (format set by hand) give the "
      "binary files' film to the bit")
check(same(film(plot3d("clean"), **gd), film(plot3d("clean"), Density=["POINTS", "Density"],
                                               **gd)),
      "PLOT3D: Automatic takes Density")

# CGNS: the Fluent sample through ParaView's CGNS writer and CGNS reader.
cgns_file = os.path.join(work, "step.cgns")
CGNSWriter(FileName=cgns_file, Input=fluent).UpdatePipeline()
cgns = CGNSSeriesReader(FileNames=[cgns_file])
cgns.UpdatePipelineInformation()
check(film(cgns) is None, "CGNS: with the reader's arrays off (its default) the filter refuses")
cgns.CellArrayStatus = ["DENSITY", "PRESSURE", "TEMPERATURE"]
check(same(film(cgns), fluent_auto), "CGNS: with DENSITY selected, the Fluent film to the bit")

# AMReX: a coarse level and a fine one (ratio 2) over x 0.5 .. 0.75.
fine = ((32, 0, 0), (47, 31, 7))
samples.write_amrex(os.path.join(work, "plt00000"), (32, 16, 4), fine, 0.6)
samples.write_amrex(os.path.join(work, "plt00001"), (32, 16, 4), fine, 0.6, covered_density=5.0)
amr = AMReXBoxLibGridReader(FileNames=[os.path.join(work, "plt00000")])
amr.UpdatePipelineInformation()
check(film(amr) is None, "AMReX: with the reader's arrays off (its default) the filter refuses")
amr.CellArrayStatus = ["density"]
amr_film = film(amr)
check_edge(amr_film, 0.6, "AMReX density, 2 levels")
covered = AMReXBoxLibGridReader(FileNames=[os.path.join(work, "plt00001")],
                                CellArrayStatus=["density"])
covered.UpdatePipeline()
top = covered.CellData["density"].GetRange()[1]
check(top == 5.0 and same(film(covered), amr_film),
      "AMReX: a wrong density (%.1f) in the coarse cells under the fine level changes no bit"
      % top)

# A code in CGS units: the density in g/cm^3, the coefficient 1000 times larger.
cgs = Calculator(Input=amr, AttributeType="Cell Data", ResultArrayName="density_cgs",
                 Function="density / 1000")
cgs_film = film(cgs, Density=["CELLS", "density_cgs"], GladstoneDaleCoefficient=0.227)
check(cgs_film is not None and np.abs(cgs_film - film(amr, GladstoneDaleCoefficient=2.27e-4)).max()
      < 1e-6, "AMReX: a density in g/cm^3 with GladstoneDaleCoefficient 0.227 gives the SI film")
coarse_only = AMReXBoxLibGridReader(FileNames=[os.path.join(work, "plt00000")],
                                    CellArrayStatus=["density"], Level=0)
coarse_only.UpdatePipeline()
check(coarse_only.GetDataInformation().GetNumberOfCells() == 32 * 16 * 4,
      "AMReX: Level 0 reads the coarse level alone")
# ParaView's own AMR files (.vthb), the route for a hierarchy built in a script.
vthb = os.path.join(work, "step.vthb")
XMLUniformGridAMRWriter(FileName=vthb, Input=amr).UpdatePipeline()
vthb_reader = XMLUniformGridAMRReader(FileName=[vthb])
vthb_reader.UpdatePipeline()
check(vthb_reader.GetDataInformation().GetNumberOfCells() == 32 * 16 * 4,
      "AMR: the .vthb reader reads the coarse level alone by default")
# Its fine level then holds boxes without grids, the coarse cells under them
# blanked: a hole where the step is, refused rather than rendered without it.
check(film(vthb_reader) is None,
      "AMR: the .vthb read at its default (the fine level's grids not read) is refused")
vthb_reader.DefaultNumberOfLevels = 2
check(same(film(vthb_reader), amr_film),
      "AMR: with DefaultNumberOfLevels 2, the .vthb gives the AMReX film to the bit")

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
