#!/usr/bin/env bash
# Sets up, builds once and runs every test in parallel, then checks the C++
# formatting (scripts/check_format.sh): the README's test command.
# SCHLIEREN_CHECK_FORMAT=OFF skips the formatting check (ON by default).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSCHLIEREN_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build build -j "$jobs"
ctest --test-dir build -j "$jobs" --output-on-failure
if [ "${SCHLIEREN_CHECK_FORMAT:-ON}" != "OFF" ]; then
  bash scripts/check_format.sh
fi
