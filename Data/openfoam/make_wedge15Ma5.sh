#!/bin/bash
# Runs OpenFOAM 1912's rhoCentralFoam wedge15Ma5 tutorial (Mach 5 flow onto a 15 degree
# ramp, an attached oblique shock) at the tutorial's own mesh and writes a small ASCII case
# for ParaView's OpenFOAM reader.
# Usage: bash Data/openfoam/make_wedge15Ma5.sh [OUTDIR]   (default: this script's folder)
set -e
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$here}
. "$here/foam_case.sh"
foam_env
set -u

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

case=$work/wedge15Ma5
foam_copy wedge15Ma5 "$case"
foam_run "$case" blockMesh
# Written at t = 0.1 and at the end, t = 0.2.
foam_set "$case/system/controlDict" writeInterval 0.1
foam_set "$case/system/controlDict" writeFormat ascii
foam_set "$case/system/controlDict" writeCompression off
foam_run "$case" rhoCentralFoam
foam_export "$case" 0.2 "$out/wedge15Ma5"

du -sk "$out/wedge15Ma5"
