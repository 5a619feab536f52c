#!/usr/bin/env bash
# Installs every Debian package the project needs. Idempotent: safe to run again.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config python3 patchelf
  clang-format clang libclang-rt-14-dev
  libgtest-dev libgmock-dev googletest
  libcli11-dev nlohmann-json3-dev libtbb-dev libeigen3-dev
  libopenvdb-dev libboost-iostreams-dev libassimp-dev libnifti2-dev libteem-dev zlib1g-dev
  blender python3-numpy xvfb xauth libgl1-mesa-dri libglx-mesa0 libegl-mesa0
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
echo "setup: all packages present"
