#!/usr/bin/python3
"""Make Data/demo_volume.vti, the bundled demo density volume.

A 0.088 m cube of air (89^3 points, 1 mm apart, SI units) holding two analytic
compressible-flow features side by side:

  * a spherical blast wave (Sedov-Taylor-like): a thin dense shell at radius
    R behind a tanh shock front, an exponential post-shock decay inwards, and
    a rarefied hot core;
  * a rising hot buoyant plume: a Gaussian column whose width grows linearly
    with height and whose centreline temperature excess decays like a
    point-source plume, with a meandering centreline, a vortex-ring head and
    a band-limited "turbulent" modulation from seeded plane-wave modes.

Density rho [kg/m^3] is written as point data (Float32, name "rho") in VTK
XML ImageData, little-endian, UInt64 header, the array inline as one base64
block (format="binary", no compression). Inline base64 keeps the file valid
XML: Debian 12's ParaView 5.11 (VTK 9.2) cannot read raw appended data since
Debian's expat update that enabled reparse deferral (VTK issue 19258), so a
raw file would not open there. Needs only Python 3 and NumPy (Debian:
/usr/bin/python3 with python3-numpy).

    python3 Data/make_demo_volume.py            # writes Data/demo_volume.vti
    python3 Data/make_demo_volume.py -o X.vti   # somewhere else

Everything is deterministic (fixed seed). After writing, the file is parsed
back and checked (header, length, finiteness, positivity, ambient faces).
"""

import argparse
import base64
import hashlib
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

# --------------------------------------------------------------------------
# Parameters (SI units: m, kg/m^3)
# --------------------------------------------------------------------------
RHO_AMBIENT = 1.2          # ambient air density [kg/m^3]
N = 89                     # points per axis
SPACING = 0.001            # point spacing [m]
L = SPACING * (N - 1)      # box edge: 0.088 m
ORIGIN = (-0.044, -0.044, -0.044)
SEED = 20240611            # seed of the plume's perturbation modes

# Blast wave (spherical, centre C, shock radius R).
BLAST_CENTRE = (-0.015, 0.0, 0.002)
BLAST_R = 0.0125           # shock radius [m]
BLAST_FRONT_W = 0.0013     # tanh half-width of the shock front [m] (10-90 %: 2.9 mm)
BLAST_DECAY = 0.003        # e-folding length of the post-shock decay [m]
BLAST_PLATEAU = 1.5        # the decay starts BLAST_PLATEAU * BLAST_FRONT_W behind the front
BLAST_GAMMA = 1.4
BLAST_MACH = 2.0           # shock Mach number: sets the post-shock density
BLAST_RHO_CORE = 0.30      # density of the hot core [kg/m^3]

# Plume (axis along +z, rising from a source near the bottom).
PLUME_X0 = (0.016, 0.0)    # mean axis position (x, y) [m]
PLUME_Z_SOURCE = -0.030    # source height [m]
PLUME_Z_VIRTUAL = -0.055   # virtual origin of the plume [m]
PLUME_Z_HEAD = 0.026       # height of the plume head [m]
PLUME_SPREAD = 0.085       # Gaussian half-width b(z) = SPREAD * (z - z_virtual)
PLUME_THETA0 = 1.5         # temperature excess (T - Ta)/Ta at the source
PLUME_ENDS_W = 0.0015      # tanh half-width of the source and head ends [m]
PLUME_MEANDER = 0.0012     # amplitude of each of the centreline meander modes [m]
PLUME_TURB = 0.35          # amplitude of the log-modulation (turbulence)
PLUME_N_MODES = 48         # number of seeded plane-wave modes
PLUME_LAMBDA = (0.0045, 0.012)  # wavelength range of the modes [m] (>= 4.5 cells)

EDGE_MARGIN = 0.004        # width of the taper to exact ambient at the faces [m]

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_OUT = os.path.join(HERE, "demo_volume.vti")


def grid():
    """World coordinates of the points, arrays indexed [k, j, i] (x fastest)."""
    ax = [ORIGIN[a] + SPACING * np.arange(N, dtype=np.float64) for a in range(3)]
    z, y, x = np.meshgrid(ax[2], ax[1], ax[0], indexing="ij")
    return x, y, z


def smooth_max0(d, w):
    """Softplus: a smooth max(d, 0) over the width w."""
    return w * np.logaddexp(0.0, d / w)


def blast_wave(x, y, z):
    """Density of a Sedov-Taylor-like spherical blast wave [kg/m^3]."""
    g, m = BLAST_GAMMA, BLAST_MACH
    rho_shock = RHO_AMBIENT * (g + 1.0) * m * m / ((g - 1.0) * m * m + 2.0)
    cx, cy, cz = BLAST_CENTRE
    r = np.sqrt((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2)
    # Behind the front: a short plateau at rho_shock, then an exponential
    # decay to the core (softplus-rounded corner, so the profile is smooth).
    r_plateau = BLAST_R - BLAST_PLATEAU * BLAST_FRONT_W
    behind = smooth_max0(r_plateau - r, 0.5 * BLAST_FRONT_W)
    inner = BLAST_RHO_CORE + (rho_shock - BLAST_RHO_CORE) * np.exp(-behind / BLAST_DECAY)
    # The front itself: tanh from the shocked gas to ambient air.
    s = 0.5 * (1.0 - np.tanh((r - BLAST_R) / BLAST_FRONT_W))
    return RHO_AMBIENT + (inner - RHO_AMBIENT) * s


def plume_theta(x, y, z):
    """Temperature excess (T - Ta)/Ta of the rising plume (>= 0)."""
    rng = np.random.default_rng(SEED)
    # Meandering centreline: three sine modes in z for x and for y.
    kz = 2.0 * np.pi / np.array([0.045, 0.027, 0.016])
    ph = rng.random((2, 3)) * 2.0 * np.pi
    zeta = np.clip((z - PLUME_Z_SOURCE) / (PLUME_Z_HEAD - PLUME_Z_SOURCE), 0.0, 1.0)
    grow = zeta ** 1.5                       # laminar at the source, wandering up high
    xc = PLUME_X0[0] + PLUME_MEANDER * grow * sum(np.sin(kz[i] * z + ph[0, i]) for i in range(3))
    yc = PLUME_X0[1] + PLUME_MEANDER * grow * sum(np.sin(kz[i] * z + ph[1, i]) for i in range(3))
    rr2 = (x - xc) ** 2 + (y - yc) ** 2

    h = np.maximum(z - PLUME_Z_VIRTUAL, 1e-4)
    hs = PLUME_Z_SOURCE - PLUME_Z_VIRTUAL
    b = PLUME_SPREAD * h                     # Gaussian half-width
    theta_c = PLUME_THETA0 * (hs / h) ** (5.0 / 3.0)   # point-source plume decay
    ends = (0.5 * (1.0 + np.tanh((z - PLUME_Z_SOURCE) / PLUME_ENDS_W))
            * 0.5 * (1.0 + np.tanh((PLUME_Z_HEAD - z) / PLUME_ENDS_W)))
    column = theta_c * np.exp(-rr2 / (b * b)) * ends

    # Vortex-ring head: a hot torus around the top of the column.
    bh = PLUME_SPREAD * (PLUME_Z_HEAD - PLUME_Z_VIRTUAL)
    th_h = PLUME_THETA0 * (hs / (PLUME_Z_HEAD - PLUME_Z_VIRTUAL)) ** (5.0 / 3.0)
    ring_a, ring_c = 1.1 * bh, 0.55 * bh
    rho_cyl = np.sqrt(rr2)
    head = 1.3 * th_h * np.exp(-((rho_cyl - ring_a) ** 2 + (z - PLUME_Z_HEAD) ** 2) / ring_c ** 2)

    # Band-limited "turbulence": a sum of plane waves with seeded directions,
    # wavelengths and phases, normalised to unit RMS, growing with height.
    u = rng.random((PLUME_N_MODES, 4))
    cos_t = 2.0 * u[:, 0] - 1.0
    sin_t = np.sqrt(1.0 - cos_t ** 2)
    phi = 2.0 * np.pi * u[:, 1]
    lam = PLUME_LAMBDA[0] * (PLUME_LAMBDA[1] / PLUME_LAMBDA[0]) ** u[:, 2]
    phase = 2.0 * np.pi * u[:, 3]
    k = 2.0 * np.pi / lam
    noise = np.zeros_like(x)
    for i in range(PLUME_N_MODES):
        kx, ky, kzz = k[i] * sin_t[i] * np.cos(phi[i]), k[i] * sin_t[i] * np.sin(phi[i]), k[i] * cos_t[i]
        noise += np.cos(kx * x + ky * y + kzz * z + phase[i])
    noise *= np.sqrt(2.0 / PLUME_N_MODES)
    turb = np.exp(PLUME_TURB * (0.25 + 0.75 * zeta) * noise)

    return (column + head) * turb


def edge_taper(x, y, z):
    """1 inside, smoothly 0 on the faces (C1 smoothstep over EDGE_MARGIN)."""
    w = np.ones_like(x)
    for c, a in ((x, 0), (y, 1), (z, 2)):
        lo, hi = ORIGIN[a], ORIGIN[a] + L
        d = np.minimum(c - lo, hi - c) / EDGE_MARGIN
        t = np.clip(d, 0.0, 1.0)
        w *= t * t * (3.0 - 2.0 * t)
    return w


def make_density():
    x, y, z = grid()
    rho = blast_wave(x, y, z) / (1.0 + plume_theta(x, y, z))  # plume heats at constant pressure
    tapered = RHO_AMBIENT + edge_taper(x, y, z) * (rho - RHO_AMBIENT)
    # How much the taper changed the field (it should only trim far tails).
    taper_max = float(np.max(np.abs(tapered - rho)))
    rho = tapered.astype(np.float32)
    for sl in (np.s_[0, :, :], np.s_[-1, :, :], np.s_[:, 0, :],
               np.s_[:, -1, :], np.s_[:, :, 0], np.s_[:, :, -1]):
        rho[sl] = np.float32(RHO_AMBIENT)
    return rho, taper_max


def fmt(v):
    return repr(float(v))


def write_vti(path, rho):
    nz, ny, nx = rho.shape
    data = np.ascontiguousarray(rho, dtype="<f4").tobytes()
    # Uncompressed binary: one base64 stream of [UInt64 byte count][data].
    b64 = base64.b64encode(np.uint64(len(data)).astype("<u8").tobytes() + data)
    ext = f"0 {nx - 1} 0 {ny - 1} 0 {nz - 1}"
    header = (
        '<?xml version="1.0"?>\n'
        '<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" header_type="UInt64">\n'
        f'  <ImageData WholeExtent="{ext}" Origin="{" ".join(fmt(o) for o in ORIGIN)}" '
        f'Spacing="{fmt(SPACING)} {fmt(SPACING)} {fmt(SPACING)}" Direction="1 0 0 0 1 0 0 0 1">\n'
        f'    <Piece Extent="{ext}">\n'
        '      <PointData Scalars="rho">\n'
        '        <DataArray type="Float32" Name="rho" NumberOfComponents="1" format="binary" '
        f'RangeMin="{fmt(rho.min())}" RangeMax="{fmt(rho.max())}">\n'
        '          '
    ).encode("ascii")
    footer = (
        '\n        </DataArray>\n'
        '      </PointData>\n'
        '      <CellData>\n'
        '      </CellData>\n'
        '    </Piece>\n'
        '  </ImageData>\n'
        '</VTKFile>\n'
    ).encode("ascii")
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(header)
        f.write(b64)
        f.write(footer)
    os.replace(tmp, path)


def read_vti(path):
    """Reader for the files write_vti makes (a real XML parse, stdlib only).

    Returns (attributes by element, dims, byte count, rho indexed [k, j, i])."""
    root = ET.parse(path).getroot()
    im = root.find("ImageData")
    da = im.find("Piece/PointData/DataArray")
    a = {"VTKFile": dict(root.attrib), "ImageData": dict(im.attrib), "DataArray": dict(da.attrib)}
    blob = base64.b64decode("".join(da.text.split()), validate=True)
    nbytes = int(np.frombuffer(blob, "<u8", 1, 0)[0])
    assert len(blob) == 8 + nbytes, (len(blob), nbytes)
    e = [int(v) for v in im.attrib["WholeExtent"].split()]
    dims = (e[1] - e[0] + 1, e[3] - e[2] + 1, e[5] - e[4] + 1)
    vals = np.frombuffer(blob, "<f4", nbytes // 4, 8)
    return a, dims, nbytes, vals.reshape(dims[2], dims[1], dims[0])


def check(path):
    a, dims, nbytes, rho = read_vti(path)
    v = a["VTKFile"]
    assert v["type"] == "ImageData" and v["version"] == "1.0", v
    assert v["byte_order"] == "LittleEndian" and v["header_type"] == "UInt64", v
    d = a["DataArray"]
    assert d["type"] == "Float32" and d["Name"] == "rho" and d["format"] == "binary", d
    assert dims == (N, N, N), dims
    assert nbytes == 4 * N ** 3 and rho.size == int(np.prod(dims)), (nbytes, rho.size)
    origin = [float(s) for s in a["ImageData"]["Origin"].split()]
    spacing = [float(s) for s in a["ImageData"]["Spacing"].split()]
    assert np.allclose(origin, ORIGIN, rtol=0, atol=1e-15) and np.allclose(spacing, SPACING, rtol=1e-15)
    assert np.all(np.isfinite(rho)) and rho.min() > 0.0
    amb = np.float32(RHO_AMBIENT)
    for f in (rho[0], rho[-1], rho[:, 0], rho[:, -1], rho[:, :, 0], rho[:, :, -1]):
        assert np.all(f == amb)
    # Largest jump between neighbouring points, relative to the total range:
    jump = max(float(np.max(np.abs(np.diff(rho.astype(np.float64), axis=ax)))) for ax in range(3))
    return {
        "file": path,
        "bytes": os.path.getsize(path),
        "sha256": hashlib.sha256(open(path, "rb").read()).hexdigest(),
        "dims": dims,
        "origin": origin,
        "spacing": spacing,
        "points": rho.size,
        "rho_min": float(rho.min()),
        "rho_max": float(rho.max()),
        "max_neighbour_jump": jump,
    }


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("-o", "--output", default=DEFAULT_OUT, help="output .vti (default: %(default)s)")
    args = p.parse_args(argv)
    rho, taper_max = make_density()
    write_vti(args.output, rho)
    info = check(args.output)
    info["taper_trimmed_max"] = taper_max
    for k, v in info.items():
        print(f"{k}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
