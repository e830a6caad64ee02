"""pvpython test of scripts/render_image_set.py: an image set over a 2-snapshot series.

    pvpython TestImageSet.py <Schlieren.so> <series-dir> <work-dir> plans
    (ctest renders work-dir/plan.json on 1 rank into work-dir/1rank, on 2 into work-dir/2ranks)
    pvpython TestImageSet.py <Schlieren.so> <series-dir> <work-dir> resume
    pvpython TestImageSet.py <Schlieren.so> <series-dir> <work-dir> compare
    pvpython TestImageSet.py <Schlieren.so> <series-dir> <work-dir> bad-plans
    pvpython TestImageSet.py <Schlieren.so> <series-dir> <work-dir> examples
    pvpython TestImageSet.py <Schlieren.so> <series-dir> <work-dir> openfoam
    pvpython TestImageSet.py <Schlieren.so> <series-dir> <work-dir> rank-fails

The series is TestTimeSeries.py's (a density bump moving along x, 3 steps). The plan:
snapshots 0 and 2, a knife edge at 3 angles, 2 camera noise seeds drawn per angle, all four
arrays: 12 images. `resume` kills a 1-rank run after its third image, reruns it and wants
the uninterrupted run's files byte for byte (then damages one image and wants it rendered
again); `compare` wants the 1- and 2-rank sets byte for byte, and each image rendered again
from its stored properties through a fresh pipeline to the same bits; `bad-plans` wants
each bad plan refused, naming its fault, before any image is written; `examples` runs
Examples/image_sets/ on the set (the knife edge's calibration slope within 2 % of its law);
`openfoam` renders OpenFOAM's forward-step case (Data/openfoam) as a set; `rank-fails` wants a
rank that cannot write its image to stop both ranks with the image named. Exits non-zero on
failure.
"""

import filecmp
import glob
import json
import os
import shutil
import signal
import subprocess
import sys

import numpy as np

plugin, series, work, mode = sys.argv[1:5]
here = os.path.dirname(os.path.abspath(__file__))
scripts = os.path.join(here, "..", "..", "scripts")
sys.path.insert(0, scripts)
import image_set  # noqa: E402

INPUTS = sorted(glob.glob(os.path.join(series, "series_*.vti")))
PLAN = {
    "snapshots": [0, 2],
    "set": {"Mode": "Schlieren", "ImageResolution": [160, 160], "Accuracy": "Standard",
            "Sensor": "Camera", "ReadNoise": 2.0, "Cutoff": 0.5, "SourceSize": 0.002},
    "sweep": {"KnifeEdgeAngle": {"range": [0, 90], "count": 3}},
    "draw": {"count": 2, "seed": 11, "NoiseSeed": {"integers": [0, 1000000]}},
    "outputs": ["Irradiance", "Counts", "Deflection", "OpticalPathDifference"],
}
IMAGES = 2 * 3 * 2
failures = []


def check(ok, what):
    print(("ok     " if ok else "FAILED ") + what, flush=True)
    if not ok:
        failures.append(what)


def command(plan_path, out, ranks=1):
    pv = ["pvbatch", "--force-offscreen-rendering"]
    if ranks > 1:
        pv = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", str(ranks),
              "pvbatch", "--symmetric", "--force-offscreen-rendering"]
    return pv + [os.path.join(scripts, "render_image_set.py"), "--plugin", plugin,
                 "--plan", plan_path, "--output", out] + INPUTS


def same_sets(a, b):
    """The two folders hold the same files, byte for byte."""
    names = sorted(os.path.relpath(p, a) for p in glob.glob(os.path.join(a, "**"), recursive=True)
                   if os.path.isfile(p))
    others = sorted(os.path.relpath(p, b) for p in glob.glob(os.path.join(b, "**"),
                                                              recursive=True) if os.path.isfile(p))
    return names == others and all(filecmp.cmp(os.path.join(a, n), os.path.join(b, n),
                                               shallow=False) for n in names), names


if mode == "plans":
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    with open(os.path.join(work, "plan.json"), "w") as f:
        json.dump(PLAN, f, indent=1)
    check(len(INPUTS) == 3, "the series has 3 steps (%d)" % len(INPUTS))
    # The same plan in TOML (docs/guide/image-sets.md) lists the same images.
    from image_set_plan import Plan, read_plan
    toml = os.path.join(work, "plan.toml")
    with open(toml, "w") as f:
        f.write('snapshots = [0, 2]\n'
                'outputs = ["Irradiance", "Counts", "Deflection", "OpticalPathDifference"]\n'
                '[set]\nMode = "Schlieren"\nImageResolution = [160, 160]\n'
                'Accuracy = "Standard"\nSensor = "Camera"\nReadNoise = 2.0\nCutoff = 0.5\n'
                'SourceSize = 0.002\n'
                '[sweep]\nKnifeEdgeAngle = { range = [0, 90], count = 3 }\n'
                '[draw]\ncount = 2\nseed = 11\nNoiseSeed = { integers = [0, 1000000] }\n')
    from_toml, from_json = Plan(read_plan(toml)).images(3), Plan(PLAN).images(3)
    check(from_toml == from_json and len(from_json) == IMAGES,
          "the TOML plan lists the JSON plan's %d images, settings and draws alike"
          % len(from_toml))

elif mode == "resume":
    plan_path = os.path.join(work, "plan.json")
    resumed = os.path.join(work, "resumed")
    shutil.rmtree(resumed, ignore_errors=True)
    run = subprocess.Popen(command(plan_path, resumed), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
    written = 0
    for line in run.stdout:
        written += " -> images/" in line
        if written == 3:
            run.send_signal(signal.SIGKILL)
            break
    run.wait()
    check(run.returncode == -signal.SIGKILL, "the first run was killed (return code %s)"
          % run.returncode)
    left = glob.glob(os.path.join(resumed, "images", "*.npz"))
    check(3 <= len(left) < IMAGES and not os.path.exists(os.path.join(resumed, "images.csv")),
          "the killed run left %d of %d images and no index" % (len(left), IMAGES))
    again = subprocess.run(command(plan_path, resumed), capture_output=True, text=True)
    print(again.stdout[-3000:], again.stderr[-3000:])
    kept = again.stdout.count("done and verified, kept")
    check(again.returncode == 0 and kept == len(left),
          "the rerun kept the %d whole images (kept %d, return code %d)"
          % (len(left), kept, again.returncode))
    same, names = same_sets(os.path.join(work, "1rank"), resumed)
    check(same and len(names) == IMAGES + 2,
          "the resumed set equals the uninterrupted one, byte for byte (%d files)" % len(names))
    # A damaged image (cut short, as a full disk leaves it) is rendered again.
    victim = os.path.join(resumed, image_set.image_name(5))
    with open(victim, "r+b") as f:
        f.truncate(os.path.getsize(victim) // 2)
    check(not image_set.record_is_sound(victim), "the cut image reads as damaged")
    third = subprocess.run(command(plan_path, resumed), capture_output=True, text=True)
    check(third.returncode == 0 and third.stdout.count("done and verified, kept") == IMAGES - 1,
          "the third run kept %d images and rendered the damaged one"
          % third.stdout.count("done and verified, kept"))
    same, _ = same_sets(os.path.join(work, "1rank"), resumed)
    check(same, "after the repair the set equals the uninterrupted one, byte for byte")

elif mode == "compare":
    one, two = os.path.join(work, "1rank"), os.path.join(work, "2ranks")
    same, names = same_sets(one, two)
    check(same and len(names) == IMAGES + 2,
          "1 and 2 ranks wrote the same %d files, byte for byte" % len(names))
    images, rows = image_set.load(one)
    check(images["irradiance"].shape == (IMAGES, 160, 160) and
          images["deflection"].shape == (IMAGES, 160, 160, 2) and
          images["counts"].dtype == np.uint16, "the set loads as stacked arrays %s"
          % {k: v.shape for k, v in images.items()})
    angles = sorted({r["properties"]["KnifeEdgeAngle"] for r in rows})
    seeds = {r["properties"]["NoiseSeed"] for r in rows}
    check(angles == [0.0, 45.0, 90.0] and len(seeds) == IMAGES,
          "the stored settings span the plan (angles %s, %d distinct seeds)" % (angles, len(seeds)))
    check([r["time"] for r in rows] == [0.0] * 6 + [1.0] * 6, "the snapshots' times are stored")
    check(all(r["field_data"]["PowerBudget"]["Source"] > 0 and r["field_data"]["TracedRays"] > 0
              for r in rows), "each image holds its film's field data")
    with open(os.path.join(one, "set.json")) as f:
        manifest = json.load(f)
    check(manifest["image_count"] == IMAGES and len(manifest["snapshots"]) == 2
          and manifest["snapshots"][0]["input_sha256"] != manifest["snapshots"][1]["input_sha256"],
          "set.json lists 2 snapshots with distinct input hashes")
    # Each image again, from its stored properties alone, through a fresh pipeline.
    from paraview.simple import LoadPlugin, OpenDataFile, Delete
    LoadPlugin(plugin, ns=globals())
    reader = OpenDataFile(INPUTS)
    exact = 0
    for r in rows:
        img = SchlierenImage(Input=reader)  # noqa: F821 (the plugin's proxy)
        for name, value in r["properties"].items():
            setattr(img, name, value)
        img.UpdatePipeline(r["time"])  # every output port: the film and the map
        alg = img.GetClientSideObject()
        film, sourcemap = alg.GetOutputDataObject(0), alg.GetOutputDataObject(1)
        from vtkmodules.util import numpy_support
        stored, _ = image_set.read_record(os.path.join(one, image_set.image_name(r["image"])))
        again = {
            "irradiance": film.GetPointData().GetArray("Irradiance"),
            "counts": film.GetPointData().GetArray("Counts"),
            "deflection": sourcemap.GetPointData().GetArray("Deflection"),
            "optical_path_difference": sourcemap.GetPointData().GetArray("OpticalPathDifference"),
        }
        same = all(a is not None for a in again.values())
        for key, array in again.items():
            if array is None:
                continue
            # Film arrays run x fastest; a +Z view's [v, u] is [y, x]: the same order.
            values = numpy_support.vtk_to_numpy(array).reshape(stored[key].shape)
            same = same and values.dtype == stored[key].dtype and np.array_equal(values,
                                                                                 stored[key])
        exact += same
        Delete(img)
    check(exact == IMAGES, "%d of %d images rendered again from their stored properties to the "
          "same bits (all four arrays)" % (exact, IMAGES))

elif mode == "bad-plans":
    cases = [
        ({"set": {"KnifeAngle": 30}}, ["no property KnifeAngle", "KnifeEdgeAngle"]),
        ({"set": {"Mode": "Schlieren"}, "sweep": {"Cutoff": [0.2, 1.5]}},
         ["image 1", "Cutoff=1.5", "must be in [0, 1], got 1.5"]),
        ({"set": {"Mode": "Schlierenn"}}, ["Mode = 'Schlierenn' is refused"]),
        ({"outputs": ["Irradiance", "Counts"]}, ["Counts", "Sensor = 'Camera'"]),
        ({"sweep": {"KnifeEdgeAngle": []}}, ["sweep.KnifeEdgeAngle: an empty list"]),
        ({"draw": {"count": 2, "NoiseSeed": {"normal": [0, 1]}}}, ["draw.NoiseSeed", "uniform"]),
        ({"set": {"Cutoff": 0.4}, "sweep": {"Cutoff": [0.3]}}, ["Cutoff is named in both"]),
        ({"sweeps": {}}, ["unknown plan section(s) sweeps"]),
        ({"snapshots": [0, 7]}, ["snapshots: indices [7] outside 0 .. 2"]),
        ({"set": {"ImageResolution": [-1, 64]}}, ["ImageResolution must be 1 .. 65536"]),
        ({"draw": {"count": 3}}, ["draw names no property to draw", "3 identical images"]),
        ({"snapshots": [0, 0]}, ["snapshots: [0, 0] names a snapshot twice"]),
        ({"snapshots": [True]}, ["snapshots: \"all\", a list of indices"]),
    ]
    for k, (plan, wanted) in enumerate(cases):
        path = os.path.join(work, "bad_%d.json" % k)
        out = os.path.join(work, "bad_%d" % k)
        shutil.rmtree(out, ignore_errors=True)
        with open(path, "w") as f:
            json.dump(plan, f)
        run = subprocess.run(command(path, out), capture_output=True, text=True)
        said = run.stdout + run.stderr
        check(run.returncode != 0 and all(w in said for w in wanted) and not os.path.exists(out),
              "bad plan %d refused before any render, saying %s" % (k, wanted))
        if run.returncode == 0 or not all(w in said for w in wanted):
            print(said[-2000:])

elif mode == "rank-fails":
    # A rank whose image cannot be written (a folder where its temporary file
    # goes) stops with the image named; the other rank does not wait for it.
    out = os.path.join(work, "rank_fails")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(os.path.join(out, image_set.image_name(1) + ".part"))
    small = dict(PLAN, set=dict(PLAN["set"], ImageResolution=[32, 32], Accuracy="Draft"))
    plan_path = os.path.join(work, "small.json")
    with open(plan_path, "w") as f:
        json.dump(small, f)
    try:
        # pvpython is an MPI process of its own: its Open MPI settings must not
        # reach the mpiexec started here.
        env = {k: v for k, v in os.environ.items()
               if not k.startswith(("OMPI_", "PMIX_", "OPAL_", "PRTE_"))}
        run = subprocess.run(command(plan_path, out, ranks=2), capture_output=True, text=True,
                             timeout=200, env=env)
        said = run.stdout + run.stderr
        ok = (run.returncode != 0 and "image 1 (snapshot 0" in said
              and "1 rank(s) stopped on an error" in said
              and not os.path.exists(os.path.join(out, "images.csv")))
        check(ok, "a rank that fails names its image, and both ranks stop without an index")
        if not ok:
            print(said[-3000:])
    except subprocess.TimeoutExpired:
        check(False, "a rank that fails names its image, and both ranks stop (they hung)")

elif mode == "openfoam":
    # A solver's own case as the input: OpenFOAM's forward step (Data/openfoam), one snapshot.
    case = os.path.join(here, "..", "..", "Data", "openfoam", "forwardStep", "forwardStep.foam")
    plan_path, out = os.path.join(work, "openfoam.json"), os.path.join(work, "openfoam")
    shutil.rmtree(out, ignore_errors=True)
    with open(plan_path, "w") as f:
        json.dump({"set": {"Density": ["CELLS", "rho"], "Mode": "Schlieren", "Accuracy": "Draft",
                           "ImageResolution": [240, 80]},
                   "sweep": {"KnifeEdgeAngle": [0, 90]}}, f)
    pv = command(plan_path, out)
    run = subprocess.run(pv[:-len(INPUTS)] + [case], capture_output=True, text=True)
    print(run.stdout[-2000:], run.stderr[-2000:])
    check(run.returncode == 0, "the OpenFOAM case renders as a set")
    if run.returncode == 0:
        images, rows = image_set.load(out)
        check(images["irradiance"].shape == (2, 80, 240)
              and rows[0]["input_sha256"] == rows[1]["input_sha256"]
              and rows[0]["time"] == rows[1]["time"] == 4.0
              and not np.array_equal(images["irradiance"][0], images["irradiance"][1]),
              "2 images of the case's last time (t = 4), one input hash, the two edges differ")

elif mode == "examples":
    one = os.path.join(work, "1rank")
    examples = os.path.join(here, "..", "..", "Examples", "image_sets")
    # pvpython runs them as Debian's python3 would (numpy, no ParaView module used).
    python = shutil.which("pvpython") or "/usr/bin/python3"
    load = subprocess.run([python, os.path.join(examples, "load_set.py"), one],
                          capture_output=True, text=True)
    print(load.stdout, load.stderr)
    check(load.returncode == 0 and "irradiance               float32 (12, 160, 160)" in load.stdout
          and "4 images share image 0's setting" in load.stdout, "load_set.py reads the set")
    stats = os.path.join(work, "time_statistics.npz")
    lab = subprocess.run([python, os.path.join(examples, "compare_with_lab.py"), one,
                          stats], capture_output=True, text=True)
    print(lab.stdout, lab.stderr)
    ratios = [float(line.split()[-1]) for line in lab.stdout.splitlines()
              if len(line.split()) == 5 and line.split()[1] == "40"]
    # The knife edge's law, C = f2 (eps . n) / a, measured from the images' own pixels.
    check(lab.returncode == 0 and len(ratios) == 3 and all(abs(r - 1) < 0.02 for r in ratios),
          "the calibration curves' slopes are f2 / a within 2 %% at 0, 45 and 90 deg: %s" % ratios)
    with np.load(stats) as z:
        check(sorted(z.files) == ["mean_0", "mean_1", "mean_2", "rms_0", "rms_1", "rms_2"]
              and z["mean_0"].shape == (160, 160) and z["rms_0"].max() > 0,
              "the mean and RMS images over time are written")

sys.exit(1 if failures else 0)
