#!/usr/bin/env bash
# Configures and builds the project in ./build (or $BUILD_DIR) against the ParaView 5.11 SDK.
# Extra arguments go to the CMake configure step (e.g. -DHYBRID_VOLUME_ASAN=ON).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$here/build}"
mkdir -p "$build"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON "$@" > "$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; echo "build.sh: configure failed" >&2; exit 1; }
cmake --build "$build" -j"$(nproc)"
