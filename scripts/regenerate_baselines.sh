#!/usr/bin/env bash
# Re-renders every picture in Data/Baseline with the build's own tests, writes the old and new
# pictures and their differences side by side for review, and (with --accept) copies the new
# pictures over the baselines. Data/Baseline/README.md says when and how to use it.
#
# Usage: bash scripts/regenerate_baselines.sh [BUILD_DIR] [--accept]
#   BUILD_DIR  a configured and built tree (default: build); the tests need an X display, so
#              without DISPLAY the script runs them under scripts/with-display.sh.
#   --accept   copy the re-rendered pictures that differ into Data/Baseline (then review
#              `git diff --stat Data/Baseline` and commit them with the reason for the change).
# Writes BUILD_DIR/baseline-review/: old/NAME.png (the baseline), new/NAME.png (this build's),
# diff/NAME.png (|new - old| per channel, times 8, so that a 1/255 difference shows as 8/255),
# and summary.txt (per picture: the max channel difference, from HybridVolumeImageDiff).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$(cd "$here/.." && pwd)"
build="build"
accept=0
for a in "$@"; do
  case "$a" in
    --accept) accept=1 ;;
    -h|--help) sed -n '2,15p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) build="$a" ;;
  esac
done
build="$(cd "$build" && pwd)"
diff_tool="$build/bin/HybridVolumeImageDiff"
if [ ! -x "$diff_tool" ]; then
  echo "regenerate_baselines: no $diff_tool (build the tree first: bash scripts/build.sh)" >&2
  exit 2
fi
baselines="$src/Data/Baseline"
review="$build/baseline-review"
rm -rf "$review"
mkdir -p "$review/old" "$review/new" "$review/diff"

# Every baseline, the test that compares with it, and the picture that test writes.
#   baseline                      ctest name                                      written to
pictures=(
  "HybridEnzo-zoom-out.png|HybridVolume.TestRegressionImages|Testing/Temporary/HybridEnzo-zoom-out.png"
  "HybridEnzo-mid-zoom.png|HybridVolume.TestRegressionImages|Testing/Temporary/HybridEnzo-mid-zoom.png"
  "HybridEnzo-zoom-in.png|HybridVolume.TestRegressionImages|Testing/Temporary/HybridEnzo-zoom-in.png"
  "HybridEnzo-inside.png|HybridVolume.TestRegressionImages|Testing/Temporary/HybridEnzo-inside.png"
  "HybridPVBatch-mid-zoom.png|HybridVolume.PVBatch.1|Testing/pvbatch/mid-zoom-1.png"
  "HybridPVBatch-zoom-in-oo.png|HybridVolume.PVBatch.1|Testing/pvbatch/zoom-in-oo-1.png"
  "HybridVolumeGUI-before.png|HybridVolume.GUI.HybridVolumeRepresentation|Testing/GUI/HybridVolumeRepresentation/before.png"
  "HybridVolumeGUI.png|HybridVolume.GUI.HybridVolumeRepresentation|Testing/GUI/HybridVolumeRepresentation/after.png"
)
# Every file in Data/Baseline must be listed above (a new baseline needs its line here).
for f in "$baselines"/*.png; do
  name="$(basename "$f")"
  if ! printf '%s\n' "${pictures[@]}" | grep -q "^$name|"; then
    echo "regenerate_baselines: $name is not listed in $0: add the test that writes it" >&2
    exit 2
  fi
done

tests=$(printf '%s\n' "${pictures[@]}" | cut -d'|' -f2 | sort -u | sed 's/\./\\./g' | paste -sd'|')
for p in "${pictures[@]}"; do
  rm -f "$build/${p##*|}"
done
echo "regenerate_baselines: running ^($tests)\$ in $build (they fail where a picture changed)"
run=(ctest -R "^($tests)\$" --output-on-failure)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
if [ -z "${DISPLAY:-}" ]; then
  run=(bash "$src/scripts/with-display.sh" "${run[@]}")
fi
(cd "$build" && "${run[@]}" >"$review/ctest.log" 2>&1) || true

status=0
changed=()
printf '%-30s %s\n' "baseline" "max channel difference (new vs old)" >"$review/summary.txt"
for p in "${pictures[@]}"; do
  IFS='|' read -r name test written <<<"$p"
  new="$build/$written"
  if [ ! -s "$new" ]; then
    echo "regenerate_baselines: $test wrote no $new (see $review/ctest.log)" >&2
    printf '%-30s %s\n' "$name" "NOT RENDERED by $test" >>"$review/summary.txt"
    status=1
    continue
  fi
  cp "$baselines/$name" "$review/old/$name"
  cp "$new" "$review/new/$name"
  result="$("$diff_tool" "$review/old/$name" "$review/new/$name" 0 2>&1 || true)"
  printf '%-30s %s\n' "$name" "$(echo "$result" | head -1)" >>"$review/summary.txt"
  if ! "$diff_tool" "$review/old/$name" "$review/new/$name" 0 >/dev/null 2>&1; then
    changed+=("$name")
  fi
done
# Difference pictures (pvpython: numpy and VTK's PNG reader and writer).
pvpython - "$review" <<'EOF'
import os, sys
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
review = sys.argv[1]
def read(path):
    r = vtkPNGReader(); r.SetFileName(path); r.Update()
    img = r.GetOutput(); w, h, _ = img.GetDimensions()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3].astype(int)
for name in sorted(os.listdir(os.path.join(review, "new"))):
    a, b = read(os.path.join(review, "old", name)), read(os.path.join(review, "new", name))
    if a.shape != b.shape:
        continue
    d = np.clip(8 * np.abs(a - b), 0, 255).astype(np.uint8)
    img = vtkImageData(); img.SetDimensions(d.shape[1], d.shape[0], 1)
    arr = numpy_to_vtk(d.reshape(-1, 3), deep=1); img.GetPointData().SetScalars(arr)
    w = vtkPNGWriter(); w.SetFileName(os.path.join(review, "diff", name)); w.SetInputData(img); w.Write()
EOF
cat "$review/summary.txt"
if [ ${#changed[@]} -eq 0 ]; then
  echo "regenerate_baselines: every baseline is reproduced exactly; nothing to accept"
  exit "$status"
fi
echo "regenerate_baselines: ${#changed[@]} picture(s) differ: ${changed[*]}"
echo "Review them: $review/{old,new,diff}/NAME.png (diff is 8x the difference)."
if [ "$accept" -eq 1 ]; then
  for name in "${changed[@]}"; do
    cp "$review/new/$name" "$baselines/$name"
  done
  echo "Copied into $baselines. Check 'git diff --stat Data/Baseline', rerun the tests"
  echo "(ctest -R '^($tests)\$'), and commit the pictures with the reason they changed."
else
  echo "If the change is intended (say why in the commit), rerun with --accept."
fi
exit "$status"
