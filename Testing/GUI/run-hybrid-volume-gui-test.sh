#!/usr/bin/env bash
# Drives the GUI test of the "Hybrid Volume" representation. The ParaView desktop application
# loads the plugin and plays HybridVolumeGUI.xml; its Python steps write before.png (the render
# view before the opacity edit in the Color Map Editor), after.png (after it) and, when all
# their checks passed, marker.txt. Then:
#   - paraview must exit 0 (every XML event and pqcheck played),
#   - marker.txt must exist (ParaView's exit code ignores Python errors),
#   - before.png and after.png must match their baselines within TOLERANCE (max channel
#     difference, 0..255),
#   - the opacity edit must have changed the picture: before.png and after.png must differ by
#     more than MIN_CHANGE (the steps also require >= 5% of the pixels changed by > 8/255).
# Usage: run-hybrid-volume-gui-test.sh PARAVIEW PLUGIN_DIR IMAGE_DIFF OUT_DIR BASELINE_DIR TOLERANCE MIN_CHANGE
# Baselines: BASELINE_DIR/HybridVolumeGUI.png (after the edit), HybridVolumeGUI-before.png.
set -u
if [ $# -ne 7 ]; then
  echo "usage: $0 PARAVIEW PLUGIN_DIR IMAGE_DIFF OUT_DIR BASELINE_DIR TOLERANCE MIN_CHANGE" >&2
  exit 2
fi
paraview="$1" plugin_dir="$2" diff_tool="$3" out="$4" baselines="$5" tolerance="$6" min_change="$7"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ -z "${DISPLAY:-}" ]; then
  echo "GUI test: no X display (run it under scripts/with-display.sh, as scripts/test.sh does)" >&2
  exit 1
fi
rm -rf "$out"
mkdir -p "$out/config"
export HYBRID_VOLUME_GUI_OUT="$out" HYBRID_VOLUME_GUI_STEPS="$here/hybrid_volume_gui_steps.py"
# This run's own settings directory (--dr also ignores the user's saved settings); llvmpipe
# rasterizes in the calling thread.
export XDG_CONFIG_HOME="$out/config" LP_NUM_THREADS=0
start=$(date +%s)
timeout -k 10 300 "$paraview" --dr --exit --plugin-search-paths="$plugin_dir" --plugins=HybridVolume \
  --test-script="$here/HybridVolumeGUI.xml" >"$out/paraview.log" 2>&1
rc=$?
echo "paraview exited with $rc after $(( $(date +%s) - start )) s (log: $out/paraview.log)"
status=0
if [ "$rc" -ne 0 ]; then
  [ "$rc" -eq 124 ] && echo "GUI test: paraview did not finish within 300 s" >&2
  echo "GUI test: paraview failed (an XML event or check failed, or it crashed):" >&2
  grep -v -E "^\s*Available widget|QStandardPaths" "$out/paraview.log" | tail -30 >&2
  status=1
fi
[ -f "$out/steps.log" ] && sed 's/^/  step: /' "$out/steps.log"
if [ -s "$out/marker.txt" ]; then
  echo "GUI test: $(cat "$out/marker.txt")"
else
  echo "GUI test: the Python steps did not all pass (no marker file)" >&2
  status=1
fi
for pair in "before.png|HybridVolumeGUI-before.png" "after.png|HybridVolumeGUI.png"; do
  image="$out/${pair%%|*}" baseline="$baselines/${pair##*|}"
  if [ ! -s "$image" ]; then
    echo "GUI test: no $image" >&2
    status=1
    continue
  fi
  if [ ! -s "$baseline" ]; then
    echo "GUI test: no baseline $baseline (this run's image: $image)" >&2
    status=1
    continue
  fi
  echo "${pair%%|*} vs baseline $baseline:"
  if ! "$diff_tool" "$image" "$baseline" "$tolerance"; then
    echo "GUI test: ${pair%%|*} differs from its baseline by more than $tolerance" >&2
    status=1
  fi
done
if [ -s "$out/before.png" ] && [ -s "$out/after.png" ]; then
  echo "before.png vs after.png (the opacity edit must change the picture by more than $min_change):"
  if "$diff_tool" "$out/before.png" "$out/after.png" "$min_change"; then
    echo "GUI test: editing the opacity function did not change the picture by more than $min_change" >&2
    status=1
  fi
fi
[ "$status" -eq 0 ] && echo "GUI test: passed"
exit "$status"
