#!/usr/bin/env bash
# Installs the Debian 12 packages undex builds against, skipping those already present.
set -euo pipefail
pkgs=(cmake ninja-build g++ pkg-config libvtk9-dev libosmesa6-dev libhdf5-dev libeigen3-dev
      libtomlplusplus-dev libcli11-dev libspdlog-dev libfmt-dev libgtest-dev libbenchmark-dev
      libopenmpi-dev openmpi-bin libtrilinos-zoltan-dev libptscotch-dev libscotch-dev zlib1g-dev
      fonts-dejavu-core)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
