#!/usr/bin/env bash
# Installs the Debian 12 packages the build and the tests need. Idempotent and
# quiet when everything is already there; prints apt's log only on failure.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  clang-format  # scripts/check_format.sh, run by scripts/test.sh
  libtbb-dev libfftw3-dev
  googletest libgtest-dev libbenchmark-dev
  python3-matplotlib  # Benchmarks/report.py plots
  # ParaView 5.11 (its own VTK 9.2) for Filters/, Plugin/ and their tests, with
  # the -dev packages its CMake configuration looks for.
  paraview paraview-dev python3-paraview python3-numpy python3-dev openmpi-bin
  xvfb  # scripts/headless.sh: a display for the screenshot test (ParaView renders through X)
  qtbase5-dev libqt5svg5-dev qttools5-dev qtxmlpatterns5-dev-tools libqt5x11extras5-dev
  libutfcpp-dev libhdf5-openmpi-dev libopenmpi-dev libogg-dev libtheora-dev libnetcdf-dev
  libgdal-dev libavcodec-dev libavformat-dev libswscale-dev libavutil-dev libgl2ps-dev
  libglew-dev libfreetype-dev libdouble-conversion-dev libexpat1-dev libjpeg-dev libpng-dev
  libtiff-dev liblz4-dev liblzma-dev libxml2-dev zlib1g-dev libfontconfig-dev libcgns-dev
  libpugixml-dev libjsoncpp-dev libprotobuf-dev libsqlite3-dev libproj-dev libglvnd-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
log=$(mktemp)
if ! { $sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
       $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
  cat "$log" >&2
  echo "setup: installing ${missing[*]} failed" >&2
  exit 1
fi
rm -f "$log"
