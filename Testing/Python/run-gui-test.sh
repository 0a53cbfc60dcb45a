#!/usr/bin/env bash
# Starts the ParaView desktop application with the plugin (loaded by name from its
# directory, as --plugins expects) and a script, and checks the marker file the script
# writes on success. Usage: run-gui-test.sh PLUGIN_DIR PLUGIN_NAME SCRIPT.py MARKER
set -u
dir="$1" name="$2" script="$3" marker="$4"
rm -f "$marker" "$marker.error"
export HYBRID_VOLUME_MARKER="$marker"
timeout 300 paraview --plugin-search-paths="$dir" --plugins="$name" --script="$script"
if [ -s "$marker" ]; then
  echo "GUI test: $(cat "$marker")"
  exit 0
fi
echo "GUI test: the script did not report success (plugin not loaded or source missing)" >&2
[ -f "$marker.error" ] && cat "$marker.error" >&2
exit 1
