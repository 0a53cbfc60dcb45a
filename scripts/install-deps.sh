#!/usr/bin/env bash
# Installs every build/test dependency of the project on Debian 12 (bookworm).
# Idempotent: when every package is already present it only checks and exits.
# Never installs libvtk9-dev / python3-vtk9: they conflict with python3-paraview
# (two VTKs in one process crash).
set -euo pipefail

PACKAGES=(
  paraview paraview-dev python3-paraview libopenmpi-dev openmpi-bin qtbase5-dev
  qttools5-dev libqt5svg5-dev libqt5opengl5-dev libutfcpp-dev libhdf5-mpi-dev libboost-dev
  libeigen3-dev libavcodec-dev libavformat-dev libavutil-dev libswscale-dev libgdal-dev
  libgl2ps-dev libglew-dev liblz4-dev liblzma-dev libxml2-dev libnetcdf-dev libtheora-dev
  libogg-dev libtiff-dev libdouble-conversion-dev libexpat1-dev libfreetype-dev libjpeg-dev
  libpng-dev zlib1g-dev libx11-dev libxt-dev python3-dev python3-mpi4py xvfb xauth
  libgl1-mesa-dri libgtest-dev nlohmann-json3-dev libhwy-dev libtbb-dev cmake g++ make time
  clang-format python3-mpmath
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  SUDO="sudo"
fi
echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: done"
