#!/usr/bin/env bash
# Installs the Debian 12 packages the build and the tests need. Idempotent and
# quiet when everything is already there; prints apt's log only on failure.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libtbb-dev libfftw3-dev libeigen3-dev
  googletest libgtest-dev libbenchmark-dev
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
