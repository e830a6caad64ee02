"""What a lab computes from a schlieren image set: the knife edge's calibration curve, and the
mean and RMS image over time.

    python3 Examples/image_sets/compare_with_lab.py SET [OUT.npz]

Calibration: on a bench, a lens of known deflection gives the response of the knife edge;
here every image carries its own deflection map (the set's Deflection output, rad), so each
pixel is a calibration point. For each knife-edge angle a the pixels are binned by the
deflection across the edge, eps . n with n = (-sin a, cos a), and the contrast
C = I / I0 - 1 (I0 = 1 - Cutoff, the undisturbed background behind a slit) is averaged per
bin. Below saturation the curve is the line C = f2 (eps . n) / ((1 - Cutoff) SourceSize)
(docs/guide/schlieren.md); the fitted slope is printed beside it.

Mean and RMS over time: the irradiance of the images that share a setting (noise seeds
aside), averaged over their snapshots, and its standard deviation, as a lab averages a run
of frames; written to OUT.npz (default: SET/time_statistics.npz).
"""

import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import image_set  # noqa: E402

folder = sys.argv[1]
out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(folder, "time_statistics.npz")
images, rows = image_set.load(folder, arrays=["irradiance", "deflection"])
if "deflection" not in images:
    sys.exit("compare_with_lab: the set has no Deflection output (add it to the plan's outputs)")

print("knife edge (deg)  bins  fitted slope (1/rad)  expected f2/a (1/rad)  ratio")
by_angle = {}
for k, r in enumerate(rows):
    p = r["properties"]
    if p["Mode"] == "Schlieren" and p["CutoffShape"] == "Knife Edge" and p["SourceShape"] == "Slit":
        by_angle.setdefault(p["KnifeEdgeAngle"], []).append(k)
calibration = {}
for angle, ks in sorted(by_angle.items()):
    p = rows[ks[0]]["properties"]
    a = math.radians(angle)
    across = (-math.sin(a) * images["deflection"][ks, ..., 0]
              + math.cos(a) * images["deflection"][ks, ..., 1]).ravel()
    background = 1.0 - p["Cutoff"]
    contrast = (images["irradiance"][ks] / background - 1.0).ravel()
    expected = p["FocalLength"] / ((1.0 - p["Cutoff"]) * p["SourceSize"])
    # Bins over the deflections present; the line is fitted where the curve is unsaturated
    # (|C| below half of its limits, -1 and Cutoff / (1 - Cutoff)).
    edges = np.linspace(across.min(), across.max(), 41)
    which = np.clip(np.digitize(across, edges) - 1, 0, len(edges) - 2)
    counts = np.bincount(which, minlength=len(edges) - 1)
    sums = np.bincount(which, weights=contrast, minlength=len(edges) - 1)
    filled = counts > 0
    centres = 0.5 * (edges[1:] + edges[:-1])[filled]
    curve = sums[filled] / counts[filled]
    linear = (curve > -0.5) & (curve < 0.5 * p["Cutoff"] / (1.0 - p["Cutoff"]))
    slope = np.polyfit(centres[linear], curve[linear], 1)[0] if linear.sum() >= 2 else float("nan")
    calibration[angle] = (centres, curve)
    print("%16g  %4d  %20.6g  %21.6g  %.4f" % (angle, filled.sum(), slope, expected,
                                              slope / expected))

# Mean and RMS over time, per setting (noise seeds aside).
groups = {}
for k, r in enumerate(rows):
    key = tuple(sorted((n, str(v)) for n, v in r["varied"].items() if n != "NoiseSeed"))
    groups.setdefault(key, []).append(k)
stats = {}
for g, (key, ks) in enumerate(sorted(groups.items())):
    stack = images["irradiance"][ks].astype(np.float64)
    stats["mean_%d" % g] = stack.mean(axis=0)
    stats["rms_%d" % g] = stack.std(axis=0)
    print("setting %d %s: %d images over time, RMS over time up to %.4g"
          % (g, dict(key), len(ks), stats["rms_%d" % g].max()))
np.savez(out, **stats)
print("wrote %s" % out)
