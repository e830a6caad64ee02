#!/usr/bin/env bash
# Runs a command under a virtual X display of its own: Debian's ParaView
# renders through X only, so Show, Render and SaveScreenshot need a display
# even in pvbatch. Xvfb picks a free display itself and names it on a pipe
# once it accepts connections (-displayfd): parallel and back-to-back runs
# never share or race for a display number. -noreset: by default Xvfb resets
# when its last client disconnects, and a connection opened during the reset
# fails ("bad X server connection", SIGABRT); ParaView opens and closes a
# probing connection just before its render window's. The display takes local
# clients only (-nolisten tcp). The command's exit status is returned.
#   scripts/headless.sh pvbatch script.py ...
set -euo pipefail
[ $# -gt 0 ] || { echo "usage: $0 COMMAND [ARGUMENTS...]" >&2; exit 2; }
command -v Xvfb >/dev/null || { echo "headless: Xvfb is missing (Debian: xvfb)" >&2; exit 2; }
work=$(mktemp -d)
xvfb=
cleanup() {
  if [ -n "$xvfb" ]; then kill "$xvfb" 2>/dev/null || true; wait "$xvfb" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
mkfifo "$work/display"
Xvfb -displayfd 3 -noreset -screen 0 1280x1024x24 -nolisten tcp \
  3>"$work/display" 2>"$work/xvfb.log" &
xvfb=$!
if ! read -r -t 30 number <"$work/display"; then
  echo "headless: Xvfb did not start:" >&2
  cat "$work/xvfb.log" >&2
  exit 2
fi
set +e
DISPLAY=":$number" "$@"
status=$?
set -e
exit $status
