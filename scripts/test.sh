#!/usr/bin/env bash
# README command 2: install the dependencies, build, and run every test with ctest (under
# Xvfb when there is no display). Extra arguments go to ctest.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$here/build}"
bash "$here/scripts/install-deps.sh"
bash "$here/scripts/build.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd "$build"
bash "$here/scripts/with-display.sh" ctest --output-on-failure -j2 "$@"
