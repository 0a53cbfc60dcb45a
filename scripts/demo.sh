#!/usr/bin/env bash
# README command 1: install the dependencies, build, and render the demo scene (the
# generated 1M-cell Enzo-like mesh) to demo.png, printing the per-phase timing table.
# Extra arguments go to hybrid-render (see hybrid-render --help).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/scripts/install-deps.sh"
bash "$here/scripts/build.sh"
bash "$here/scripts/with-display.sh" "${BUILD_DIR:-$here/build}/bin/hybrid-render" \
  --dataset enzo --cells 1000000 --size 1024x1024 --tf medium --camera zoom-out \
  --output demo.png --stats demo.json "$@"
echo "demo: wrote $(pwd)/demo.png and $(pwd)/demo.json"
