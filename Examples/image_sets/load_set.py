"""Reads an image set (scripts/render_image_set.py) into numpy arrays with its parameters.

    python3 Examples/image_sets/load_set.py SET        (Debian's python3 with python3-numpy, or pvpython)

Prints what the set holds, then picks the images of one setting: the pattern for a
training loader (images[k] with rows[k]["properties"] as its label).
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import image_set  # noqa: E402 (the project's reader: numpy only)

folder = sys.argv[1]
images, rows = image_set.load(folder)  # arrays stacked over images; one metadata dict per image
for name, stack in images.items():
    print("%-24s %s %s" % (name, stack.dtype, stack.shape))  # [image, v, u(, component)]

first = rows[0]
print("software %s, input of snapshot %d: sha256 %s"
      % (first["software"], first["snapshot"], first["input_sha256"][:16]))
print("varied: %s" % sorted(first["varied"]))

# The images of the first image's setting, over time: a selection by stored parameters.
same = [k for k, r in enumerate(rows)
        if {p: v for p, v in r["varied"].items() if p != "NoiseSeed"}
        == {p: v for p, v in first["varied"].items() if p != "NoiseSeed"}]
times = [rows[k]["time"] for k in same]
print("%d images share image 0's setting (noise seeds aside), at times %s" % (len(same), times))
irradiance = images["irradiance"][same]  # float32 [n, v, u]; rows run up v (np.flipud to display)
print("their irradiance: mean %.6g, min %.6g, max %.6g"
      % (irradiance.mean(), irradiance.min(), irradiance.max()))
