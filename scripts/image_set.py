"""The image-set format that scripts/render_image_set.py writes, and its reader.

Plain Python 3 with numpy: no ParaView needed to read a set.

    import image_set
    images, table = image_set.load("SET")        # arrays stacked over images, one dict a row
    record = image_set.read_record("SET/images/image_000003.npz")

A set is a folder:

    SET/set.json            the plan, the software version, the snapshots (time, input hash),
                            the varied properties, the arrays' layout
    SET/images.csv          one row per image: image, file, snapshot, time, each varied
                            property, the file's SHA-256
    SET/images/image_NNNNNN.npz
                            one image: its arrays and its metadata (see read_record)

Every file is a function of the input, the plan and the software version alone:
no dates, no host names, no rank count (the NPZ members carry a fixed date), so
that a set rendered on 1 rank or on N, in one run or resumed, is the same bytes.
"""

import csv
import hashlib
import io
import json
import os
import zipfile

import numpy as np

FORMAT = "schlieren-image-set/1"
# The date every NPZ member carries: zip's earliest, so that files compare by bytes.
_ZIP_DATE = (1980, 1, 1, 0, 0, 0)
# Arrays a set may hold: the name in the plan's "outputs" (the filter's array)
# and the NPZ member. All are [v, u] (rows along v, upwards; columns along u),
# Deflection [v, u, 2].
ARRAYS = {
    "Irradiance": "irradiance",
    "Counts": "counts",
    "Deflection": "deflection",
    "OpticalPathDifference": "optical_path_difference",
}


def image_name(index):
    """The file of image `index`, relative to the set's folder."""
    return os.path.join("images", "image_%06d.npz" % index)


def canonical_json(value):
    """One fixed text for a JSON value: sorted keys, no spaces, shortest exact floats."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


def write_record(path, arrays, metadata):
    """Writes one image's NPZ at `path` atomically (a partial file never takes
    its name). `arrays`: member name -> numpy array; `metadata`: a JSON value,
    stored as the member "metadata" (a 0-d unicode array: np.load reads it
    without pickles)."""
    members = dict(arrays)
    members["metadata"] = np.array(canonical_json(metadata))
    part = path + ".part"
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with zipfile.ZipFile(part, "w", compression=zipfile.ZIP_DEFLATED) as z:
        for name in sorted(members):
            buffer = io.BytesIO()
            np.lib.format.write_array(buffer, np.ascontiguousarray(members[name]),
                                      allow_pickle=False)
            info = zipfile.ZipInfo(name + ".npy", date_time=_ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            z.writestr(info, buffer.getvalue())
    os.replace(part, path)


def read_record(path):
    """One image: (arrays, metadata). arrays: member name -> numpy array
    (irradiance, counts, deflection, optical_path_difference as the set holds
    them); metadata: a dict with
      image, snapshot, time        which image, of which snapshot, at which time (None: untimed)
      properties                   every filter property as set (ParaView's Python names)
      varied                       the properties the plan set for this image, with their values
      field_data                   the film's field data (PowerBudget, TracedRays, GreyRange, ...)
      input_sha256                 the snapshot's data as read (grid and arrays)
      software                     the plugin's and ParaView's versions
      format                       FORMAT"""
    with np.load(path, allow_pickle=False) as z:
        arrays = {name: z[name] for name in z.files if name != "metadata"}
        metadata = json.loads(z["metadata"].item())
    return arrays, metadata


def sound_record(path):
    """(arrays, metadata) as read_record gives them when `path` is a whole
    NPZ (every member's CRC checks, the metadata parses), else None."""
    try:
        with zipfile.ZipFile(path) as z:
            if z.testzip() is not None:
                return None
        return read_record(path)
    except (OSError, ValueError, zipfile.BadZipFile, KeyError, EOFError):
        return None


def record_is_sound(path):
    """True when `path` is a whole NPZ (see sound_record)."""
    return sound_record(path) is not None


def file_sha256(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def cell_text(value):
    """A table cell: numbers as Python writes them exactly, vectors space-separated."""
    if isinstance(value, (list, tuple)):
        return " ".join(cell_text(v) for v in value)
    if value is None:
        return ""
    return repr(value) if isinstance(value, float) else str(value)


def write_index(folder, manifest, records):
    """set.json and images.csv from the manifest (a dict) and the records'
    metadata (a list in image order)."""
    varied = manifest["varied_properties"]
    with open(os.path.join(folder, "images.csv.part"), "w", newline="") as f:
        table = csv.writer(f, lineterminator="\n")
        table.writerow(["image", "file", "snapshot", "time"] + varied + ["sha256"])
        for m in records:
            name = image_name(m["image"])
            table.writerow([m["image"], name.replace(os.sep, "/"), m["snapshot"],
                            cell_text(m["time"])]
                           + [cell_text(m["varied"].get(p)) for p in varied]
                           + [file_sha256(os.path.join(folder, name))])
    os.replace(os.path.join(folder, "images.csv.part"), os.path.join(folder, "images.csv"))
    with open(os.path.join(folder, "set.json.part"), "w") as f:
        json.dump(manifest, f, sort_keys=True, indent=1, allow_nan=False)
        f.write("\n")
    os.replace(os.path.join(folder, "set.json.part"), os.path.join(folder, "set.json"))


def load(folder, arrays=None):
    """The whole set: (stacked, rows). stacked: member name -> one numpy array
    with the images along axis 0 (in image order); rows: the metadata of each
    image (see read_record). `arrays`: the members to load (default: all)."""
    with open(os.path.join(folder, "images.csv"), newline="") as f:
        files = [row["file"] for row in csv.DictReader(f)]
    stacked, rows = {}, []
    for name in files:
        record, metadata = read_record(os.path.join(folder, name))
        for member, values in record.items():
            if arrays is None or member in arrays:
                stacked.setdefault(member, []).append(values)
        rows.append(metadata)
    return {k: np.stack(v) for k, v in stacked.items()}, rows
