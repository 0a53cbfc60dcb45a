#!/usr/bin/env bash
# The README's screenshot of the ParaView desktop application with the "Hybrid Volume"
# representation: the whole main window (Pipeline Browser, Properties panel showing the
# "Hybrid Volume" group, the render view, the Color Map Editor with the opacity function).
#
#   scripts/gui_screenshot.sh [OUT.png]     (default: docs/images/paraview-gui-hybrid-volume.png)
#
# It starts its own Xvfb (1400x900x24, framebuffer in an XWD file via -fbdir), plays an XML
# test script in paraview (Sources > Hybrid Volume > Enzo-like Mesh, Apply, representation
# and coloring combo boxes, Color Map Editor), and from paraview's Python shell converts the
# framebuffer to PNG with scripts/gui_screenshot_helper.py, cropped to the main window.
# The dock separators are dragged at fixed positions of the 1400x900 layout (the left dock
# made wider, the Pipeline Browser shorter) and the Properties panel is scrolled to its end,
# where the Display section's "Hybrid Volume" group is, after collapsing the source's and the
# view's sections. Takes ~30 s. Environment: BUILD_DIR (default: build), CELLS (default 200000).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$here/build}"
out="$(realpath -m "${1:-$here/docs/images/paraview-gui-hybrid-volume.png}")"
cells="${CELLS:-200000}"
size=1400x900
plugin_dir="$build/lib/paraview-plugins/HybridVolume"
[ -f "$plugin_dir/HybridVolume.so" ] || { echo "gui_screenshot.sh: no plugin in $plugin_dir (build first)" >&2; exit 1; }
command -v Xvfb >/dev/null || { echo "gui_screenshot.sh: Xvfb not found" >&2; exit 1; }
command -v paraview >/dev/null || { echo "gui_screenshot.sh: paraview not found" >&2; exit 1; }
mkdir -p "$(dirname "$out")"

work="$(mktemp -d /tmp/gui_screenshot.XXXXXX)"
xvfb_pid=""
cleanup() {
  if [ -n "$xvfb_pid" ]; then kill "$xvfb_pid" 2>/dev/null || true; wait "$xvfb_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

# A free display number, then Xvfb with its framebuffer in $work/fb/Xvfb_screen0.
display=$((300 + RANDOM % 500))
while [ -e "/tmp/.X$display-lock" ] || [ -e "/tmp/.X11-unix/X$display" ]; do display=$((display + 1)); done
mkdir -p "$work/fb" "$work/config"
Xvfb ":$display" -screen 0 "${size}x24" -fbdir "$work/fb" -nolisten tcp -noreset -nocursor >"$work/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 100); do
  [ -S "/tmp/.X11-unix/X$display" ] && [ -s "$work/fb/Xvfb_screen0" ] && break
  kill -0 "$xvfb_pid" 2>/dev/null || { cat "$work/xvfb.log" >&2; echo "gui_screenshot.sh: Xvfb failed" >&2; exit 1; }
  sleep 0.1
done

shell="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget"
editor="pqClientMainWindow/colorMapEditorDock/colorMapEditorPanel"
properties="pqClientMainWindow/propertiesDock/propertiesPanel"
panel="$properties/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents"
cat >"$work/screenshot.xml" <<EOF
<?xml version="1.0" ?>
<pqevents>
  <pqevent object="$shell" command="executeCommand" arguments="import sys; sys.path.insert(0, '$here/scripts'); import gui_screenshot_helper as gsh" />
  <pqevent object="$shell" command="executeCommand" arguments="gsh.fill_screen()" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="500" />
  <pqevent object="pqClientMainWindow" command="mousePress" arguments="1,1,0,296,600" />
  <pqevent object="pqClientMainWindow" command="mouseMove" arguments="1,1,0,420,600" />
  <pqevent object="pqClientMainWindow" command="mouseRelease" arguments="1,0,0,420,600" />
  <pqevent object="pqClientMainWindow" command="mousePress" arguments="1,1,0,150,402" />
  <pqevent object="pqClientMainWindow" command="mouseMove" arguments="1,1,0,150,220" />
  <pqevent object="pqClientMainWindow" command="mouseRelease" arguments="1,0,0,150,220" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="300" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuSources" />
  <pqevent object="pqClientMainWindow/menubar/menuSources/Hybrid Volume" command="activate" arguments="EnzoLikeSource" />
  <pqevent object="$shell" command="executeCommand" arguments="paraview.simple.GetActiveSource().NumberOfCells = $cells" />
  <pqevent object="$properties/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" command="set_string" arguments="Hybrid Volume" />
  <pqevent object="pqClientMainWindow/variableToolbar/displayColor/Variables" command="set_string" arguments="density" />
  <pqevent object="pqClientMainWindow/variableToolbar/actionEditColorMap" command="activate" arguments="" />
  <pqevent object="$shell" command="executeCommand" arguments="gsh.setup()" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="1000" />
  <pqevent object="$editor/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/Properties/ColorOpacityEditor/ResetRangeToData" command="activate" arguments="" />
  <pqevent object="$panel/PropertiesButtons/PropertiesButton" command="mousePress" arguments="1,1,0,10,10" />
  <pqevent object="$panel/PropertiesButtons/PropertiesButton" command="mouseRelease" arguments="1,0,0,10,10" />
  <pqevent object="$panel/ViewButtons/ViewButton" command="mousePress" arguments="1,1,0,10,10" />
  <pqevent object="$panel/ViewButtons/ViewButton" command="mouseRelease" arguments="1,0,0,10,10" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="500" />
  <pqevent object="$properties/scrollArea/qt_scrollarea_vcontainer/1QScrollBar0" command="set_int" arguments="100000" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="3000" />
  <pqevent object="$shell" command="executeCommand" arguments="gsh.capture()" />
</pqevents>
EOF

rm -f "$out" "$out.done"
echo "gui_screenshot.sh: paraview on display :$display ($size), $cells cells"
DISPLAY=":$display" XDG_CONFIG_HOME="$work/config" GUI_SCREENSHOT_XWD="$work/fb/Xvfb_screen0" \
  GUI_SCREENSHOT_OUT="$out" timeout -k 10 600 paraview --dr --exit --plugin-search-paths="$plugin_dir" \
  --plugins=HybridVolume --test-script="$work/screenshot.xml" >"$work/paraview.log" 2>&1 || {
  grep -v "Available widget" "$work/paraview.log" | tail -30 >&2
  echo "gui_screenshot.sh: paraview failed" >&2
  exit 1
}
if [ ! -s "$out.done" ]; then
  tail -30 "$work/paraview.log" >&2
  echo "gui_screenshot.sh: no screenshot was written" >&2
  exit 1
fi
echo "gui_screenshot.sh: wrote $out ($(stat -c %s "$out") bytes; x y w h = $(cat "$out.done"))"
rm -f "$out.done"
