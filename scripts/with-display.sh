#!/usr/bin/env bash
# Runs a command with an X display: Debian's ParaView/VTK is GLX only, so without DISPLAY
# the command runs under Xvfb (xvfb-run -a).
set -euo pipefail
if [ -n "${DISPLAY:-}" ]; then
  exec "$@"
fi
# A random starting display number avoids races with other xvfb-run instances.
# -noreset: an X server regenerates when its last client disconnects, and a test connecting
# during that (ctest -j2 starts and ends many clients) fails with "bad X server connection".
exec xvfb-run -a -n $((100 + RANDOM % 800)) -s "-screen 0 1280x1024x24 -noreset" "$@"
