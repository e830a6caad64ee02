#!/usr/bin/env bash
# Regenerates Benchmarks/results: builds the harness if needed, measures this
# machine's peak, runs every scene and method family on one core, then writes
# the summary and the plots. A few minutes on one core.
#   bash Benchmarks/run.sh    (BUILD_DIR and RESULTS_DIR override the folders)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
build=${BUILD_DIR:-$root/build-bench}
results=${RESULTS_DIR:-$here/results}

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSCHLIEREN_BUILD_PARAVIEW=OFF
fi
cmake --build "$build" -j2 --target schlieren_speed_error schlieren_peak_probe
mkdir -p "$results"

echo "== peak probe"
"$build/Benchmarks/schlieren_peak_probe" | tee "$results/peak.csv"
echo "== speed against error"
(cd "$root" && "$build/Benchmarks/schlieren_speed_error" --out "$results" \
  --data Data/demo_volume.vti)

# Debian's python3 carries python3-matplotlib; another python3 on PATH may not.
python=python3
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then python=/usr/bin/python3; fi
"$python" "$here/report.py" "$results"
