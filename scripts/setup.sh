#!/usr/bin/env bash
# Installs exactly the Debian 12 packages PRISM3D Studio needs to build and test.
# Idempotent and non-interactive; run as root (or with sudo available).
set -euo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
PKGS=(
  build-essential cmake pkg-config git
  libeigen3-dev libopencv-dev libjpeg-dev libceres-dev libglm-dev libnanoflann-dev libhdf5-dev
  libegl-dev libgl-dev libgl1-mesa-dri libegl-mesa0 libosmesa6-dev
  libimgui-dev python3-glad libglfw3-dev
  libvtk9-dev libx11-dev xvfb xauth xdotool
  libgtest-dev libgmock-dev libbenchmark-dev
  libvulkan-dev glslc mesa-vulkan-drivers vulkan-tools
  colmap
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PKGS[@]} packages already installed"
  exit 0
fi
echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# apt-get update first: libosmesa6 (deb12u2) needs the matching libglapi-mesa, which apt then upgrades.
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${PKGS[@]}"
