#!/usr/bin/env bash
# Runs a command under a virtual X display of its own: Debian's ParaView
# renders through X only, so Show, Render and SaveScreenshot need a display
# even in pvbatch. Xvfb picks a free display itself and names it on a pipe
# once it accepts connections (-displayfd): parallel and back-to-back runs
# never share or race for a display number. -noreset: by default Xvfb resets
# when its last client disconnects, and a connection opened during the reset
# fails ("bad X server connection", SIGABRT); ParaView opens and closes a
# probing connection just before its render window's. The display takes local
# clients only (-nolisten tcp). The command's exit status is returned; INT and
# TERM reach the command, and Xvfb goes with the script.
#   scripts/headless.sh pvbatch script.py ...
set -euo pipefail
[ $# -gt 0 ] || { echo "usage: $0 COMMAND [ARGUMENTS...]" >&2; exit 2; }
command -v Xvfb >/dev/null || { echo "headless: Xvfb is missing (Debian: xvfb)" >&2; exit 2; }
work=$(mktemp -d)
xvfb=
child=
cleanup() {
  if [ -n "$child" ]; then kill "$child" 2>/dev/null || true; fi
  if [ -n "$xvfb" ]; then kill "$xvfb" 2>/dev/null || true; wait "$xvfb" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 143' TERM
trap 'exit 130' INT
mkfifo "$work/display"
# Not on the caller's stdin or stdout: a caller reading them is never held
# open by the server.
Xvfb -displayfd 3 -noreset -screen 0 1280x1024x24 -nolisten tcp \
  3>"$work/display" </dev/null >"$work/xvfb.log" 2>&1 &
xvfb=$!
if ! read -r -t 30 number <"$work/display"; then
  echo "headless: Xvfb did not start:" >&2
  cat "$work/xvfb.log" >&2
  exit 2
fi
set +e
DISPLAY=":$number" "$@" &
child=$!
wait "$child"
status=$?
child=
set -e
if [ "$status" -ne 0 ] && [ -s "$work/xvfb.log" ]; then
  echo "headless: the command exited with $status; Xvfb said:" >&2
  cat "$work/xvfb.log" >&2
fi
exit "$status"
