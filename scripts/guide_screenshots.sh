#!/usr/bin/env bash
# The screenshots of docs/USER-GUIDE.md, from the ParaView desktop application under Xvfb
# (the approach of scripts/gui_screenshot.sh: an XML test script drives the GUI, paraview's
# Python shell converts Xvfb's framebuffer to PNG with scripts/gui_screenshot_helper.py):
#   guide-representation-menu.png  the Representation combo box opened, Hybrid Volume in it
#   guide-timer-log.png            Tools > Timer Log after a Hybrid Volume render
#
#   scripts/guide_screenshots.sh [OUT_DIR]   (default: docs/images)
#
# Each picture is its own paraview run (~30-60 s). Environment: BUILD_DIR (default: build),
# CELLS (default 200000).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$here/build}"
outdir="$(realpath -m "${1:-$here/docs/images}")"
cells="${CELLS:-200000}"
size=1400x900
plugin_dir="$build/lib/paraview-plugins/HybridVolume"
[ -f "$plugin_dir/HybridVolume.so" ] || { echo "guide_screenshots.sh: no plugin in $plugin_dir (build first)" >&2; exit 1; }
command -v Xvfb >/dev/null || { echo "guide_screenshots.sh: Xvfb not found" >&2; exit 1; }
mkdir -p "$outdir"

work="$(mktemp -d /tmp/guide_screenshots.XXXXXX)"
xvfb_pid=""
cleanup() {
  if [ -n "$xvfb_pid" ]; then kill "$xvfb_pid" 2>/dev/null || true; wait "$xvfb_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

display=$((300 + RANDOM % 500))
while [ -e "/tmp/.X$display-lock" ] || [ -e "/tmp/.X11-unix/X$display" ]; do display=$((display + 1)); done
mkdir -p "$work/fb"
Xvfb ":$display" -screen 0 "${size}x24" -fbdir "$work/fb" -nolisten tcp -noreset -nocursor >"$work/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 100); do
  [ -S "/tmp/.X11-unix/X$display" ] && [ -s "$work/fb/Xvfb_screen0" ] && break
  kill -0 "$xvfb_pid" 2>/dev/null || { cat "$work/xvfb.log" >&2; echo "guide_screenshots.sh: Xvfb failed" >&2; exit 1; }
  sleep 0.1
done

shell="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget"
properties="pqClientMainWindow/propertiesDock/propertiesPanel"
representation="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox"
# Common start: full-screen window, Sources > Hybrid Volume > Enzo-like Mesh, Apply, the
# Hybrid Volume representation colored by density, the README screenshot's camera and colours.
start() {
  cat <<EOF
<?xml version="1.0" ?>
<pqevents>
  <pqevent object="$shell" command="executeCommand" arguments="import sys; sys.path.insert(0, '$here/scripts'); import gui_screenshot_helper as gsh" />
  <pqevent object="$shell" command="executeCommand" arguments="gsh.fill_screen()" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="500" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuSources" />
  <pqevent object="pqClientMainWindow/menubar/menuSources/Hybrid Volume" command="activate" arguments="EnzoLikeSource" />
  <pqevent object="$shell" command="executeCommand" arguments="paraview.simple.GetActiveSource().NumberOfCells = $cells" />
  <pqevent object="$properties/Accept" command="activate" arguments="" />
  <pqevent object="$representation" command="set_string" arguments="Hybrid Volume" />
  <pqevent object="pqClientMainWindow/variableToolbar/displayColor/Variables" command="set_string" arguments="density" />
  <pqevent object="$shell" command="executeCommand" arguments="gsh.setup()" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="1000" />
EOF
}

run() {  # NAME XML
  local name="$1" xml="$work/$1.xml"
  cat >"$xml"
  rm -f "$outdir/$name" "$outdir/$name.done"
  mkdir -p "$work/config-$name"
  echo "guide_screenshots.sh: $name (paraview on display :$display, $size, $cells cells)"
  DISPLAY=":$display" XDG_CONFIG_HOME="$work/config-$name" GUI_SCREENSHOT_XWD="$work/fb/Xvfb_screen0" \
    GUI_SCREENSHOT_DIR="$outdir" timeout -k 10 600 paraview --dr --exit --plugin-search-paths="$plugin_dir" \
    --plugins=HybridVolume --test-script="$xml" >"$work/$name.log" 2>&1 || {
    grep -v "Available widget" "$work/$name.log" | tail -30 >&2
    echo "guide_screenshots.sh: paraview failed ($name)" >&2
    exit 1
  }
  if [ ! -s "$outdir/$name.done" ]; then
    tail -30 "$work/$name.log" >&2
    echo "guide_screenshots.sh: $name was not written" >&2
    exit 1
  fi
  echo "guide_screenshots.sh: wrote $outdir/$name ($(stat -c %s "$outdir/$name") bytes; x y w h = $(cat "$outdir/$name.done"))"
  rm -f "$outdir/$name.done"
}

# The representation combo box opened by a click (its popup lists the types).
{ start; cat <<EOF
  <pqevent object="$shell" command="executeCommand" arguments="gsh.click(560, 81)" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="1500" />
  <pqevent object="$shell" command="executeCommand" arguments="gsh.capture_as('guide-representation-menu.png', (0, 0, 1000, 330))" />
</pqevents>
EOF
} | run guide-representation-menu.png

# Tools > Timer Log after a render (one more still render, so that it is the last event).
{ start; cat <<EOF
  <pqevent object="$shell" command="executeCommand" arguments="paraview.simple.Render()" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuTools" />
  <pqevent object="pqClientMainWindow/menubar/menuTools" command="activate" arguments="actionToolsTimerLog" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="1000" />
  <pqevent object="$shell" command="executeCommand" arguments="gsh.move_window('Timer Log', 300, 60, 1000, 800)" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="1500" />
  <pqevent object="$shell" command="executeCommand" arguments="gsh.capture_as('guide-timer-log.png', (300, 60, 1000, 800))" />
</pqevents>
EOF
} | run guide-timer-log.png
