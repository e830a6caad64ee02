#!/usr/bin/env bash
# The demo: sets up, builds the ParaView plugin into build/ and renders a
# shadowgraph and a knife-edge schlieren image of Data/demo_volume.vti headless
# with pvbatch, into build/demo/shadowgraph.png and build/demo/schlieren.png.
# Prints the render times, the image sizes, the schlieren PNG's path and, last,
# the shadowgraph PNG's path.
#   SCHLIEREN_BUILD_DIR   build folder (default: build)
#   extra arguments       passed to Data/render_demo.py (--screen-distance, --resolution,
#                         --focal-length, --source-size, --cutoff, --knife-angle)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${SCHLIEREN_BUILD_DIR:-build}"
bash scripts/setup.sh
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DSCHLIEREN_BUILD_PARAVIEW=ON >/dev/null
cmake --build "$build" -j "$(nproc)" --target Schlieren >/dev/null
plugin="$build/lib/paraview-5.11/plugins/Schlieren/Schlieren.so"
pvbatch --force-offscreen-rendering Data/render_demo.py \
  --plugin "$plugin" --output "$build/demo/shadowgraph.png" \
  --schlieren-output "$build/demo/schlieren.png" "$@"
