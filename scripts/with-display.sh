#!/usr/bin/env bash
# Runs a command with an X display: Debian's ParaView/VTK is GLX only, so without DISPLAY
# the command runs under Xvfb (xvfb-run -a).
set -euo pipefail
if [ -n "${DISPLAY:-}" ]; then
  exec "$@"
fi
# A random starting display number avoids races with other xvfb-run instances.
exec xvfb-run -a -n $((100 + RANDOM % 800)) -s "-screen 0 1280x1024x24" "$@"
