#!/usr/bin/env bash
# Installs what a fresh Debian 12 lacks to build, test and run HPPM Studio (Debian packages only): the
# Python module builds with pybind11-dev against the system python3 (3.11) and is tested with
# python3-pytest, NumPy and Matplotlib; ompl-demos brings OMPL's log reader (ompl_benchmark_statistics).
# Idempotent: apt-get skips what is already installed. Uses sudo when not root.
set -euo pipefail
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
PKGS=(
  build-essential cmake ninja-build pkg-config git
  qt6-base-dev qt6-serialport-dev qt6-svg-dev libqt6opengl6-dev libgl-dev libvulkan-dev
  libqcustomplot-dev libqcustomplot2.1-qt6 libeigen3-dev coinor-libclp-dev libompl-dev
  python3-dev pybind11-dev python3-numpy python3-matplotlib python3-pytest ompl-demos
  fonts-dejavu-core xvfb xauth openbox xdotool
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "deps: installing ${missing[*]}"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
