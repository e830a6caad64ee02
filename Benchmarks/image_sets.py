"""Throughput of scripts/render_image_set.py: images per minute on the demo volume.

    python3 Benchmarks/image_sets.py <Schlieren.so> [RANKS]

For 256^2 and 512^2 films with the Draft and Standard presets, renders a set of 6 knife-edge
schlieren images of Data/demo_volume.vti (89^3 points; KnifeEdgeAngle 0, 30, ..., 150;
the camera's counts and the irradiance kept) into a temporary folder with pvbatch, on RANKS
ranks (default 1), and prints per set: the images per minute of rendering (from the
renderer's own per-image times; each rank's images run side by side), the wall time of
the whole command (pvbatch's start, the plan's checks and the index included), and the
mean NPZ size. Figures only: nothing is asserted.
"""

import glob
import json
import os
import re
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.join(here, "..")
plugin = sys.argv[1]
ranks = int(sys.argv[2]) if len(sys.argv) > 2 else 1
volume = os.path.join(root, "Data", "demo_volume.vti")
ANGLES = [0, 30, 60, 90, 120, 150]

print("%-9s %-8s %6s %8s %14s %10s %9s" % ("film", "preset", "ranks", "images", "images/min",
                                           "wall (s)", "NPZ (kB)"))
with tempfile.TemporaryDirectory() as work:
    for side in (256, 512):
        for preset in ("Draft", "Standard"):
            plan = {"set": {"Mode": "Schlieren", "ImageResolution": [side, side],
                            "Accuracy": preset, "Sensor": "Camera", "ReadNoise": 3.0},
                    "sweep": {"KnifeEdgeAngle": ANGLES},
                    "outputs": ["Irradiance", "Counts"]}
            path = os.path.join(work, "plan_%d_%s.json" % (side, preset))
            with open(path, "w") as f:
                json.dump(plan, f)
            out = os.path.join(work, "set_%d_%s" % (side, preset))
            command = ["pvbatch", "--force-offscreen-rendering"]
            if ranks > 1:
                command = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", str(ranks),
                           "pvbatch", "--symmetric", "--force-offscreen-rendering"]
            command += [os.path.join(root, "scripts", "render_image_set.py"), "--plugin", plugin,
                        "--plan", path, "--output", out, volume]
            start = time.perf_counter()
            run = subprocess.run(command, capture_output=True, text=True)
            wall = time.perf_counter() - start
            if run.returncode != 0:
                sys.exit("image_sets: %s failed:\n%s" % (" ".join(command), run.stderr[-3000:]))
            # Each rank's render times: the rank's images run one after another.
            per_rank = {}
            for line in run.stdout.splitlines():
                m = re.match(r"(?:rank (\d+): )?image .* \(\d+/\d+, ([0-9.]+) s,", line)
                if m:
                    r = int(m.group(1) or 0)
                    per_rank[r] = per_rank.get(r, 0.0) + float(m.group(2))
            busiest = max(per_rank.values())
            sizes = [os.path.getsize(p) for p in glob.glob(os.path.join(out, "images", "*.npz"))]
            print("%-9s %-8s %6d %8d %14.1f %10.1f %9.0f"
                  % ("%d^2" % side, preset, ranks, len(ANGLES), 60.0 * len(ANGLES) / busiest,
                     wall, sum(sizes) / len(sizes) / 1e3), flush=True)
