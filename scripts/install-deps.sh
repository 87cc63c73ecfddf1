#!/usr/bin/env bash
# Installs the Debian 12 packages hopperflow needs (only those missing).
set -euo pipefail
PKGS=(g++ cmake ninja-build pkg-config
      libeigen3-dev libfmt-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
      libhdf5-dev libpng-dev libfreetype-dev fonts-dejavu-core libcairo2-dev poppler-utils python3
      libosmesa6-dev libegl-dev libgl-dev mesa-utils
      libavcodec-dev libavformat-dev libswscale-dev libavutil-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      # clients that read our files in tests: h5py, GSD, ASE, the XDMF library, ffprobe (movies)
      python3-numpy python3-h5py python3-gsd python3-ase libxdmf-dev libxml2-dev libboost-dev ffmpeg
      help2man
      libopenmpi-dev openmpi-bin)   # optional (MPI sweeps); the build works without
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
else
  # Refresh the package lists anyway (CI starts with apt-get update), but a
  # machine that already has everything must not fail for want of a network.
  $SUDO apt-get update -qq || echo "install-deps: apt-get update failed; all packages are present, continuing"
  echo "install-deps: all packages present"
fi
