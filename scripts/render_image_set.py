"""Render an image set: a time series under a plan of bench settings, with every parameter stored.

    pvbatch scripts/render_image_set.py --plugin <Schlieren.so> --plan PLAN.json|.toml
        --output SET FILE [FILE ...]
    mpiexec -n 4 pvbatch --symmetric scripts/render_image_set.py ...   (same arguments)

FILE: any dataset or series ParaView opens (a .pvd, numbered .vti/.vts/.pvti files, an
OpenFOAM case's .foam file, ...); its time steps are the snapshots. PLAN: the settings to
fix, list, sweep and draw (scripts/image_set_plan.py, docs/guide/image-sets.md). SET: the
folder the set goes to (scripts/image_set.py describes it): one NPZ per image, holding its
arrays and every filter property as set, the film's field data, the snapshot's time, a hash
of the snapshot's data and the software's version; images.csv and set.json index them.

The plan is checked whole before the first render: section and property names, values
ParaView refuses, and the filter's own range checks of every image (its SettingsProblem);
a bad plan stops here, naming the image, the property and the range.

Rerunning the same command resumes: an image whose file is whole and whose stored settings,
time, input hash and version are those planned is kept; the others are rendered. Files
are written under a temporary name and renamed, so a killed run leaves no partial image.

Under MPI rank r of R renders images r, r + R, ... on its own (each rank drives its local
pipeline for the whole input, piece 0 of 1; pvbatch needs --symmetric for that); the ranks
meet once, at the end, for rank 0 to write the index. The files are the same bytes on any
number of ranks.
"""

import argparse
import difflib
import hashlib
import os
import sys
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403 (the ParaView scripting API)
from paraview import servermanager
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkIntArray
from vtkmodules.vtkCommonDataModel import vtkDataObject
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP
from vtkmodules.vtkParallelCore import vtkCommunicator, vtkMultiProcessController

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import image_set  # noqa: E402 (next to this script)
from grey_png import film_uv  # noqa: E402
from image_set_plan import Plan, PlanError, read_plan  # noqa: E402

PROGRAM = "render_image_set"
# Properties that are no settings: the pipeline's input and what the filter reports.
NOT_SETTINGS = ("Input", "SettingsProblem", "Version")
MAP_ARRAYS = ("Deflection", "OpticalPathDifference")


def fail(message):
    sys.exit("%s: %s" % (PROGRAM, message))


parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--plugin", required=True, help="path to Schlieren.so")
parser.add_argument("--plan", required=True, help="the plan, .json or .toml")
parser.add_argument("--output", required=True, help="the set's folder")
parser.add_argument("files", nargs="+", metavar="FILE", help="the input: one dataset or series")
args = parser.parse_args()

pm = servermanager.vtkProcessModule.GetProcessModule()
rank, ranks = pm.GetPartitionId(), pm.GetNumberOfLocalPartitions()
if ranks > 1 and not pm.GetSymmetricMPIMode():
    fail("under MPI every rank renders its own images: add --symmetric, as in: "
         "mpiexec -n %d pvbatch --symmetric %s ..." % (ranks, sys.argv[0]))
for path in [args.plugin, args.plan] + args.files:
    if not os.path.exists(path):
        fail("no such file: %s" % path)
try:
    plan = Plan(read_plan(args.plan))
except PlanError as e:
    fail("plan %s: %s" % (args.plan, e))
LoadPlugin(args.plugin, ns=globals())

reader = OpenDataFile(args.files if len(args.files) > 1 else args.files[0])
if reader is None:
    fail("ParaView has no reader for %s" % args.files[0])
times = [float(t) for t in reader.GetProperty("TimestepValues")]  # empty: untimed
img = SchlierenImage(Input=reader)  # noqa: F405 (the plugin's proxy)
alg = img.GetClientSideObject()  # this rank's own vtkSchlierenImageFilter
settings_names = [p for p in img.ListProperties() if p not in NOT_SETTINGS]


def jsonable(value):
    """A property's value as JSON holds it: numbers, strings, lists."""
    if hasattr(value, "GetData"):  # ParaView's property objects: their plain value
        value = value.GetData()
    if isinstance(value, float) and not np.isfinite(value):
        return None  # JSON has no NaN or Inf
    if isinstance(value, (str, bool, int, float)) or value is None:
        return value
    if hasattr(value, "__iter__"):
        return [jsonable(v) for v in value]
    return str(value)


def value_text(value):
    return " ".join(str(v) for v in value) if isinstance(value, list) else repr(value)


def set_property(name, value, where):
    try:
        setattr(img, name, value)
    except Exception as e:  # ParaView's own refusal (an unknown enumeration entry, a type)
        choices = getattr(img.GetProperty(name), "Available", None)
        fail("plan %s: %s: %s = %s is refused: %s%s"
             % (args.plan, where, name, value_text(value), e,
                " (its values: %s)" % ", ".join(repr(c) for c in choices) if choices else ""))


# --- the plan, checked whole before any render --------------------------------------------
unknown = [n for n in plan.property_names() if n not in settings_names]
if unknown:
    hints = ["%s (did you mean %s?)" % (n, " or ".join(difflib.get_close_matches(n, settings_names)))
             if difflib.get_close_matches(n, settings_names) else n for n in unknown]
    fail("plan %s: SchlierenImage has no property %s; its properties are %s"
         % (args.plan, ", ".join(hints), ", ".join(settings_names)))
defaults = {n: jsonable(img.GetPropertyValue(n)) for n in settings_names}
try:
    images = plan.images(max(len(times), 1))
except PlanError as e:
    fail("plan %s: %s" % (args.plan, e))
if not images:
    fail("plan %s: no images" % args.plan)

state = dict(defaults)  # what the proxy holds, as read back


def apply(settings, where):
    """Sets the proxy to the defaults with `settings` over them, touching only
    what changes; returns the values as the proxy reads them back."""
    target = dict(defaults)
    target.update(settings)
    for name in settings_names:
        if target[name] != state[name]:
            set_property(name, target[name], where)
            state[name] = jsonable(img.GetPropertyValue(name))
    return dict(state)


def describe(image):
    varied = " ".join("%s=%s" % (k, value_text(v)) for k, v in image["varied"].items())
    return "image %d (snapshot %d%s)" % (image["image"], image["snapshot"],
                                         ", " + varied if varied else "")


varied_names = plan.varied_names()
for image in images:
    where = describe(image)
    image["properties"] = apply(image["settings"], where)
    # As read back, and for every varied property (a case that leaves one
    # unset has the filter's default).
    image["varied"] = {n: image["properties"][n] for n in varied_names}
    img.UpdatePropertyInformation()
    problem = img.GetProperty("SettingsProblem").GetElement(0)
    if problem:
        fail("plan %s: %s: %s" % (args.plan, where, problem))
    if "Counts" in plan.outputs and image["properties"]["Sensor"] != "Camera":
        fail("plan %s: %s: outputs names Counts, which only Sensor = 'Camera' records (Sensor is "
             "%r)" % (args.plan, where, image["properties"]["Sensor"]))

img.UpdatePropertyInformation()
with open(args.plugin, "rb") as f:
    plugin_sha256 = hashlib.sha256(f.read()).hexdigest()
# The plugin's bytes too: a rebuilt plugin of the same version renders the
# set again on resume instead of keeping what another build made.
software = {"schlieren": img.GetProperty("Version").GetElement(0), "plugin_sha256": plugin_sha256,
            "paraview": "%d.%d.%d" % (servermanager.vtkSMProxyManager.GetVersionMajor(),
                                      servermanager.vtkSMProxyManager.GetVersionMinor(),
                                      servermanager.vtkSMProxyManager.GetVersionPatch())}


# --- the input's hash, the render, the arrays ----------------------------------------------
def update(algorithm, port, t):
    """Brings `algorithm`'s output `port` up to date at time t (None: untimed),
    piece 0 of 1: the whole input on this rank."""
    algorithm.UpdateInformation()
    info = algorithm.GetOutputInformation(port)
    info.Set(SDDP.UPDATE_PIECE_NUMBER(), 0)
    info.Set(SDDP.UPDATE_NUMBER_OF_PIECES(), 1)
    info.Set(SDDP.UPDATE_NUMBER_OF_GHOST_LEVELS(), 0)
    if t is not None:
        info.Set(SDDP.UPDATE_TIME_STEP(), t)
    algorithm.GetExecutive().Update(port)


def leaves(data):
    if data.IsA("vtkCompositeDataSet"):
        it = data.NewIterator()
        it.SkipEmptyNodesOn()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            yield it.GetCurrentFlatIndex(), it.GetCurrentDataObject()
            it.GoToNextItem()
    else:
        yield 0, data


def hash_array(digest, label, array):
    if array is None:
        return
    values = numpy_support.vtk_to_numpy(array) if array.GetNumberOfTuples() else np.zeros(0)
    digest.update(("%s %s %s %s;" % (label, array.GetName(), values.dtype.str,
                                     values.shape)).encode())
    digest.update(np.ascontiguousarray(values).tobytes())


def input_sha256(data):
    """SHA-256 of a snapshot's data as read: each leaf's grid (placement,
    points, cells) and its point, cell and field arrays."""
    digest = hashlib.sha256()
    for index, leaf in leaves(data):
        digest.update(("leaf %d %s;" % (index, leaf.GetClassName())).encode())
        if leaf.IsA("vtkImageData"):
            digest.update(repr((leaf.GetExtent(), leaf.GetOrigin(), leaf.GetSpacing(),
                                [leaf.GetDirectionMatrix().GetElement(i, j)
                                 for i in range(3) for j in range(3)])).encode())
        if leaf.IsA("vtkRectilinearGrid"):
            digest.update(repr(leaf.GetExtent()).encode())
            for axis, coords in enumerate((leaf.GetXCoordinates(), leaf.GetYCoordinates(),
                                           leaf.GetZCoordinates())):
                hash_array(digest, "coordinates %d" % axis, coords)
        if leaf.IsA("vtkStructuredGrid"):
            digest.update(repr(leaf.GetExtent()).encode())
        if leaf.IsA("vtkPointSet") and leaf.GetPoints() is not None:
            hash_array(digest, "points", leaf.GetPoints().GetData())
        if leaf.IsA("vtkUnstructuredGrid") and leaf.GetCells() is not None:
            hash_array(digest, "offsets", leaf.GetCells().GetOffsetsArray())
            hash_array(digest, "connectivity", leaf.GetCells().GetConnectivityArray())
            hash_array(digest, "types", leaf.GetCellTypesArray())
            hash_array(digest, "faces", leaf.GetFaces())
        if leaf.IsA("vtkPolyData"):
            for kind in ("Verts", "Lines", "Polys", "Strips"):
                cells = getattr(leaf, "Get" + kind)()
                hash_array(digest, kind + " offsets", cells.GetOffsetsArray())
                hash_array(digest, kind + " connectivity", cells.GetConnectivityArray())
        for kind, attributes in (("point", leaf.GetPointData() if leaf.IsA("vtkDataSet") else None),
                                 ("cell", leaf.GetCellData() if leaf.IsA("vtkDataSet") else None),
                                 ("field", leaf.GetFieldData())):
            if attributes is None:
                continue
            named = [attributes.GetAbstractArray(i) for i in range(attributes.GetNumberOfArrays())]
            for array in sorted((a for a in named if a is not None and a.IsNumeric()),
                                key=lambda a: a.GetName() or ""):
                hash_array(digest, kind, array)
    return digest.hexdigest()


def field_data(film):
    """The film's field data: scalars, {component: value} for named
    components, lists otherwise."""
    out = {}
    fields = film.GetFieldData()
    for i in range(fields.GetNumberOfArrays()):
        array = fields.GetArray(i)
        if array is None:
            continue
        values = numpy_support.vtk_to_numpy(array).reshape(array.GetNumberOfTuples(), -1).tolist()
        values = [[jsonable(v) for v in row] for row in values]
        parts = [array.GetComponentName(c) for c in range(array.GetNumberOfComponents())]
        if len(values) == 1 and all(parts) and len(parts) > 1:
            out[array.GetName()] = dict(zip(parts, values[0]))
        elif len(parts) == 1:
            flat = [row[0] for row in values]
            out[array.GetName()] = flat[0] if len(flat) == 1 else flat
        else:
            out[array.GetName()] = values
    return out


def expected_metadata(image, t, digest):
    return {"format": image_set.FORMAT, "image": image["image"], "snapshot": image["snapshot"],
            "time": t, "properties": image["properties"], "varied": image["varied"],
            "outputs": plan.outputs, "input_sha256": digest, "software": software}


def is_done(path, expected):
    record = image_set.sound_record(path) if os.path.exists(path) else None
    return record is not None and all(record[1].get(k) == v for k, v in expected.items())


def render(image, t, expected):
    """Renders `image` and returns its (arrays, metadata), or fails."""
    apply(image["settings"], describe(image))
    want_map = any(o in MAP_ARRAYS for o in plan.outputs)
    if want_map:
        update(alg, 1, t)  # the film and the map in one render
    update(alg, 0, t)
    film = alg.GetOutputDataObject(0)
    if alg.GetErrorCode() or film.GetPointData().GetArray("Irradiance") is None:
        raise RuntimeError("%s: the filter produced no image (see its error above)"
                           % describe(image))
    view = image["properties"]["ViewAxis"]
    arrays = {}
    for output in plan.outputs:
        source = alg.GetOutputDataObject(1) if output in MAP_ARRAYS else film
        if source.GetPointData().GetArray(output) is None:
            raise RuntimeError("%s: the filter gave no %s array" % (describe(image), output))
        arrays[image_set.ARRAYS[output]] = film_uv(source, view, output)
    metadata = dict(expected)
    metadata["field_data"] = field_data(film)
    return arrays, metadata


# --- this rank's images ----------------------------------------------------------------------
os.makedirs(os.path.join(args.output, "images"), exist_ok=True)
if rank == 0:
    # An index of an earlier plan must not stand beside this run's images.
    for stale in ("images.csv", "set.json"):
        if os.path.exists(os.path.join(args.output, stale)):
            os.remove(os.path.join(args.output, stale))
mine = images[rank::ranks]
reader_alg = reader.GetClientSideObject()
hashes = {}
failed = 0
rendered = kept = 0
render_seconds = 0.0
for done, image in enumerate(mine, 1):
    # Any failure stops this rank's images but still reaches the ranks'
    # meeting below, so that no rank waits there for one that died.
    try:
        s = image["snapshot"]
        t = times[s] if times else None
        if s not in hashes:
            update(reader_alg, 0, t)
            hashes[s] = input_sha256(reader_alg.GetOutputDataObject(0))
        name = image_set.image_name(image["image"])
        path = os.path.join(args.output, name)
        expected = expected_metadata(image, t, hashes[s])
        tag = "%s%s" % ("rank %d: " % rank if ranks > 1 else "", describe(image))
        if is_done(path, expected):
            kept += 1
            print("%s: done and verified, kept (%d/%d)" % (tag, done, len(mine)), flush=True)
            continue
        start = time.perf_counter()
        arrays, metadata = render(image, t, expected)
        image_set.write_record(path, arrays, metadata)
    except Exception as e:  # noqa: BLE001 (reported, then the ranks meet)
        print("%s: %s: %s" % (PROGRAM, describe(image), e), file=sys.stderr, flush=True)
        failed = 1
        break
    rendered += 1
    took = time.perf_counter() - start
    render_seconds += took
    # Time left from this run's renders alone (kept images cost nothing).
    left = render_seconds / rendered * (len(mine) - done)
    print("%s -> %s (%d/%d, %.2f s, about %.0f s left)"
          % (tag, name, done, len(mine), took, left), flush=True)

# --- the ranks meet once: the index ------------------------------------------------------------
if ranks > 1:
    controller = vtkMultiProcessController.GetGlobalController()
    mine_failed, all_failed = vtkIntArray(), vtkIntArray()
    mine_failed.InsertNextValue(failed)
    all_failed.SetNumberOfValues(1)
    controller.AllReduce(mine_failed, all_failed, vtkCommunicator.SUM_OP)
    failed = all_failed.GetValue(0)
if failed:
    fail("%d rank(s) stopped on an error: the set is incomplete (rerun to resume)" % failed)
if rank == 0:
    records = []
    first = None  # image 0's arrays: the layout set.json gives
    for image in images:
        path = os.path.join(args.output, image_set.image_name(image["image"]))
        record = image_set.sound_record(path)
        if record is None:
            fail("%s is missing or damaged after the run" % path)
        first = record[0] if first is None else first
        records.append(record[1])
    snapshots = {}
    for m in records:
        snapshots.setdefault(m["snapshot"], {"snapshot": m["snapshot"], "time": m["time"],
                                             "input_sha256": m["input_sha256"]})
    manifest = {
        "format": image_set.FORMAT,
        "software": software,
        "inputs": args.files,
        "plan": plan.raw,
        "snapshots": [snapshots[k] for k in sorted(snapshots)],
        "image_count": len(images),
        "varied_properties": plan.varied_names(),
        "outputs": plan.outputs,
        "arrays": {k: {"dtype": v.dtype.str, "shape_of_image_0": list(v.shape),
                       "axes": "v, u" + (", component" if v.ndim == 3 else "")}
                   for k, v in first.items()},
    }
    image_set.write_index(args.output, manifest, records)
    print("%s: %d images in %s (rank 0 rendered %d and kept %d; %.1f s of rendering)"
          % (PROGRAM, len(images), args.output, rendered, kept, render_seconds), flush=True)
