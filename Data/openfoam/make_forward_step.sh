#!/bin/bash
# Runs OpenFOAM 1912's rhoCentralFoam forwardStep tutorial (Mach 3 flow over a step) and
# writes two small ASCII cases for ParaView's OpenFOAM reader:
#   forwardStep      the tutorial's hexahedral mesh at 3/4 of its cell counts
#   forwardStepPoly  the dual (polyDualMesh) of the mesh at 1/2 of the cell counts:
#                    hexahedra inside, polyhedra along the patches
# Usage: bash Data/openfoam/make_forward_step.sh [OUTDIR]   (default: this script's folder)
set -e
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$here}
. "$here/foam_case.sh"
foam_env
set -u

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The tutorial's blocks are (48 16 1), (48 64 1), (192 64 1): 16128 cells, 2.8 MB of ASCII
# mesh alone. Scaled by NUM/DEN so that the whole case stays near 2 MB.
scaled_blocks() { # CASE NUM DEN
    local dict=$1/system/blockMeshDict num=$2 den=$3 nx ny
    for nx in 48 192; do
        for ny in 16 64; do
            sed -i "s/($nx $ny 1)/($((nx * num / den)) $((ny * num / den)) 1)/" "$dict"
        done
    done
}

solve() { # CASE
    # Written at t = 2 and at the end, t = 4; the run is ASCII and uncompressed already.
    foam_set "$1/system/controlDict" writeInterval 2
    foam_set "$1/system/controlDict" writeFormat ascii
    foam_set "$1/system/controlDict" writeCompression off
    foam_run "$1" rhoCentralFoam
}

hex=$work/forwardStep
foam_copy forwardStep "$hex"
scaled_blocks "$hex" 3 4
foam_run "$hex" blockMesh
solve "$hex"
foam_export "$hex" 4 "$out/forwardStep"

poly=$work/forwardStepPoly
foam_copy forwardStep "$poly"
scaled_blocks "$poly" 1 2
foam_run "$poly" blockMesh
# Feature angle 80 degrees: the step's corners and the domain's edges stay sharp.
foam_run "$poly" polyDualMesh 80 -overwrite
solve "$poly"
foam_export "$poly" 4 "$out/forwardStepPoly"

du -sk "$out/forwardStep" "$out/forwardStepPoly"
