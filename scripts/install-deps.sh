#!/usr/bin/env bash
# Installs, from Debian 12's own packages, everything lightopt's build, tests
# and benchmarks need (the bpy wheels come after, from scripts/setup-bpy.sh).
# Safe to run again: apt-get skips what is there.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libembree-dev libtbb-dev libglm-dev libeigen3-dev liblbfgspp-dev
  libtinygltf-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libbenchmark-dev
  clang libclang-rt-14-dev
  blender python3 python3-numpy python3-pytest python3-matplotlib python3-venv
  xvfb xauth libgl1-mesa-dri imagemagick
  openarena-081-maps  # a real level for the free-space test (tests/native/test_openarena.cpp)
  # pip for the bpy wheels' virtual environments (scripts/setup-bpy.sh) and the X, GL
  # and EGL client libraries bpy loads
  python3-pip libegl1 libgl1 libx11-6 libxext6 libxfixes3 libxi6 libxrender1
  libxkbcommon0 libsm6 libwayland-client0
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages are installed"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: run as root or install sudo" >&2; exit 1; }
  sudo=sudo
fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
